#include "io/lammps_export.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace granlift::io {

int lammps_type(const Particles& p, std::size_t i) {
  if (p.kind[i] == static_cast<std::uint8_t>(Kind::Bed)) return 1;
  if (p.kind[i] == static_cast<std::uint8_t>(Kind::Wall)) return p.z[i] > 0 ? 2 : 3;
  return 4;
}

void write_lammps_data(const std::string& path, const LammpsState& s) {
  const Particles& p = *s.particles;
  double zmin = 1e300, zmax = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    zmin = std::min(zmin, p.z[i] - p.radius[i]);
    zmax = std::max(zmax, p.z[i] + p.radius[i]);
  }
  // Particles in tag order, so the file does not depend on the engine's
  // current memory order.
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return p.tag[a] < p.tag[b]; });
  write_file_atomically(path, [&](std::ostream& f) {
    f << fmt::format("granlift shear-cell state at t = {:.17g} s (atom_style sphere / granular), "
                     "SI units\n\n",
                     s.time);
    f << p.size() << " atoms\n4 atom types\n\n";
    f << fmt::format("{:.17g} {:.17g} xlo xhi\n", s.box.lo[0], s.box.hi[0]);
    f << fmt::format("{:.17g} {:.17g} ylo yhi\n", s.box.lo[1], s.box.hi[1]);
    f << fmt::format("{:.17g} {:.17g} zlo zhi\n\n", zmin - 0.01, zmax + 0.01);
    f << "Atoms\n\n";  // sphere / granular: id type diameter density x y z
    for (std::size_t i : order) {
      const double dens = p.mass[i] / (4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3));
      f << fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.tag[i] + 1,
                       lammps_type(p, i), 2 * p.radius[i], dens, s.box.wrap(p.x[i], 0),
                       s.box.wrap(p.y[i], 1), p.z[i]);
    }
    f << "\nVelocities\n\n";
    for (std::size_t i : order)
      f << fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.tag[i] + 1, p.vx[i],
                       p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i]);
  });
}

namespace {

// Groups, frozen walls and intruder, wall motion, integration and the
// streamwise controller: the same commands in both codes.
std::string cell_commands(const LammpsState& s) {
  std::string f;
  f += "group bed type 1\ngroup walltop type 2\ngroup wallbot type 3\ngroup intruder type 4\n"
       "group frozen type 2 3 4\n";
  f += "fix frz frozen freeze\n";
  f += fmt::format("fix mvt walltop move linear {:.17g} 0.0 0.0\n", s.top_wall_velocity);
  f += fmt::format("fix mvb wallbot move linear {:.17g} 0.0 0.0\n", s.bottom_wall_velocity);
  f += "fix integr bed nve/sphere\n";
  f += fmt::format("variable ks equal {:.17g}\nvariable g equal {:.17g}\nvariable u0 equal {:.17g}\n"
                   "variable rex2 equal {:.17g}\n",
                   s.controller_gain, s.shear_rate, s.u0, s.exclusion_radius * s.exclusion_radius);
  f += "variable fxc atom v_ks*(v_g*z+v_u0-vx)*((x*x+y*y+z*z)>v_rex2)\n";
  f += "fix ctl bed addforce v_fxc 0.0 0.0\n";
  return f;
}

std::string header(const LammpsState& s, const char* code) {
  return fmt::format(
      "# The granlift shear cell (He et al., JFM) in {}: the state at t = {:.9g} s,\n"
      "# fixed gap, walls moving at the shear velocity, controller on the bed.\n",
      code, s.time);
}

}  // namespace

