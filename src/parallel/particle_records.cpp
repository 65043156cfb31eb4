#include "parallel/particle_records.hpp"

#include <cstring>

namespace granlift::parallel {

namespace {
struct Ids {
  std::uint32_t tag;
  std::uint8_t kind, material, dof, pad;
};
static_assert(sizeof(Ids) == sizeof(double));

// The double-valued arrays of a record, in record order.
template <class P, class F>
void for_each_real(P& p, F&& f) {
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz,
                  &p.tx, &p.ty, &p.tz, &p.radius, &p.mass, &p.inertia, &p.inv_mass_contact})
    f(*v);
}
}  // namespace

void append_record(const Particles& p, std::size_t i, std::vector<double>& out) {
  for_each_real(p, [&](const std::vector<double>& v) { out.push_back(v[i]); });
  const Ids ids{p.tag[i], p.kind[i], p.material[i], p.dof[i], 0};
  double packed;
  std::memcpy(&packed, &ids, sizeof packed);
  out.push_back(packed);
}

std::uint32_t record_tag(const double* r) {
  Ids ids;
  std::memcpy(&ids, r + kRecord - 1, sizeof ids);
  return ids.tag;
}

std::uint32_t push_record(const double* r, Particles& p) {
  std::size_t k = 0;
  for_each_real(p, [&](std::vector<double>& v) { v.push_back(r[k++]); });
  Ids ids;
  std::memcpy(&ids, r + kRecord - 1, sizeof ids);
  p.tag.push_back(ids.tag);
  p.kind.push_back(ids.kind);
  p.material.push_back(ids.material);
  p.dof.push_back(ids.dof);
  return ids.tag;
}

void append_motion(const Particles& p, std::size_t i, std::vector<double>& out) {
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz})
    out.push_back((*v)[i]);
}

void set_motion(const double* r, Particles& p, std::size_t i) {
  std::size_t k = 0;
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz}) (*v)[i] = r[k++];
}

void append_history(const neighbor::VerletList::HistoryEntry& e, std::vector<double>& out) {
  const std::uint32_t tags[2] = {e.tag_i, e.tag_j};
  double packed;
  std::memcpy(&packed, tags, sizeof packed);
  out.push_back(packed);
  out.insert(out.end(), e.xi, e.xi + 3);
}

neighbor::VerletList::HistoryEntry history_record(const double* r) {
  std::uint32_t tags[2];
  std::memcpy(tags, r, sizeof tags);
  return {tags[0], tags[1], {r[1], r[2], r[3]}};
}

Particles subset(const Particles& p, const std::vector<std::uint32_t>& which) {
  Particles out;
  std::vector<double> rec;
  for (auto i : which) {
    rec.clear();
    append_record(p, i, rec);
    push_record(rec.data(), out);
  }
  return out;
}

}  // namespace granlift::parallel
