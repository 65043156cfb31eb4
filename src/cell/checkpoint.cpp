#include "cell/checkpoint.hpp"

#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <limits>
#include <fstream>
#include <string_view>
#include <type_traits>

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace granlift::cell {

namespace {

using HistoryEntry = neighbor::VerletList::HistoryEntry;

constexpr char kMagic[16] = "GRANLIFT-CKPT";
constexpr std::uint32_t kByteOrderMark = 0x01020304u;
constexpr std::size_t kPrefix = sizeof kMagic + 2 * sizeof(std::uint32_t) + sizeof(std::uint64_t);

// The particle arrays, by name, in file order.
template <class P, class F>
void for_each_particle_array(P& p, F&& f) {
  f("x", p.x); f("y", p.y); f("z", p.z);
  f("vx", p.vx); f("vy", p.vy); f("vz", p.vz);
  f("wx", p.wx); f("wy", p.wy); f("wz", p.wz);
  f("fx", p.fx); f("fy", p.fy); f("fz", p.fz);
  f("tx", p.tx); f("ty", p.ty); f("tz", p.tz);
  f("radius", p.radius); f("mass", p.mass); f("inertia", p.inertia);
  f("inv_mass_contact", p.inv_mass_contact);
  f("kind", p.kind); f("material", p.material); f("dof", p.dof);
  f("tag", p.tag);
}

// The sample fields, by name, in file order. A new field of Sample must be
// added here: the size check below fails until it is.
template <class S, class F>
void for_each_sample_field(S& s, F&& f) {
  f("time", s.time); f("phase", s.phase);
  f("fx", s.fx); f("fy", s.fy); f("fz", s.fz); f("ty", s.ty);
  f("intruder_z", s.intruder_z); f("intruder_wy", s.intruder_wy);
  f("p_top", s.p_top); f("p_bottom", s.p_bottom);
  f("z_top", s.z_top); f("z_bottom", s.z_bottom);
  f("wall_shear", s.wall_shear); f("packing_fraction", s.packing_fraction);
  f("fz_normal", s.fz_normal);
}
// Sample fields that checkpoints of earlier builds lack: such a checkpoint
// resumes with NaN for them in its samples.
bool sample_field_is_optional(const char* name) { return std::string_view(name) == "fz_normal"; }
static_assert(sizeof(measure::Sample) == 15 * sizeof(double),
              "measure::Sample changed: add its new field to for_each_sample_field");

class Writer {
 public:
  template <class T>
  void record(const std::string& name, const T* data, std::size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto len = static_cast<std::uint16_t>(name.size());
    put(&len, sizeof len);
    put(name.data(), name.size());
    const std::uint32_t elem = sizeof(T);
    const std::uint64_t n = count;
    put(&elem, sizeof elem);
    put(&n, sizeof n);
    put(data, count * sizeof(T));
  }
  template <class T>
  void record(const std::string& name, const std::vector<T>& v) { record(name, v.data(), v.size()); }
  const std::string& bytes() const { return buf_; }

 private:
  void put(const void* p, std::size_t n) { buf_.append(static_cast<const char*>(p), n); }
  std::string buf_;
};

class Reader {
 public:
  Reader(const std::string& path, const char* data, std::size_t size)
      : path_(path), p_(data), end_(data + size) {}

  template <class T>
  std::vector<T> record(const std::string& name) {
    std::uint16_t len = 0;
    take(&len, sizeof len, name);
    std::string got(len, '\0');
    take(got.data(), len, name);
    if (got != name)
      fail(fmt::format("expected the record '{}', found '{}'", name, got));
    std::uint32_t elem = 0;
    std::uint64_t n = 0;
    take(&elem, sizeof elem, name);
    take(&n, sizeof n, name);
    if (elem != sizeof(T))
      fail(fmt::format("record '{}' has {}-byte elements, expected {}", name, elem, sizeof(T)));
    if (n > static_cast<std::uint64_t>(end_ - p_) / sizeof(T))
      fail(fmt::format("record '{}' claims {} elements, more than the file holds", name, n));
    std::vector<T> v(n);
    take(v.data(), n * sizeof(T), name);
    return v;
  }
  bool at_end() const { return p_ == end_; }
  // Whether the next record is called `name` (reads nothing).
  bool next_is(const std::string& name) const {
    std::uint16_t len = 0;
    if (static_cast<std::size_t>(end_ - p_) < sizeof len + name.size()) return false;
    std::memcpy(&len, p_, sizeof len);
    return len == name.size() && std::memcmp(p_ + sizeof len, name.data(), len) == 0;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw CheckpointError(fmt::format("checkpoint '{}' is damaged: {}", path_, why));
  }

 private:
  void take(void* out, std::size_t n, const std::string& name) {
    if (n > static_cast<std::size_t>(end_ - p_)) fail(fmt::format("record '{}' is cut short", name));
    if (n == 0) return;  // an empty record's vector has no storage: memcpy(nullptr, ., 0) is UB
    std::memcpy(out, p_, n);
    p_ += n;
  }
  std::string path_;
  const char* p_;
  const char* end_;
};

// CRC-32 of `n` bytes, continuing from `start` (the CRC of the bytes before).
std::uint32_t crc32_of(const char* data, std::size_t n, std::uint32_t start = 0) {
  uLong crc = start;
  while (n > 0) {
    const auto chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

}  // namespace

void write_checkpoint_file(const std::string& path, const nlohmann::json& header,
                           const Particles& particles, const std::vector<HistoryEntry>& history,
                           const std::vector<measure::Sample>& samples, const std::string& extra) {
  Writer w;
  const std::string hs = header.dump();
  w.record("header", hs.data(), hs.size());
  for_each_particle_array(particles, [&](const char* name, const auto& v) { w.record(name, v); });
  std::vector<std::uint32_t> ti(history.size()), tj(history.size());
  std::vector<double> xi(3 * history.size());
  for (std::size_t k = 0; k < history.size(); ++k) {
    ti[k] = history[k].tag_i;
    tj[k] = history[k].tag_j;
    for (int a = 0; a < 3; ++a) xi[3 * k + a] = history[k].xi[a];
  }
  w.record("history.tag_i", ti);
  w.record("history.tag_j", tj);
  w.record("history.xi", xi);
  measure::Sample proto;
  for_each_sample_field(proto, [&](const char* name, const auto& field) {
    using T = std::remove_cvref_t<decltype(field)>;
    std::vector<T> col(samples.size());
    const auto offset = reinterpret_cast<const char*>(&field) - reinterpret_cast<const char*>(&proto);
    for (std::size_t k = 0; k < samples.size(); ++k)
      std::memcpy(&col[k], reinterpret_cast<const char*>(&samples[k]) + offset, sizeof(T));
    w.record(std::string("sample.") + name, col);
  });
  w.record("extra", extra.data(), extra.size());

  // Prefix, payload and checksum go out in pieces: the payload (tens of
  // MB for R = 3) is not copied again.
  const std::string& payload = w.bytes();
  std::string prefix(kMagic, sizeof kMagic);
  const std::uint32_t version = kCheckpointFormat, bom = kByteOrderMark;
  const std::uint64_t len = payload.size();
  prefix.append(reinterpret_cast<const char*>(&version), sizeof version);
  prefix.append(reinterpret_cast<const char*>(&bom), sizeof bom);
  prefix.append(reinterpret_cast<const char*>(&len), sizeof len);
  const std::uint32_t crc = crc32_of(payload.data(), payload.size(), crc32_of(prefix.data(), prefix.size()));
  io::write_file_atomically(path, [&](std::ostream& o) {
    o.write(prefix.data(), static_cast<std::streamsize>(prefix.size()));
    o.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    o.write(reinterpret_cast<const char*>(&crc), sizeof crc);
  });
}

CheckpointData read_checkpoint_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw CheckpointError(fmt::format("checkpoint '{}' is not a regular file", path));
  std::string file;
  {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw CheckpointError(fmt::format("cannot read checkpoint '{}'", path));
    file.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    if (f.bad()) throw CheckpointError(fmt::format("cannot read checkpoint '{}'", path));
  }
  if (file.size() < sizeof kMagic || std::memcmp(file.data(), kMagic, sizeof kMagic) != 0) {
    if (file.rfind("GRANLIFT-CKPT-1", 0) == 0)
      throw CheckpointError(fmt::format(
          "checkpoint '{}' has format version 1, written by an older granlift; this granlift "
          "reads version {}: run again without --resume",
          path, kCheckpointFormat));
    throw CheckpointError(fmt::format("'{}' is not a granlift checkpoint (no GRANLIFT-CKPT mark)", path));
  }
  if (file.size() < kPrefix + sizeof(std::uint32_t))
    throw CheckpointError(fmt::format("checkpoint '{}' is truncated ({} bytes)", path, file.size()));
  std::uint32_t version = 0, bom = 0;
  std::uint64_t len = 0;
  std::memcpy(&version, file.data() + sizeof kMagic, sizeof version);
  std::memcpy(&bom, file.data() + sizeof kMagic + 4, sizeof bom);
  std::memcpy(&len, file.data() + sizeof kMagic + 8, sizeof len);
  if (bom != kByteOrderMark)
    throw CheckpointError(fmt::format(
        "checkpoint '{}' was written on a machine of the other byte order (or is damaged)", path));
  if (version != kCheckpointFormat)
    throw CheckpointError(fmt::format(
        "checkpoint '{}' has format version {}; this granlift reads version {}: run again "
        "without --resume",
        path, version, kCheckpointFormat));
  const std::uint64_t expected = kPrefix + len + sizeof(std::uint32_t);
  if (len > file.size() || file.size() != expected)
    throw CheckpointError(fmt::format("checkpoint '{}' is truncated or padded: {} bytes, its header says {}",
                                      path, file.size(), expected));
  std::uint32_t crc = 0;
  std::memcpy(&crc, file.data() + kPrefix + len, sizeof crc);
  if (crc != crc32_of(file.data(), kPrefix + len))
    throw CheckpointError(fmt::format(
        "checkpoint '{}' is damaged: its CRC-32 checksum does not match its contents", path));

  Reader r(path, file.data() + kPrefix, len);
  CheckpointData d;
  const auto hs = r.record<char>("header");
  try {
    d.header = nlohmann::json::parse(hs.begin(), hs.end());
  } catch (const std::exception& e) {
    r.fail(std::string("its header is not valid JSON: ") + e.what());
  }
  if (!d.header.is_object()) r.fail("its header is not a JSON object");
  for_each_particle_array(d.particles, [&](const char* name, auto& v) {
    v = r.template record<typename std::remove_reference_t<decltype(v)>::value_type>(name);
  });
  const std::size_t n = d.particles.x.size();
  for_each_particle_array(d.particles, [&](const char* name, const auto& v) {
    if (v.size() != n)
      r.fail(fmt::format("particle array '{}' has {} entries, 'x' has {}", name, v.size(), n));
  });
  std::vector<bool> seen(n, false);
  std::size_t intruders = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto t = d.particles.tag[i];
    if (t >= n || seen[t]) r.fail(fmt::format("particle tags are not 0..{} each once (tag {})", n - 1, t));
    seen[t] = true;
    if (d.particles.kind[i] > static_cast<std::uint8_t>(Kind::Intruder))
      r.fail(fmt::format("particle {} has kind {}, not bed, wall or intruder", t, d.particles.kind[i]));
    intruders += d.particles.kind[i] == static_cast<std::uint8_t>(Kind::Intruder);
  }
  if (intruders != 1) r.fail(fmt::format("it holds {} intruders, not 1", intruders));
  const auto ti = r.record<std::uint32_t>("history.tag_i");
  const auto tj = r.record<std::uint32_t>("history.tag_j");
  const auto xi = r.record<double>("history.xi");
  if (tj.size() != ti.size() || xi.size() != 3 * ti.size())
    r.fail("the contact history's arrays differ in length");
  d.history.resize(ti.size());
  for (std::size_t k = 0; k < ti.size(); ++k) {
    if (ti[k] >= n || tj[k] >= n) r.fail("the contact history names a particle that does not exist");
    d.history[k] = {ti[k], tj[k], {xi[3 * k], xi[3 * k + 1], xi[3 * k + 2]}};
  }
  measure::Sample proto;
  std::size_t ns = 0;
  bool first = true;
  for_each_sample_field(proto, [&](const char* name, const auto& field) {
    using T = std::remove_cvref_t<decltype(field)>;
    const std::string record = std::string("sample.") + name;
    if (!first && sample_field_is_optional(name) && !r.next_is(record)) {
      const auto offset = reinterpret_cast<const char*>(&field) - reinterpret_cast<const char*>(&proto);
      const T missing = std::numeric_limits<T>::quiet_NaN();
      for (std::size_t k = 0; k < ns; ++k)
        std::memcpy(reinterpret_cast<char*>(&d.samples[k]) + offset, &missing, sizeof(T));
      return;
    }
    const auto col = r.record<T>(record);
    if (first) { ns = col.size(); d.samples.resize(ns); first = false; }
    if (col.size() != ns) r.fail(fmt::format("sample column '{}' has {} entries, not {}", name, col.size(), ns));
    const auto offset = reinterpret_cast<const char*>(&field) - reinterpret_cast<const char*>(&proto);
    for (std::size_t k = 0; k < ns; ++k)
      std::memcpy(reinterpret_cast<char*>(&d.samples[k]) + offset, &col[k], sizeof(T));
  });
  const auto extra = r.record<char>("extra");
  d.extra.assign(extra.begin(), extra.end());
  if (!r.at_end()) r.fail("bytes follow the last record");
  return d;
}

}  // namespace granlift::cell
