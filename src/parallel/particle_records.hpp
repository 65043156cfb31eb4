#pragma once
// A particle as a flat record of doubles, for MPI messages: migration and
// new ghosts carry everything (kRecord), the ghosts' refresh each step only
// what moves (kMotion: position, velocity, spin). The integer fields
// (tag, kind, material, DOF mask) travel bit for bit in one double.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/particles.hpp"
#include "neighbor/verlet_list.hpp"

namespace granlift::parallel {

inline constexpr std::size_t kRecord = 20;
inline constexpr std::size_t kMotion = 9;
inline constexpr std::size_t kHistoryRecord = 4;

void append_record(const Particles& p, std::size_t i, std::vector<double>& out);
// Appends the record at r to p; returns its tag.
std::uint32_t push_record(const double* r, Particles& p);
std::uint32_t record_tag(const double* r);

void append_motion(const Particles& p, std::size_t i, std::vector<double>& out);
void set_motion(const double* r, Particles& p, std::size_t i);

void append_history(const neighbor::VerletList::HistoryEntry& e, std::vector<double>& out);
neighbor::VerletList::HistoryEntry history_record(const double* r);

// The particles `which` of p, in that order.
Particles subset(const Particles& p, const std::vector<std::uint32_t>& which);

}  // namespace granlift::parallel
