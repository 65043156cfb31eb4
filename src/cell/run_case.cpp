// `granlift run`: the time loop of a case with sampling, checkpoints,
// progress, and the summary.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <optional>

#include <fmt/format.h>

#include "cell/run_case.hpp"

#include "cell/adaptive_measure.hpp"
#include "cell/health.hpp"
#include "cell/shear_cell.hpp"
#include "cell/summary.hpp"
#include "io/atomic_file.hpp"
#include "io/provenance.hpp"
#include "io/case_limits.hpp"
#include "io/out_dir.hpp"
#include "measure/microstructure.hpp"
#include "measure/pathlines.hpp"
#include "measure/velocity_profile.hpp"

namespace granlift::cell {

namespace {

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--:--";
  if (s >= 3.6e9) return fmt::format("{:.3g} h", s / 3600);  // beyond the hh:mm:ss of a long
  const auto t = static_cast<long>(s + 0.5);
  return fmt::format("{:02d}:{:02d}:{:02d}", t / 3600, (t / 60) % 60, t % 60);
}

// What the measurements read. One process: the simulation's own particles
// and list. Under MPI, on rank 0, every rank's owned particles (tag order)
// and, for the xz field's contact virial, a list of them with the contacts'
// history; the other ranks take part in the gathers and measure nothing.
struct MeasuredState {
  const Particles* particles = nullptr;
  const neighbor::VerletList* list = nullptr;
  std::size_t intruder = 0;
  Particles gathered;
  neighbor::VerletList gathered_list;
};

void view_of(MeasuredState& v, const ShearCell& cell, bool with_list) {
  const auto& sim = cell.sim();
  const integrate::Decomposition* dom = sim.decomposition;
  v.particles = &sim.particles;
  v.list = &sim.neighbors;
  v.intruder = cell.intruder_index();
  if (!dom) return;
  v.gathered = dom->gather_particles(sim.particles);
  const auto history = with_list ? dom->gather_history(sim) : decltype(dom->gather_history(sim)){};
  if (dom->rank() != 0) return;
  if (with_list) {
    v.gathered_list = neighbor::VerletList(sim.neighbors.settings());
    v.gathered_list.build(v.gathered, sim.box, sim.time);
    v.gathered_list.import_history(v.gathered, history);
  }
  for (std::size_t i = 0; i < v.gathered.size(); ++i)
    if (v.gathered.kind[i] == static_cast<std::uint8_t>(Kind::Intruder)) v.intruder = i;
  v.particles = &v.gathered;
  v.list = &v.gathered_list;
}

}  // namespace

