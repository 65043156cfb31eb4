// The fault corpus of the cell: checkpoints damaged in many ways (raw bytes,
// and consistent-checksum files whose records lie), health-check failures
// of a running cell, and the thread-count rule of a resume. Every damage
// must be refused with a CheckpointError naming the file; none may crash.
#include <gtest/gtest.h>
#include <omp.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <fmt/format.h>

#include "../common/cli_support.hpp"
#include "../common/tiny_case.hpp"
#include "cell/checkpoint.hpp"
#include "cell/health.hpp"
#include "cell/shear_cell.hpp"
#include "cell/summary.hpp"
#include "cell/warnings.hpp"
#include "io/case.hpp"
#include "io/case_limits.hpp"

using namespace granlift;
namespace fs = std::filesystem;

namespace {

io::CaseSpec tiny() { return io::parse_case(test_support::tiny_case_toml(), "tiny"); }

void write_bytes(const std::string& path, const std::string& s) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << s;
}

// Re-seals a checkpoint's CRC-32 so that only the record checks can catch
// a damage.
std::string resealed(std::string b) {
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(b.data()),
                          static_cast<uInt>(b.size() - 4));
  const auto v = static_cast<std::uint32_t>(crc);
  std::memcpy(b.data() + b.size() - 4, &v, 4);
  return b;
}

std::string refusal(const io::CaseSpec& c, const std::string& path) {
  cell::ShearCell cell(c);
  std::vector<measure::Sample> samples;
  try {
    cell.read_checkpoint(path, samples);
  } catch (const cell::CheckpointError& e) {
    return e.what();
  }
  return "";
}

// A healthy cell 3000 steps in (its bed compressed into contact by the
// walls), synchronised.
struct Stepped {
  explicit Stepped(const io::CaseSpec& c) : cell(c) {
    cell.sim().setup();
    cell.advance(3000);
  }
  cell::ShearCell cell;
};

}  // namespace