void write_liggghts_input(const std::string& path, const LammpsState& s,
                          const std::string& data_file, const std::string& run_lines) {
  const auto& m = s.material;
  std::string f = header(s, "LIGGGHTS 3.8");
  f += "atom_style granular\natom_modify map array\nboundary p p f\nnewton off\n"
       "communicate single vel yes\nunits si\nprocessors * * *\n";
  f += "read_data " + data_file + "\n";
  f += fmt::format("neighbor {:.17g} bin\nneigh_modify delay 0 every 1 check yes\n", s.skin);
  f += fmt::format("fix m1 all property/global youngsModulus peratomtype {0} {0} {0} {0}\n",
                   m.youngs_modulus);
  f += fmt::format("fix m2 all property/global poissonsRatio peratomtype {0} {0} {0} {0}\n",
                   m.poisson_ratio);
  f += "fix m3 all property/global coefficientRestitution peratomtypepair 4";
  for (int k = 0; k < 16; ++k) f += fmt::format(" {}", m.restitution);
  f += "\nfix m4 all property/global coefficientFriction peratomtypepair 4";
  for (int k = 0; k < 16; ++k) f += fmt::format(" {}", m.friction);
  f += "\npair_style gran model hertz tangential history\npair_coeff * *\n";
  f += fmt::format("timestep {:.17g}\n", s.time_step);
  f += cell_commands(s);
  f += "thermo 1000\nrun 0\n";
  f += run_lines;
  write_file_atomically(path, f);
}

// The coefficient to give LAMMPS' `damping tsuji` so that its normal
// damping equals LIGGGHTS' (and granlift's) hertz damping for restitution e.
// LIGGGHTS: gamma_n = 2 sqrt(5/6) |beta| sqrt(m* S_n), beta = ln e /
// sqrt(ln^2 e + pi^2), S_n = 2 E* a. LAMMPS tsuji: eta_n = alpha(e')
// sqrt(m* k_n), k_n = 4/3 E* a = (2/3) S_n, alpha(e') = 1.2728 - 4.2783 e' +
// 11.087 e'^2 - 22.348 e'^3 + 27.467 e'^4 - 18.022 e'^5 + 4.8218 e'^6 (Tsuji
// et al. 1992; LAMMPS pair_style granular). Equal when alpha(e') =
// sqrt(5) |beta|; alpha falls monotonically on [0, 1], so e' is found by
// bisection. (LAMMPS before 2022 has no `damping coeff_restitution`.)
double tsuji_equivalent_restitution(double e) {
  const double ln_e = std::log(e);
  const double target = std::sqrt(5.0) * std::abs(ln_e) / std::sqrt(ln_e * ln_e + std::numbers::pi * std::numbers::pi);
  const auto alpha = [](double x) {
    return 1.2728 + x * (-4.2783 + x * (11.087 + x * (-22.348 + x * (27.467 + x * (-18.022 + x * 4.8218)))));
  };
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (alpha(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void write_lammps_input(const std::string& path, const LammpsState& s, const std::string& data_file,
                        const std::string& run_lines) {
  const auto& m = s.material;
  // LIGGGHTS' hertz/history damps the tangential spring as the normal one,
  // gamma_t / gamma_n = sqrt(S_t / S_n) = sqrt(4 G* / E*); LAMMPS' mindlin
  // takes that ratio as x_gamma,t. For like spheres 4 G*/E* = 4 (1 - nu) / (2 - nu).
  const double nu = m.poisson_ratio;
  const double x_gamma_t = std::sqrt(4.0 * (1.0 - nu) / (2.0 - nu));
  std::string f = header(s, "LAMMPS (pair_style granular)");
  f += "units si\natom_style sphere\natom_modify map array\nboundary p p f\nnewton off\n"
       "comm_modify vel yes\n";
  f += "read_data " + data_file + "\n";
  f += fmt::format("neighbor {:.17g} bin\nneigh_modify delay 0 every 1 check yes\n", s.skin);
  f += "pair_style granular\n";
  f += fmt::format("# damping tsuji {:.6g} gives the normal damping of restitution {:g}\n",
                   tsuji_equivalent_restitution(m.restitution), m.restitution);
  f += fmt::format("pair_coeff * * hertz/material {:.17g} {:.17g} {:.17g} tangential mindlin NULL "
                   "{:.17g} {:.17g} damping tsuji\n",
                   m.youngs_modulus, tsuji_equivalent_restitution(m.restitution), m.poisson_ratio,
                   x_gamma_t, m.friction);
  f += fmt::format("timestep {:.17g}\n", s.time_step);
  f += cell_commands(s);
  f += "thermo_style custom step atoms ke cpu\nthermo 1000\nrun 0\n";
  f += run_lines;
  write_file_atomically(path, f);
}

}  // namespace granlift::io
