// The checkpoint module: a resumed cell continues bitwise, and a file that
// is truncated, damaged, of another format version, foreign, or of another
// case is refused with a message naming the file and the reason.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "../common/cli_support.hpp"
#include "../common/tiny_case.hpp"
#include "cell/checkpoint.hpp"
#include "cell/shear_cell.hpp"
#include "io/case.hpp"

using namespace granlift;
namespace fs = std::filesystem;

namespace {

io::CaseSpec tiny() { return io::parse_case(test_support::tiny_case_toml(), "tiny"); }

// Steps a fresh cell `before` steps, the last of them a list build (as
// run_case does before each checkpoint), and writes the checkpoint.
void write_after(cell::ShearCell& cell, int before, const std::string& path,
                 const std::vector<measure::Sample>& samples) {
  cell.sim().setup();
  cell.advance(before - 1);
  cell.sim().rebuild_next_step = true;
  cell.step(true);
  cell.write_checkpoint(path, samples, "extra bytes");
}

std::string read_bytes(const std::string& path) { return test_support::slurp(path); }
void write_bytes(const std::string& path, const std::string& s) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << s;
}

std::string refusal(const io::CaseSpec& c, const std::string& path) {
  cell::ShearCell cell(c);
  std::vector<measure::Sample> samples;
  try {
    cell.read_checkpoint(path, samples);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Checkpoint, WriteReadStepEqualsTheUninterruptedRunBitwise) {
  const auto dir = test_support::scratch("ckpt-bitwise");
  const std::string path = (dir / "checkpoint.bin").string();
  const auto c = tiny();
  // Through the pressure phase into the fixed-volume phases, so that the
  // wall protocol's state is carried too.
  const int before = 14000, after = 3000;
  cell::ShearCell a(c);
  std::vector<measure::Sample> samples{a.sample()};
  samples[0].fz = 1.25;  // any value: it must come back as written
  write_after(a, before, path, samples);
  a.advance(after);

  cell::ShearCell b(c);
  std::vector<measure::Sample> back;
  std::string extra;
  b.read_checkpoint(path, back, &extra);
  EXPECT_EQ(extra, "extra bytes");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(std::memcmp(&back[0], &samples[0], sizeof(measure::Sample)), 0);
  EXPECT_EQ(b.sim().step_count, static_cast<std::uint64_t>(before));
  b.advance(after);

  const auto& pa = a.sim().particles;
  const auto& pb = b.sim().particles;
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    ASSERT_EQ(pa.tag[i], pb.tag[i]) << i;
    ASSERT_EQ(pa.x[i], pb.x[i]) << "tag " << pa.tag[i];
    ASSERT_EQ(pa.z[i], pb.z[i]) << "tag " << pa.tag[i];
    ASSERT_EQ(pa.vx[i], pb.vx[i]) << "tag " << pa.tag[i];
    ASSERT_EQ(pa.wy[i], pb.wy[i]) << "tag " << pa.tag[i];
    ASSERT_EQ(pa.fz[i], pb.fz[i]) << "tag " << pa.tag[i];
  }
  EXPECT_EQ(a.sample().z_top, b.sample().z_top);
  EXPECT_EQ(a.sample().fz, b.sample().fz);
  EXPECT_EQ(a.wall_protocol().state().gap_frozen, b.wall_protocol().state().gap_frozen);
  EXPECT_TRUE(b.wall_protocol().state().gap_frozen);  // the test crossed into phase 2
}