TEST(FaultCorpus, EveryDamagedCheckpointIsRefusedNamingTheFile) {
  const auto dir = test_support::scratch("fault-ckpt");
  const auto c = tiny();
  const std::string good = (dir / "checkpoint.bin").string();
  cell::ShearCell a(c);
  a.sim().setup();
  a.advance(30);
  std::vector<measure::Sample> samples{a.sample(), a.sample()};
  a.write_checkpoint(good, samples, "extra");
  ASSERT_EQ(refusal(c, good), "");
  const std::string bytes = test_support::slurp(good);
  const std::size_t n = bytes.size();

  // Raw damages: the checksum, the length or the mark catches them.
  std::vector<std::pair<std::string, std::function<std::string(std::string)>>> damages = {
      {"800 zeroed bytes mid-file", [&](std::string b) { std::memset(b.data() + n / 2, 0, 800); return b; }},
      {"800 zeroed bytes at the start", [&](std::string b) { std::memset(b.data(), 0, 800); return b; }},
      {"one flipped bit mid-file", [&](std::string b) { b[n / 2] ^= 0x10; return b; }},
      {"one flipped bit in the header record", [&](std::string b) { b[60] ^= 0x01; return b; }},
      {"a flipped byte in the CRC", [&](std::string b) { b[n - 1] ^= 0xff; return b; }},
      {"cut by one byte", [&](std::string b) { return b.substr(0, n - 1); }},
      {"cut to the prefix", [&](std::string b) { return b.substr(0, 32); }},
      {"empty", [&](std::string) { return std::string(); }},
      {"bytes appended", [&](std::string b) { return b + "trailing"; }},
      {"payload length enormous", [&](std::string b) {
         const std::uint64_t huge = ~0ull;
         std::memcpy(b.data() + 24, &huge, 8);
         return b;
       }},
      {"byte order mark swapped", [&](std::string b) { std::swap(b[20], b[23]); return b; }},
      {"all zeros", [&](std::string b) { return std::string(b.size(), '\0'); }},
      // Consistent checksum, lying records: the record checks catch them.
      {"resealed: a record's name changed", [&](std::string b) { b[34] = 'X'; return resealed(b); }},
      {"resealed: the header is not JSON", [&](std::string b) {
         b[44 + 8] = '}';  // first byte of the header's JSON text
         return resealed(b);
       }},
      {"resealed: the header record claims 2^40 bytes", [&](std::string b) {
         const std::uint64_t huge = 1ull << 40;
         std::memcpy(b.data() + 32 + 2 + 6 + 4, &huge, 8);
         return resealed(b);
       }},
  };
  // Consistent files with inconsistent contents, written by the writer
  // itself: a cut radius array, duplicate tags, a bad kind, two intruders,
  // history naming a particle that does not exist, sample columns of
  // different lengths are all refused by the reader's cross-checks.
  const nlohmann::json header = [&] {
    // A header the reader accepts: taken from the good file.
    return cell::read_checkpoint_file(good).header;
  }();
  auto written = [&](const std::function<void(cell::CheckpointData&)>& damage) {
    cell::CheckpointData d = cell::read_checkpoint_file(good);
    damage(d);
    const std::string p = (dir / "crafted.bin").string();
    cell::write_checkpoint_file(p, d.header, d.particles, d.history, d.samples, d.extra);
    return test_support::slurp(p);
  };
  std::vector<std::pair<std::string, std::string>> crafted = {
      {"a cut radius array", written([](auto& d) { d.particles.radius.pop_back(); })},
      {"an empty mass array", written([](auto& d) { d.particles.mass.clear(); })},
      {"duplicate tags", written([](auto& d) { d.particles.tag[1] = d.particles.tag[0]; })},
      {"a tag out of range", written([](auto& d) { d.particles.tag[0] = 1u << 30; })},
      {"a kind that does not exist", written([](auto& d) { d.particles.kind[3] = 7; })},
      {"two intruders", written([](auto& d) {
         for (std::size_t i = 0; i < d.particles.size(); ++i)
           if (d.particles.kind[i] == 0) { d.particles.kind[i] = 2; break; }
       })},
      {"history naming a missing particle", written([](auto& d) {
         d.history.push_back({0, 1u << 31, {0, 0, 0}});
       })},
      {"a header without the wall protocol", written([](auto& d) { d.header.erase("wall_protocol"); })},
      {"a header of another particle count", written([](auto& d) { d.header["counts"]["bed"] = 3; })},
      {"a header that is an array", written([](auto& d) { d.header = nlohmann::json::array(); })},
  };
  for (const auto& [what, f] : damages) crafted.emplace_back(what, f(bytes));

  int refused = 0;
  for (const auto& [what, data] : crafted) {
    const std::string p = (dir / "damaged.bin").string();
    write_bytes(p, data);
    const std::string why = refusal(c, p);
    EXPECT_NE(why.find("damaged.bin"), std::string::npos) << what << ": " << why;
    refused += !why.empty();
  }
  EXPECT_EQ(refused, static_cast<int>(crafted.size()));
  RecordProperty("checkpoint_damages_tried", static_cast<int>(crafted.size()));
  RecordProperty("checkpoint_damages_refused", refused);
  std::cout << "checkpoint damages: " << crafted.size() << " tried, " << refused << " refused\n";
}

TEST(FaultCorpus, AResumeOnAnotherThreadCountIsRefusedUnlessAllowed) {
  const auto dir = test_support::scratch("fault-threads");
  const std::string path = (dir / "checkpoint.bin").string();
  auto c1 = tiny();  // run.threads = 1
  {
    cell::ShearCell a(c1);
    a.sim().setup();
    a.advance(20);
    a.write_checkpoint(path, {});
  }
  auto c2 = c1;
  c2.run.threads = 2;
  std::vector<measure::Sample> s;
  cell::ShearCell b(c2);
  try {
    b.read_checkpoint(path, s);
    FAIL() << "a checkpoint of 1 thread was read on 2";
  } catch (const cell::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("1 thread(s); this one has 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--allow-thread-change"), std::string::npos);
  }
  cell::ShearCell b2(c2);
  b2.read_checkpoint(path, s, nullptr, /*allow_other_threads=*/true);
  EXPECT_EQ(b2.checkpoint_threads(), 1);
  EXPECT_EQ(b2.sim().step_count, 20u);
  omp_set_num_threads(1);
}

