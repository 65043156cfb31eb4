// `granlift run`: the time loop of a case with sampling, checkpoints,
// progress, and the summary.
#include <omp.h>

#include <chrono>
#include <cstring>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "cell/shear_cell.hpp"
#include "measure/microstructure.hpp"
#include "measure/velocity_profile.hpp"
#include "stats/correlated_mean.hpp"

namespace granlift::cell {

namespace {

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--:--";
  const auto t = static_cast<long>(s + 0.5);
  return fmt::format("{:02d}:{:02d}:{:02d}", t / 3600, (t / 60) % 60, t % 60);
}

void write_json_atomically(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

nlohmann::json estimate(const std::vector<double>& v) {
  if (v.size() < 4) return {{"mean", v.empty() ? 0.0 : v[0]}, {"sem", nullptr}, {"n", v.size()}};
  const auto e = stats::mean_with_error(v);
  return {{"mean", e.mean}, {"sem", e.sem}, {"sem_blocking", e.sem_blocking},
          {"n", e.n}, {"n_eff", e.n_eff}};
}

}  // namespace

nlohmann::json run_case(const io::CaseSpec& c, const std::string& out_dir, bool resume,
                        std::function<void(const std::string&)> progress) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  const std::string ckpt = (fs::path(out_dir) / "checkpoint.bin").string();
  const std::string summary_path = (fs::path(out_dir) / "summary.json").string();
  const std::string ts_path = (fs::path(out_dir) / "timeseries.csv").string();
  fs::remove(summary_path);  // never leave a stale summary beside a new run

  const auto wall_start = std::chrono::steady_clock::now();
  ShearCell cell(c);
  auto& sim = cell.sim();
  std::vector<measure::Sample> samples;
  // --- microstructure (issue 6): surface maps, xz field, snapshots ---
  const auto& sc0 = cell.scales();
  measure::MicrostructureSettings ms;
  ms.out_dir = out_dir;
  ms.surface_bins = c.output.surface_bins;
  ms.intruder_radius = 0.5 * sc0.d_i;
  ms.field = {.bin = c.output.field_bin * sc0.d, .slab_half_width = 0.5 * sc0.d,
              .length = sc0.length, .half_height = 0.5 * sc0.height + sc0.d};
  ms.snapshot_every = c.output.snapshot_interval > 0
                          ? std::max<std::uint64_t>(1, std::llround(c.output.snapshot_interval / sim.dt))
                          : 0;
  ms.dt = sim.dt;
  ms.path_spacing = 0.25 * sc0.d_i;
  // Seeds up to above the zero-velocity plane z = u_s / gamma0 (fig 9).
  ms.path_z_max = std::max(2.5 * sc0.d_i, 1.2 * std::abs(c.flow.slip_velocity) / c.flow.shear_rate +
                                              2.0 * sc0.d);
  measure::Microstructure micro(ms);
  // ---
  // Mean velocity profile u(z) over the measure phase, bins of d.
  const double hz = 0.5 * sc0.height + 2.0 * sc0.d;
  measure::VelocityProfile profile(-hz, hz, sc0.d);
  // The checkpoint's extra block: [micro length][micro][profile sums][profile counts].
  auto pack_extra = [&]() {
    const std::string m = micro.serialize();
    std::string e(sizeof(std::uint64_t), '\0');
    const std::uint64_t len = m.size();
    std::memcpy(e.data(), &len, sizeof len);
    e += m;
    for (auto* v : {&profile.sums(), &profile.counts()})
      e.append(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(double));
    return e;
  };
  bool resumed = false;
  if (resume && fs::exists(ckpt)) {
    std::string extra;
    cell.read_checkpoint(ckpt, samples, &extra);
    std::uint64_t len = 0;
    const std::size_t nb = profile.sums().size() * sizeof(double);
    if (extra.size() < sizeof len) throw std::runtime_error("checkpoint: missing measurement block");
    std::memcpy(&len, extra.data(), sizeof len);
    if (extra.size() != sizeof len + len + 2 * nb)
      throw std::runtime_error("checkpoint: measurement block of the wrong size");
    micro.deserialize(extra.substr(sizeof len, len));
    std::memcpy(profile.sums().data(), extra.data() + sizeof len + len, nb);
    std::memcpy(profile.counts().data(), extra.data() + sizeof len + len + nb, nb);
    resumed = true;
  } else {
    sim.setup();
    micro.maybe_snapshot(0, sim.particles);
  }
  {
    std::ofstream(fs::path(out_dir) / "case.resolved.toml") << io::case_to_toml(c);
  }

