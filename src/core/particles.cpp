#include "core/particles.hpp"

#include <stdexcept>

namespace granlift {

std::size_t Particles::add(Kind k, std::uint8_t mat, double r, double density, const Vec3& pos,
                           const Vec3& vel, const Vec3& omega, std::uint8_t dofs) {
  const std::size_t i = size();
  x.push_back(pos.x); y.push_back(pos.y); z.push_back(pos.z);
  vx.push_back(vel.x); vy.push_back(vel.y); vz.push_back(vel.z);
  wx.push_back(omega.x); wy.push_back(omega.y); wz.push_back(omega.z);
  for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) v->push_back(0.0);
  const double m = sphere_mass(r, density);
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(sphere_inertia(m, r));
  inv_mass_contact.push_back(0.0);
  kind.push_back(static_cast<std::uint8_t>(k));
  material.push_back(mat);
  dof.push_back(dofs);
  tag.push_back(static_cast<std::uint32_t>(i));
  set_dof(i, dofs);
  return i;
}

void Particles::set_dof(std::size_t i, std::uint8_t dofs) {
  dof[i] = dofs;
  // A body with no free translational DOF is infinitely heavy in m*.
  inv_mass_contact[i] = (dofs & kDofTranslation) ? 1.0 / mass[i] : 0.0;
}

void Particles::zero_forces() {
  for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) std::fill(v->begin(), v->end(), 0.0);
}

namespace {
template <class T>
void apply(std::vector<T>& v, const std::vector<std::uint32_t>& new_to_old, std::vector<T>& tmp) {
  tmp.resize(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) tmp[k] = v[new_to_old[k]];
  v.swap(tmp);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& new_to_old) {
  if (new_to_old.size() != size()) throw std::logic_error("Particles::permute: size mismatch");
  std::vector<double> td;
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz,
                  &radius, &mass, &inertia, &inv_mass_contact})
    apply(*v, new_to_old, td);
  std::vector<std::uint8_t> tb;
  for (auto* v : {&kind, &material, &dof}) apply(*v, new_to_old, tb);
  std::vector<std::uint32_t> tu;
  apply(tag, new_to_old, tu);
}

std::size_t Particles::find_tag(std::uint32_t t) const {
  for (std::size_t i = 0; i < size(); ++i)
    if (tag[i] == t) return i;
  throw std::out_of_range("Particles::find_tag: no particle with this tag");
}

double Particles::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < size(); ++i) {
    e += 0.5 * mass[i] * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
    e += 0.5 * inertia[i] * (wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i]);
  }
  return e;
}

}  // namespace granlift
