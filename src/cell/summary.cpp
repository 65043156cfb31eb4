#include "cell/summary.hpp"

#include <algorithm>
#include <cmath>

#include "cell/wall_pressure_check.hpp"
#include "io/provenance.hpp"
#include "cell/warnings.hpp"
#include "stats/correlated_mean.hpp"
#include "theory/granular_scaling.hpp"

namespace granlift::cell {

namespace {

using nlohmann::json;

json or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

double sem_of(const json& e) { return e["sem"].is_null() ? NAN : e["sem"].get<double>(); }

// Standard error of a / b by first-order propagation, errors independent.
double ratio_sem(double a, double sa, double b, double sb) {
  return std::hypot(sa / b, a * sb / (b * b));
}

}  // namespace

json mean_estimate(const std::vector<double>& v) {
  if (v.size() < 4) return {{"mean", v.empty() ? 0.0 : v[0]}, {"sem", nullptr}, {"n", v.size()}};
  const auto e = stats::mean_with_error(v);
  return {{"mean", e.mean}, {"sem", e.sem}, {"sem_blocking", e.sem_blocking},
          {"n", e.n}, {"n_eff", e.n_eff}};
}

json run_summary(const ShearCell& cell, const std::vector<measure::Sample>& samples,
                 const measure::VelocityProfile& profile, const RunPerformance& perf) {
  const auto& c = cell.spec();
  const auto& sim = cell.sim();
  std::vector<double> lift, drag, pw, phi, mu, wy, zi, lift_n, lift_t;
  bool split = true;  // every measure sample has the lift's normal part
  for (const auto& s : samples) {
    if (s.phase != 3) continue;
    lift.push_back(s.fz);
    split = split && std::isfinite(s.fz_normal);
    lift_n.push_back(s.fz_normal);
    lift_t.push_back(s.fz - s.fz_normal);
    drag.push_back(s.fx);
    const double P = 0.5 * (s.p_top + s.p_bottom);
    pw.push_back(P);
    phi.push_back(s.packing_fraction);
    mu.push_back(P != 0 ? s.wall_shear / P : 0.0);
    wy.push_back(s.intruder_wy);
    zi.push_back(s.intruder_z);
  }
  const auto& sc = cell.scales();
  const auto now = cell.sample();
  json j;
  j["about"] = "granlift run summary: SI units; measure.* over the measure phase (phase 3); "
               "sem = standard error of the mean accounting for time correlation (Zhang 2006)";
  j["case"] = io::case_to_json(c);
  j["version"] = GRANLIFT_VERSION;
  j["provenance"] = io::provenance_json(io::collect_provenance());  // the process that wrote it
  const auto leaks = cell.wall_leaks();
  j["particles"] = {{"total", cell.counts().total}, {"bed", cell.counts().bed},
                    {"wall", cell.counts().wall}, {"intruder", 1},
                    {"bed_in_walls", leaks.in_walls}, {"bed_beyond_walls", leaks.beyond}};
  j["derived"] = {{"inertial_number", sc.inertial_number}, {"mu_I", sc.mu_I},
                  {"viscosity", sc.viscosity}, {"controller_gain", sc.controller_gain},
                  {"rayleigh_time", sc.rayleigh_time}, {"intruder_diameter", sc.d_i},
                  {"lift_scale", sc.lift_scale}, {"slip_scale", sc.slip_scale},
                  {"domain", {sc.length, sc.width, 2.0 * now.z_top}}};
  j["measure"] = {{"lift", mean_estimate(lift)}, {"drag", mean_estimate(drag)},
                  {"wall_pressure", mean_estimate(pw)}, {"packing_fraction", mean_estimate(phi)},
                  {"friction_coefficient", mean_estimate(mu)},
                  {"angular_velocity", mean_estimate(wy)}, {"intruder_z", mean_estimate(zi)}};
  if (c.intruder.motion == io::IntruderMotion::SpringZ) {
    const auto ez = mean_estimate(zi);
    const double k = c.intruder.spring_stiffness;
    j["measure"]["spring_lift"] = {{"mean", k * ez["mean"].get<double>()},
                                   {"sem", or_null(k * sem_of(ez))}};
  }
  // The lift from normal contact forces and from friction (Sec. 3.6: the
  // rotation shifts are frictional); null when the samples lack the split.
  j["measure"]["lift_normal"] = split ? mean_estimate(lift_n) : json(nullptr);
  j["measure"]["lift_tangential"] = split ? mean_estimate(lift_t) : json(nullptr);

  // The paper's scaled forces: F* = F / (P0 (d_i + d)^2 / 4), u*_s = u_s /
  // (gamma0 (d_i + d)) (Sec. 3.1.2), beside the same forces scaled by the
  // measured mean wall pressure instead of P0.
  const auto& m = j["measure"];
  const double FL = m["lift"]["mean"].get<double>(), sFL = sem_of(m["lift"]);
  const double FD = m["drag"]["mean"].get<double>(), sFD = sem_of(m["drag"]);
  const double Pw = m["wall_pressure"]["mean"].get<double>(), sPw = sem_of(m["wall_pressure"]);
  const double wall_scale = theory::lift_force_scale(Pw, sc.d_i, sc.d);
  const double us = c.flow.slip_velocity;
  j["scaled"] = {
      {"lift", FL / sc.lift_scale},
      {"lift_sem", or_null(sFL / sc.lift_scale)},
      {"drag", FD / sc.lift_scale},
      {"drag_sem", or_null(sFD / sc.lift_scale)},
      {"slip", us / sc.slip_scale},
      {"angular_velocity", m["angular_velocity"]["mean"].get<double>() / c.flow.shear_rate},
      {"angular_velocity_sem", or_null(sem_of(m["angular_velocity"]) / c.flow.shear_rate)},
      {"lift_to_drag", or_null(-FL / FD)},
      {"lift_to_drag_sem", or_null(ratio_sem(FL, sFL, FD, sFD))},
      {"lift_by_wall_pressure", or_null(FL / wall_scale)},
      {"lift_by_wall_pressure_sem", or_null(ratio_sem(FL, sFL, wall_scale, wall_scale * sPw / Pw))},
      {"drag_by_wall_pressure", or_null(FD / wall_scale)},
      {"wall_pressure", Pw / c.flow.pressure},
      {"wall_pressure_sem", or_null(sPw / c.flow.pressure)}};
  for (const char* part : {"lift_normal", "lift_tangential"}) {
    const json& e = m[part];
    j["scaled"][part] = e.is_null() ? json(nullptr) : json(e["mean"].get<double>() / sc.lift_scale);
    j["scaled"][std::string(part) + "_sem"] = e.is_null() ? json(nullptr) : or_null(sem_of(e) / sc.lift_scale);
  }
  // The fixed-volume pressure against P0 (paper, Methods: within 1 %):
  // within max(1 % P0, 2 SE) counts as reproduced, the SE counting both the
  // measure phase's and the gap selection's errors (cell/wall_pressure_check.hpp).
  j["measure"]["wall_pressure_check"] = to_json(check_wall_pressure(
      Pw, sPw, c.flow.pressure, gap_selection_sem(samples, cell.wall_protocol()),
      cell.wall_protocol().phases().measure_time, gap_selection_time(cell.wall_protocol())));
  // Drag law (Sec. 3.2): C_D = 8|F_D|/(rho pi d_i^2 u_s^2), Re_i = rho d_i u_s / eta.
  const double rho = c.bed.density;
  const double CD = us != 0 ? theory::drag_coefficient(FD, rho, sc.d_i, us) : NAN;
  const double Re = theory::intruder_reynolds(rho, sc.d_i, us, sc.viscosity);
  j["drag_law"] = {{"reynolds", Re},
                   {"drag_coefficient", or_null(CD)},
                   {"drag_coefficient_sem", or_null(FD != 0 ? CD * sFD / std::abs(FD) : NAN)},
                   {"drag_coefficient_times_reynolds", or_null(CD * Re)}};
  j["performance"] = {{"particle_steps_per_second", perf.particle_steps_per_second},
                      {"wall_seconds", perf.wall_seconds},
                      {"threads", perf.threads},
                      {"resumed", perf.resumed},
                      {"neighbor_builds", sim.neighbors.builds()},
                      {"contact_list_selections", sim.neighbors.selections()}};
  // The contact-sweep kernel that ran (contact/pair_sweep.hpp).
  j["engine"]["kernel"] = sim.contact_forces.kernel().name;
  {
    // The linear profile away from the intruder (|z| > exclusion radius) and
    // the walls (4 d): slope vs gamma0, zero vs -u0/gamma0.
    const double z_in = c.controller.exclusion_radius * sc.d_i;
    const double z_out = now.z_top - 4.0 * sc.d;
    const auto line = profile.fit(z_in, z_out);
    j["profile"] = {{"slope", line.slope},
                    {"slope_relative_to_shear_rate", line.slope / c.flow.shear_rate},
                    {"zero_velocity_z", line.zero},
                    {"expected_zero_velocity_z", -c.u0() / c.flow.shear_rate},
                    {"bins_fitted", line.bins},
                    {"fit_range_abs_z", {z_in, z_out}}};
  }
  j["warnings"] = run_warnings(j, perf);  // cell/warnings.hpp
  j["units"] = {{"lift", "N"}, {"lift_normal", "N"}, {"lift_tangential", "N"}, {"drag", "N"}, {"wall_pressure", "Pa"}, {"intruder_z", "m"},
                {"angular_velocity", "rad/s"}, {"time", "s"}, {"scaled", "-"},
                {"drag_law", "-"}, {"derived.viscosity", "Pa s"}, {"derived.lift_scale", "N"},
                {"derived.slip_scale", "m/s"}, {"derived.controller_gain", "kg/s"},
                {"neighbourhood.trailing_packing_fraction", "1"},
                {"neighbourhood.leading_abs_P_z", "Pa"},
                {"neighbourhood.trailing_min_pressure", "Pa"}, {"neighbourhood.abs_P_z", "N"},
                {"neighbourhood.abs_tau_z", "N"}, {"neighbourhood.abs_tau_z_over_abs_P_z", "1"},
                {"neighbourhood.passes_over_top", "1"}};
  return j;
}

}  // namespace granlift::cell
