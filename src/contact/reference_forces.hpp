#pragma once
// The plain O(N^2) reference for the contact forces: every pair of
// particles, found by tag, with its own history, the contact law called on
// each directly. Slow, obvious and trusted: the fast driver
// (pair_forces.hpp) is tested against it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>

#include "contact/material.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"

namespace granlift::contact {

class ReferenceForces {
 public:
  // Adds the contact forces and torques of all pairs to p.f*, p.t* and
  // advances each pair's tangential history by dt.
  void compute(Particles& p, const Box& box, const MaterialTable& materials, double dt);
  // Pairs in contact at the last compute.
  std::size_t contacts() const { return history_.size(); }

 private:
  // (lower tag, higher tag) -> xi seen from the lower tag, for every pair in
  // contact at the last compute.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::array<double, 3>> history_;
};

}  // namespace granlift::contact