  const double dt = sim.dt;
  const std::uint64_t total = cell.total_steps();
  const auto every = [&](double interval) -> std::uint64_t {
    return interval > 0 ? std::max<std::uint64_t>(1, std::llround(interval / dt)) : 0;
  };
  const std::uint64_t sample_every = every(c.run.sample_interval);
  const std::uint64_t ckpt_every = every(c.output.checkpoint_interval);
  const std::size_t n = sim.particles.size();

  auto last_print = std::chrono::steady_clock::now();
  const std::uint64_t first_step = sim.step_count;
  std::uint64_t measure_steps = 0;
  double measure_seconds = 0;
  while (sim.step_count < total) {
    const std::uint64_t next = sim.step_count + 1;
    if (ckpt_every && next % ckpt_every == 0 && next < total) sim.rebuild_next_step = true;
    const auto t0 = std::chrono::steady_clock::now();
    sim.record_intruder_contacts = cell.phase() >= 2;  // the step may end in phase 3
    // Steps that nobody observes are fused with the next (Simulation::step):
    // a step ends synchronised where it is sampled, snapshotted or
    // checkpointed, and at the end.
    const bool observed = (sample_every && next % sample_every == 0) || micro.observes(next) ||
                          (ckpt_every && next % ckpt_every == 0) || next >= total;
    cell.step(observed);
    const int ph = cell.phase();
    if (ph == 3) {
      ++measure_steps;
      measure_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    const bool sample_now = sample_every && sim.step_count % sample_every == 0;
    if (sample_now) samples.push_back(cell.sample());
    if (sample_now && ph == 3) profile.add(sim.particles);
    micro.after_step(sim.step_count, ph, sample_now, sim.particles, sim.box, sim.neighbors,
                     sim.materials, cell.intruder_index(), sim.intruder_contacts);
    if (ckpt_every && sim.step_count % ckpt_every == 0 && sim.step_count < total) {
      cell.write_checkpoint(ckpt, samples, pack_extra());
      measure::write_timeseries(ts_path, samples);
    }
    const auto now = std::chrono::steady_clock::now();
    if (progress && std::chrono::duration<double>(now - last_print).count() > 2.0) {
      last_print = now;
      const double el = std::chrono::duration<double>(now - wall_start).count();
      const double done = static_cast<double>(sim.step_count - first_step);
      const double rate = done / el;
      static const char* names[] = {"", "pressure", "settle", "measure"};
      progress(fmt::format("phase {} ({:8s}) t = {:.3f} / {:.3f} s | {:.3g} particle-steps/s | ETA {}",
                           ph, names[ph], sim.step_count * dt, total * dt, rate * n,
                           hms((total - sim.step_count) / rate)));
    }
  }
  const double wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  // Statistics over the measure phase (correlation-aware SE, stats module).
  std::vector<double> lift, drag, pw, phi, mu, wy, zi;
  for (const auto& s : samples) {
    if (s.phase != 3) continue;
    lift.push_back(s.fz);
    drag.push_back(s.fx);
    const double P = 0.5 * (s.p_top + s.p_bottom);
    pw.push_back(P);
    phi.push_back(s.packing_fraction);
    mu.push_back(P != 0 ? s.wall_shear / P : 0.0);
    wy.push_back(s.intruder_wy);
    zi.push_back(s.intruder_z);
  }
  const auto& sc = cell.scales();
  nlohmann::json j;
  j["about"] = "granlift run summary: SI units; measure.* over the measure phase (phase 3); "
               "sem = standard error of the mean accounting for time correlation (Zhang 2006)";
  j["case"] = io::case_to_json(c);
  j["version"] = GRANLIFT_VERSION;
  const auto leaks = cell.wall_leaks();
  j["particles"] = {{"total", cell.counts().total}, {"bed", cell.counts().bed},
                    {"wall", cell.counts().wall}, {"intruder", 1},
                    {"bed_in_walls", leaks.in_walls}, {"bed_beyond_walls", leaks.beyond}};
  j["derived"] = {{"inertial_number", sc.inertial_number}, {"mu_I", sc.mu_I},
                  {"viscosity", sc.viscosity}, {"controller_gain", sc.controller_gain},
                  {"rayleigh_time", sc.rayleigh_time}, {"intruder_diameter", sc.d_i},
                  {"lift_scale", sc.lift_scale}, {"slip_scale", sc.slip_scale},
                  {"domain", {sc.length, sc.width, 2.0 * cell.sample().z_top}}};
  j["measure"] = {{"lift", estimate(lift)}, {"drag", estimate(drag)},
                  {"wall_pressure", estimate(pw)}, {"packing_fraction", estimate(phi)},
                  {"friction_coefficient", estimate(mu)}, {"angular_velocity", estimate(wy)},
                  {"intruder_z", estimate(zi)}};
  if (c.intruder.motion == io::IntruderMotion::SpringZ) {
    const auto ez = estimate(zi);
    const double k = c.intruder.spring_stiffness;
    j["measure"]["spring_lift"] = {{"mean", k * ez["mean"].get<double>()},
                                   {"sem", ez["sem"].is_null() ? nlohmann::json(nullptr)
                                                               : nlohmann::json(k * ez["sem"].get<double>())}};
  }
  const auto& L = j["measure"]["lift"];
  j["scaled"] = {{"lift", L["mean"].get<double>() / sc.lift_scale},
                 {"lift_sem", L["sem"].is_null() ? nlohmann::json(nullptr)
                                                 : nlohmann::json(L["sem"].get<double>() / sc.lift_scale)},
                 {"slip", c.flow.slip_velocity / sc.slip_scale},
                 {"angular_velocity", j["measure"]["angular_velocity"]["mean"].get<double>() /
                                          c.flow.shear_rate}};
  j["performance"] = {
      {"particle_steps_per_second",
       measure_seconds > 0 ? static_cast<double>(measure_steps) * n / measure_seconds : 0.0},
      {"wall_seconds", wall_seconds},
      {"threads", omp_get_max_threads()},
      {"resumed", resumed},
      {"neighbor_builds", sim.neighbors.builds()},
      {"contact_list_selections", sim.neighbors.selections()}};
  {
    // The linear profile away from the intruder (|z| > exclusion radius) and
    // the walls (4 d): slope vs gamma0, zero vs -u0/gamma0.
    const double z_in = c.controller.exclusion_radius * sc.d_i;
    const double z_out = cell.sample().z_top - 4.0 * sc.d;
    const auto line = profile.fit(z_in, z_out);
    j["profile"] = {{"slope", line.slope},
                    {"slope_relative_to_shear_rate", line.slope / c.flow.shear_rate},
                    {"zero_velocity_z", line.zero},
                    {"expected_zero_velocity_z", -c.u0() / c.flow.shear_rate},
                    {"bins_fitted", line.bins},
                    {"fit_range_abs_z", {z_in, z_out}}};
    profile.write((fs::path(out_dir) / "velocity_profile.csv").string());
  }
  j["units"] = {{"lift", "N"}, {"drag", "N"}, {"wall_pressure", "Pa"}, {"intruder_z", "m"},
                {"angular_velocity", "rad/s"}, {"time", "s"}};
  if (!measure::write_timeseries(ts_path, samples))
    throw std::runtime_error("cannot write " + ts_path);
  micro.write_outputs();  // surface.csv/.vtp, field_xz.csv, pathlines.csv (issue 6)
  write_json_atomically(summary_path, j);
  return j;
}

}  // namespace granlift::cell