TEST(Checkpoint, DamagedForeignOrOtherVersionFilesAreRefusedNamingFileAndReason) {
  const auto dir = test_support::scratch("ckpt-refusals");
  const std::string good = (dir / "checkpoint.bin").string();
  const auto c = tiny();
  {
    cell::ShearCell a(c);
    write_after(a, 50, good, {a.sample()});
  }
  ASSERT_EQ(refusal(c, good), "");
  const std::string bytes = read_bytes(good);

  const std::string cut = (dir / "cut.bin").string();
  write_bytes(cut, bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(refusal(c, cut).find("cut.bin' is truncated"), std::string::npos) << refusal(c, cut);

  const std::string flipped = (dir / "flipped.bin").string();
  std::string f = bytes;
  f[f.size() / 2] ^= 0x10;
  write_bytes(flipped, f);
  EXPECT_NE(refusal(c, flipped).find("flipped.bin' is damaged: its CRC-32 checksum"), std::string::npos)
      << refusal(c, flipped);

  const std::string version = (dir / "version.bin").string();
  std::string v = bytes;
  const std::uint32_t other = cell::kCheckpointFormat + 5;
  std::memcpy(v.data() + 16, &other, sizeof other);
  write_bytes(version, v);
  EXPECT_NE(refusal(c, version).find("has format version " + std::to_string(other)), std::string::npos)
      << refusal(c, version);

  const std::string foreign = (dir / "foreign.bin").string();
  write_bytes(foreign, "PK\x03\x04 a zip file, not a checkpoint");
  EXPECT_NE(refusal(c, foreign).find("foreign.bin' is not a granlift checkpoint"), std::string::npos);

  const std::string old = (dir / "old.bin").string();
  write_bytes(old, std::string("GRANLIFT-CKPT-1\0", 16) + "rest of an old file");
  EXPECT_NE(refusal(c, old).find("format version 1"), std::string::npos) << refusal(c, old);

  EXPECT_NE(refusal(c, dir.string()).find("is not a regular file"), std::string::npos);

  auto other_case = c;
  other_case.flow.shear_rate = 7;
  EXPECT_NE(refusal(other_case, good).find("belongs to a different case"), std::string::npos);
  auto longer = c;
  longer.run.measure_time = 1.0;  // only the measure phase may change
  EXPECT_EQ(refusal(longer, good), "");
}

TEST(Checkpoint, ARecordThatLiesAboutItsLengthIsRefusedNotRead) {
  // A payload whose CRC is right but whose record claims more elements than
  // the file holds (a writer bug, or a crafted file): refused, no overrun.
  const auto dir = test_support::scratch("ckpt-lie");
  const std::string good = (dir / "checkpoint.bin").string();
  const auto c = tiny();
  {
    cell::ShearCell a(c);
    write_after(a, 20, good, {});
  }
  std::string b = read_bytes(good);
  // The first record is "header": [u16 6]["header"][u32 1][u64 n]; make n huge.
  const std::size_t count_at = 32 + 2 + 6 + 4;
  const std::uint64_t huge = 1ull << 40;
  std::memcpy(b.data() + count_at, &huge, sizeof huge);
  // Re-seal the CRC so that only the structural check can catch it.
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(b.data()),
                          static_cast<uInt>(b.size() - 4));
  const auto crc32v = static_cast<std::uint32_t>(crc);
  std::memcpy(b.data() + b.size() - 4, &crc32v, 4);
  const std::string lie = (dir / "lie.bin").string();
  write_bytes(lie, b);
  EXPECT_NE(refusal(c, lie).find("lie.bin' is damaged: record 'header' claims"), std::string::npos)
      << refusal(c, lie);
}

TEST(Checkpoint, OneWithoutTheLiftSplitResumesWithNaNForIt) {
  // A checkpoint of a build before measure::Sample::fz_normal: the same
  // file without that record (length and CRC sealed again).
  const auto dir = test_support::scratch("ckpt-old-sample");
  const std::string path = (dir / "checkpoint.bin").string();
  std::vector<measure::Sample> samples(3);
  for (int k = 0; k < 3; ++k) {
    samples[k].time = 0.001 * (k + 1);
    samples[k].fz = 0.5 + k;
    samples[k].fz_normal = 0.25 + k;
  }
  {
    cell::ShearCell a(tiny());
    write_after(a, 20, path, samples);
  }
  const auto now = cell::read_checkpoint_file(path);
  ASSERT_EQ(now.samples.size(), 3u);
  EXPECT_EQ(now.samples[2].fz_normal, 2.25);

  std::string b = read_bytes(path);
  const std::string name = "sample.fz_normal";
  std::string key(2, '\0');
  const auto len16 = static_cast<std::uint16_t>(name.size());
  std::memcpy(key.data(), &len16, 2);
  key += name;
  const std::size_t at = b.find(key);
  ASSERT_NE(at, std::string::npos);
  const std::size_t record = 2 + name.size() + 4 + 8 + 3 * sizeof(double);
  b.erase(at, record);
  std::uint64_t payload = 0;
  std::memcpy(&payload, b.data() + 24, sizeof payload);
  payload -= record;
  std::memcpy(b.data() + 24, &payload, sizeof payload);
  const auto crc = static_cast<std::uint32_t>(crc32(
      crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(b.data()), static_cast<uInt>(b.size() - 4)));
  std::memcpy(b.data() + b.size() - 4, &crc, 4);
  const std::string old = (dir / "old.bin").string();
  write_bytes(old, b);

  const auto then = cell::read_checkpoint_file(old);
  ASSERT_EQ(then.samples.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(std::isnan(then.samples[k].fz_normal));
    EXPECT_EQ(then.samples[k].fz, samples[k].fz);
    EXPECT_EQ(then.samples[k].time, samples[k].time);
  }
  EXPECT_EQ(then.extra, "extra bytes");
}
