#pragma once
// How many listed pairs touch now (overlap > 0): the contacts the contact
// law does real work for, the rest of the list being within the skin only.
// `granlift bench` reports it; `granlift info` uses it to judge that the bed
// is compacted before timing it.
#include <cstddef>

#include "contact/pair_state.hpp"
#include "neighbor/verlet_list.hpp"

namespace granlift::contact {

inline std::size_t touching_pairs(const Particles& p, const Box& box, const neighbor::VerletList& nl) {
  const MinimumImage image(box);
  PairState s;
  std::size_t touching = 0;
  for (std::size_t k = 0; k < nl.pair_count(); ++k) {
    fill_pair_geometry(p, image, nl.owner[k], nl.partner[k], s);
    touching += in_contact(s);
  }
  return touching;
}

}  // namespace granlift::contact