TEST(FaultCorpus, HealthyCellPassesAndEachInjectedFaultIsNamedWithTagStepAndTime) {
  const auto c = tiny();
  {
    Stepped h(c);
    ASSERT_FALSE(h.cell.sim().neighbors.partner.empty());  // contacts to check
    EXPECT_FALSE(cell::check_health(h.cell).has_value());
  }
  struct Fault {
    const char* check;
    std::function<std::uint32_t(cell::ShearCell&)> inject;  // returns the tag hit
  };
  const Fault faults[] = {
      {"non_finite", [](cell::ShearCell& cl) {
         auto& p = cl.sim().particles;
         p.vx[5] = NAN;
         return p.tag[5];
       }},
      {"non_finite", [](cell::ShearCell& cl) {
         auto& p = cl.sim().particles;
         p.fz[7] = INFINITY;
         return p.tag[7];
       }},
      {"escaped", [](cell::ShearCell& cl) {
         auto& p = cl.sim().particles;
         const std::size_t i = cl.intruder_index() == 3 ? 4 : 3;
         p.z[i] = 10.0 * cl.wall_protocol().walls().half_gap;
         return p.tag[i];
       }},
      {"escaped", [](cell::ShearCell& cl) {
         auto& p = cl.sim().particles;
         const std::size_t i = cl.intruder_index() == 3 ? 4 : 3;
         p.x[i] += 2.0 * cl.sim().box.length(0);
         return p.tag[i];
       }},
      {"overlap", [](cell::ShearCell& cl) {
         // Move the first contact-list pair's partner onto its owner.
         auto& p = cl.sim().particles;
         const auto& nl = cl.sim().neighbors;
         const auto i = nl.owner.at(0), j = nl.partner.at(0);
         p.x[j] = p.x[i] + 0.5 * (p.radius[i] + p.radius[j]);
         p.y[j] = p.y[i];
         p.z[j] = p.z[i];
         return p.tag[i];
       }},
  };
  for (const auto& f : faults) {
    Stepped h(c);
    const auto tag = f.inject(h.cell);
    const auto failure = cell::check_health(h.cell);
    ASSERT_TRUE(failure.has_value()) << f.check;
    EXPECT_EQ(failure->check, f.check);
    EXPECT_EQ(failure->tag, tag) << failure->message();
    EXPECT_EQ(failure->step, 3000u);
    const std::string m = failure->message();
    EXPECT_NE(m.find("step 3000"), std::string::npos) << m;
    EXPECT_NE(m.find(fmt::format("tag {}", tag)), std::string::npos) << m;
    EXPECT_NE(m.find("t = 0.03 s"), std::string::npos) << m;
  }
}

TEST(FaultCorpus, SummaryWarningsNameTheirCodes) {
  nlohmann::json j;
  j["case"] = io::case_to_json(tiny());
  auto est = [](double mean, double n_eff) {
    return nlohmann::json{{"mean", mean}, {"sem", 0.1}, {"n", 100}, {"n_eff", n_eff}};
  };
  j["measure"] = {{"wall_pressure", est(1000.0, 50)}, {"packing_fraction", est(0.58, 50)},
                  {"lift", est(0.0, 50)}};
  j["particles"] = {{"bed_beyond_walls", 0}};
  cell::RunPerformance perf;
  perf.threads = 1;
  EXPECT_TRUE(cell::run_warnings(j, perf).empty()) << cell::run_warnings(j, perf).dump();
  auto codes = [&](const nlohmann::json& w) {
    std::string s;
    for (const auto& x : w) s += x["code"].get<std::string>() + " ";
    return s;
  };
  // 6 % off but within its tolerance: no warning; outside it: the warning.
  j["measure"]["wall_pressure_check"] = {{"within", true}, {"relative_deviation", -0.06},
                                         {"tolerance", 0.08}};
  EXPECT_TRUE(cell::run_warnings(j, perf).empty()) << cell::run_warnings(j, perf).dump();
  j["measure"]["wall_pressure_check"] = {{"within", false}, {"relative_deviation", -0.10},
                                         {"tolerance", 0.08}};
  EXPECT_NE(cell::run_warnings(j, perf).dump().find("-10.0 % off P0"), std::string::npos);
  j["measure"]["packing_fraction"] = est(0.5, 50);
  j["measure"]["lift"] = est(0.0, 2);
  j["particles"]["bed_beyond_walls"] = 2;
  perf.resumed = true;
  perf.checkpoint_threads = 2;
  perf.implausible = {"flow.pressure = ..."};
  EXPECT_EQ(codes(cell::run_warnings(j, perf)),
            "wall_pressure packing_fraction bed_beyond_walls short_measure_phase "
            "not_bitwise_reproducible implausible_case ");
}
