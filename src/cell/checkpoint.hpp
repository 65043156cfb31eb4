#pragma once
// The checkpoint file: the whole state of a shear cell, so that a resumed
// run continues bitwise. An explicit, field-by-field format:
//
//   magic "GRANLIFT-CKPT" (16 bytes, zero-padded), format version (uint32),
//   byte-order mark 0x01020304 (uint32), payload length (uint64), payload,
//   CRC-32 of everything before it (uint32, zlib).
//   payload = records, each: name length (uint16), name, element size
//   (uint32), element count (uint64), the elements (native little-endian).
//
// Records, in this order: "header" (JSON: case, time, step, wall protocol,
// forces, counts), the particle arrays by their Particles names, the
// contact history ("history.tag_i", "history.tag_j", "history.xi"), the
// samples column by column ("sample.<field>"), and "extra" (opaque bytes of
// the caller). Reading checks all of it and refuses, naming the file and the
// reason, a file that is foreign, of another version, truncated, corrupted
// (checksum), or inconsistent (array lengths, tags, kinds).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/particles.hpp"
#include "measure/timeseries.hpp"
#include "neighbor/verlet_list.hpp"

namespace granlift::cell {

inline constexpr std::uint32_t kCheckpointFormat = 2;

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CheckpointData {
  nlohmann::json header;
  Particles particles;
  std::vector<neighbor::VerletList::HistoryEntry> history;
  std::vector<measure::Sample> samples;
  std::string extra;
};

// Writes atomically (a reader sees the old file or the new one).
void write_checkpoint_file(const std::string& path, const nlohmann::json& header,
                           const Particles& particles,
                           const std::vector<neighbor::VerletList::HistoryEntry>& history,
                           const std::vector<measure::Sample>& samples, const std::string& extra);

// Reads and verifies; throws CheckpointError naming `path` and the reason.
CheckpointData read_checkpoint_file(const std::string& path);

}  // namespace granlift::cell
