#pragma once
// Materials and their pairwise mixing, as LIGGGHTS 3.8 computes it
// (src/global_properties.cpp).
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace granlift::contact {

// A particle material. The defaults are the paper's (He et al., JFM,
// Methods): the one definition behind a case's [material] section and
// `granlift collide`.
struct Material {
  double youngs_modulus = 5e7;  // E, Pa
  double poisson_ratio = 0.4;   // nu
  double restitution = 0.8;     // e, used for like pairs and as mixing default
  double friction = 0.5;        // mu_p, likewise
};
// The paper's particle density, kg/m3 (Methods). The contact law needs
// masses, not densities: particles carry their own.
inline constexpr double kDefaultDensity = 2500.0;

// Rayleigh time of a sphere of this radius, t_R = pi r sqrt(rho/G) /
// (0.1631 nu + 0.8766), G = E / (2 (1 + nu)): the time a Rayleigh surface
// wave, of speed (0.1631 nu + 0.8766) sqrt(G/rho), takes over half its
// circumference (e.g. Thornton, Granular Dynamics, Contact Mechanics and
// Particle System Simulations, Springer 2015). Hertz contacts need a time
// step of a fraction of it.
inline double rayleigh_time(double radius, double density, double youngs_modulus,
                            double poisson_ratio) {
  const double shear_modulus = youngs_modulus / (2 * (1 + poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) /
         (0.1631 * poisson_ratio + 0.8766);
}

// Everything the contact law needs for one pair of materials.
struct PairCoefficients {
  double youngs_eff = 0.0;  // Y* = 1/[(1-nu_i^2)/Y_i + (1-nu_j^2)/Y_j]
  double shear_eff = 0.0;   // G* = 1/[2(2-nu_i)(1+nu_i)/Y_i + 2(2-nu_j)(1+nu_j)/Y_j]
  double beta = 0.0;        // ln e / sqrt(ln^2 e + pi^2), <= 0
  double friction = 0.0;    // mu_p
  // -2 sqrt(5/6) beta: gamma = damping_factor * sqrt(S m*) (normal_model_hertz.h)
  double damping_factor = 0.0;
  // gamma_t / gamma_n = sqrt(S_t / S_n) = sqrt(8 G* / 2 Y*): one square root
  // per pair fewer in the law
  double tangential_damping_ratio = 0.0;
};

inline double effective_youngs(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}
inline double effective_shear(const Material& a, const Material& b) {
  return 1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus +
                2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus);
}
inline double damping_beta(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

inline PairCoefficients mix(const Material& a, const Material& b, double restitution,
                            double friction) {
  PairCoefficients c;
  c.youngs_eff = effective_youngs(a, b);
  c.shear_eff = effective_shear(a, b);
  c.beta = damping_beta(restitution);
  c.friction = friction;
  c.damping_factor = -2.0 * std::sqrt(5.0 / 6.0) * c.beta;
  c.tangential_damping_ratio = std::sqrt(4.0 * c.shear_eff / c.youngs_eff);
  return c;
}

// Materials by index (a particle's `material` byte) and the table of pair
// coefficients. Unlike pairs take e and mu_p from set_pair(); without it,
// the arithmetic mean of the two materials' values (LIGGGHTS instead demands
// the full matrix; the mean is our documented default).
class MaterialTable {
 public:
  std::uint8_t add(const Material& m) {
    if (materials_.size() >= 255) throw std::length_error("MaterialTable: at most 255 materials");
    materials_.push_back(m);
    const std::size_t n = materials_.size();
    std::vector<double> e(n * n), mu(n * n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        if (i < n - 1 && j < n - 1) {
          e[i * n + j] = e_[i * (n - 1) + j];
          mu[i * n + j] = mu_[i * (n - 1) + j];
        } else {
          e[i * n + j] = 0.5 * (materials_[i].restitution + materials_[j].restitution);
          mu[i * n + j] = 0.5 * (materials_[i].friction + materials_[j].friction);
        }
      }
    e_.swap(e);
    mu_.swap(mu);
    rebuild();
    return static_cast<std::uint8_t>(n - 1);
  }
  void set_pair(std::uint8_t a, std::uint8_t b, double restitution, double friction) {
    const std::size_t n = materials_.size();
    e_[a * n + b] = e_[b * n + a] = restitution;
    mu_[a * n + b] = mu_[b * n + a] = friction;
    rebuild();
  }
  const PairCoefficients& pair(std::uint8_t a, std::uint8_t b) const {
    return table_[a * materials_.size() + b];
  }
  const Material& material(std::uint8_t a) const { return materials_[a]; }
  std::size_t size() const { return materials_.size(); }

 private:
  void rebuild() {
    const std::size_t n = materials_.size();
    table_.resize(n * n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        table_[i * n + j] = mix(materials_[i], materials_[j], e_[i * n + j], mu_[i * n + j]);
  }
  std::vector<Material> materials_;
  std::vector<double> e_, mu_;
  std::vector<PairCoefficients> table_;
};

}  // namespace granlift::contact