nlohmann::json run_case(const io::CaseSpec& c, const std::string& out_dir, const RunOptions& options,
                        std::function<void(const std::string&)> progress,
                        integrate::Decomposition* domain) {
  namespace fs = std::filesystem;
  // Under MPI every rank runs this loop; rank 0 alone locks the directory
  // and writes files.
  const bool root = !domain || domain->rank() == 0;
  std::optional<io::OutDirLock> lock;
  if (root) lock.emplace(out_dir);  // creates it; one run at a time
  const std::string ckpt = (fs::path(out_dir) / "checkpoint.bin").string();
  const std::string summary_path = (fs::path(out_dir) / "summary.json").string();
  const std::string ts_path = (fs::path(out_dir) / "timeseries.csv").string();
  const bool resume = options.resume && fs::exists(ckpt);
  // A new run owns the directory: the outputs of an earlier run of the
  // same case go, another case's are refused (or removed with --clean).
  if (root && !resume) io::claim_for_new_run(out_dir, c, options.clean);

  const auto wall_start = std::chrono::steady_clock::now();
  ShearCell cell(c);
  auto& sim = cell.sim();
  sim.decomposition = domain;
  MeasuredState view{&sim.particles, &sim.neighbors, cell.intruder_index(), {}, {}};
  std::vector<measure::Sample> samples;
  // Microstructure: surface maps, xz field, pathlines, snapshots.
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
  ms.vtk.zlib = c.output.vtk_compression == io::VtkCompression::Zlib;
  ms.vtk.provenance = io::provenance_json(io::collect_provenance()).dump();
  ms.dump_every = c.output.dump_interval > 0
                      ? std::max<std::uint64_t>(1, std::llround(c.output.dump_interval / sim.dt))
                      : 0;
  // Pathline seeds of fig 9, the same rule as the fluid's (measure/pathlines.hpp).
  const auto seeding = measure::fig9_seeding(sc0.d_i, sc0.d, c.flow.slip_velocity, c.flow.shear_rate);
  ms.path_spacing = seeding.spacing;
  ms.path_z_max = seeding.z_max;
  ms.path_t_max = seeding.t_max;
  ms.path_dt = seeding.dt;
  measure::Microstructure micro(ms);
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
  if (resume) {
    std::string extra;
    cell.read_checkpoint(ckpt, samples, &extra, options.allow_thread_change);
    if (domain && root && !cell.decomposition_matches())
      std::fprintf(stderr, "granlift: note: %s was written with another rank grid; the run "
                           "continues cut for %d ranks (the same statistics, other round-off)\n",
                   ckpt.c_str(), domain->ranks());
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
    fs::remove(summary_path);  // the checkpoint is good: the summary to come replaces it
  } else {
    sim.setup();
    if (micro.observes(0)) {
      view_of(view, cell, false);
      if (root) micro.maybe_snapshot(0, *view.particles, sim.box, cell.wall_protocol().walls().half_gap);
    }
  }
  if (root) {
    io::write_file_atomically((fs::path(out_dir) / "case.resolved.toml").string(), io::case_to_toml(c));
    io::record_run_session((fs::path(out_dir) / "provenance.json").string(), io::collect_provenance(),
                           !resumed);
  }

  const double dt = sim.dt;
  std::uint64_t total = cell.total_steps();
  const auto every = [&](double interval) -> std::uint64_t {
    return interval > 0 ? std::max<std::uint64_t>(1, std::llround(interval / dt)) : 0;
  };
  const std::uint64_t sample_every = every(c.run.sample_interval);
  const std::uint64_t ckpt_every = every(c.output.checkpoint_interval);
  const std::size_t n = cell.counts().total;

  auto last_print = std::chrono::steady_clock::now();
  const std::uint64_t first_step = sim.step_count;
  std::uint64_t measure_steps = 0;
  double measure_seconds = 0;
  // With run.target_sem the measure phase is lengthened, in steps of at
  // least a quarter of run.measure_time, until the correlated standard error
  // of F*_L reaches the target or the phase reaches run.max_measure_time.
  AdaptiveMeasure adaptive(c, cell.scales().lift_scale);
  for (;;) {
  while (sim.step_count < total) {
    const std::uint64_t next = sim.step_count + 1;
    if (ckpt_every && next % ckpt_every == 0 && next < total) sim.rebuild_next_step = true;
    const auto t0 = std::chrono::steady_clock::now();
    // Contacts for the surface maps (the step may end in phase 3) and for
    // the sample's normal/frictional split of the lift.
    sim.record_intruder_contacts =
        cell.phase() >= 2 || (sample_every && next % sample_every == 0);
    // Steps that nobody observes are fused with the next (Simulation::step):
    // a step ends synchronised where it is sampled, snapshotted or
    // checkpointed, and at the end.
    const bool checked = next % io::limits::kHealthCheckSteps == 0 ||
                         (ckpt_every && next % ckpt_every == 0) || next >= total;
    const bool observed = (sample_every && next % sample_every == 0) || micro.observes(next) ||
                          checked;
    cell.step(observed);
    if (checked)
      if (auto failure = check_health(cell)) throw HealthError(std::move(*failure));
    const int ph = cell.phase();
    if (ph == 3) {
      ++measure_steps;
      measure_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    const bool sample_now = sample_every && sim.step_count % sample_every == 0;
    if (sample_now) samples.push_back(cell.sample());
    const bool field_now = sample_now && ph == 3;
    if (field_now || micro.observes(sim.step_count)) view_of(view, cell, field_now);
    else if (!domain) view_of(view, cell, false);
    const auto contacts = domain && ph == 3 ? domain->gather_intruder_contacts(sim.intruder_contacts)
                                            : std::vector<contact::IntruderContact>{};
    if (root) {
      if (field_now) profile.add(*view.particles);
      micro.after_step(sim.step_count, ph, sample_now, *view.particles, sim.box,
                       cell.wall_protocol().walls().half_gap, *view.list, sim.materials,
                       view.intruder, domain ? contacts : sim.intruder_contacts);
    }
    if (ckpt_every && sim.step_count % ckpt_every == 0 && sim.step_count < total) {
      cell.write_checkpoint(ckpt, samples, root ? pack_extra() : std::string());
      if (root) measure::write_timeseries(ts_path, samples);
    }
    const auto now = std::chrono::steady_clock::now();
    if (root && progress && std::chrono::duration<double>(now - last_print).count() > 2.0) {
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
    if (!adaptive.extend(cell, samples)) break;
    total = cell.total_steps();
  }
  const double wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  RunPerformance perf;
  perf.particle_steps_per_second =
      measure_seconds > 0 ? static_cast<double>(measure_steps) * n / measure_seconds : 0.0;
  perf.wall_seconds = wall_seconds;
  perf.threads = omp_get_max_threads();
  perf.resumed = resumed;
  perf.checkpoint_threads = cell.checkpoint_threads();
  perf.implausible = options.implausible;
  nlohmann::json j = run_summary(cell, samples, profile, perf);
  j["adaptive_measure"] = adaptive.summary(cell, samples);
  j["case"] = io::case_to_json(c);  // the case as given (adaptive_measure says how long phase 3 ran)
  const auto lines = micro.pathlines();  // for pathlines.csv and the blocking indicator
  j["neighbourhood"] = measure::to_json(micro.neighbourhood(c.flow.slip_velocity, sc0.d, lines));
  if (domain) {
    // Each rank's share, summed over the ranks: the means per rank.
    const auto st = domain->statistics();
    double v[5] = {st["owned"].get<double>(), st["ghosts"].get<double>(),
                   st["ghost_refresh_bytes"].get<double>(), st["migrated"].get<double>(),
                   st["cell_searches"].get<double>()};
    domain->sum(v, 5);
    const double R = domain->ranks();
    j["performance"]["ranks"] = domain->ranks();
    j["performance"]["decomposition"] = {{"grid", domain->layout()["grid"]},
                                         {"owned_per_rank", v[0] / R},
                                         {"ghosts_per_rank", v[1] / R},
                                         {"ghost_refresh_bytes_per_rank", v[2] / R},
                                         {"migrated", v[3]},
                                         {"cell_searches", v[4] / R}};
  }
  if (!root) return j;
  profile.write((fs::path(out_dir) / "velocity_profile.csv").string());
  if (!measure::write_timeseries(ts_path, samples))
    throw std::runtime_error("cannot write " + ts_path);
  micro.write_outputs(sim.time, sim.box, cell.wall_protocol().walls().half_gap, lines);
  io::write_file_atomically(summary_path, j.dump(2) + "\n");
  return j;
}

}  // namespace granlift::cell
