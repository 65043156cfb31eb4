#include "cell/shear_cell.hpp"

#include <omp.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "cell/checkpoint.hpp"
#include "io/case_plausibility.hpp"

namespace granlift::cell {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr std::uint8_t kBed = static_cast<std::uint8_t>(Kind::Bed);
constexpr std::uint8_t kWall = static_cast<std::uint8_t>(Kind::Wall);
constexpr std::uint8_t kIntruder = static_cast<std::uint8_t>(Kind::Intruder);
}  // namespace

ShearCell::ShearCell(const io::CaseSpec& c) : spec_(c), scales_(cell_scales(c)) {
  if (spec_.run.threads > 0) omp_set_num_threads(spec_.run.threads);
  io::check_case_size(c, omp_get_max_threads());  // before anything is allocated
  sim_.materials.add(c.material);
  sim_.dt = c.run.time_step;
  const double d = scales_.d;
  sim_.box.lo = {-0.5 * scales_.length, -0.5 * scales_.width, -1.0};
  sim_.box.hi = {0.5 * scales_.length, 0.5 * scales_.width, 1.0};
  sim_.box.periodic = {true, true, false};
  // Two-level list: the cells are searched with a skin of 0.1 d (LIGGGHTS'
  // usual one), and the force sweep goes over the pairs within 0.012 d,
  // selected again from those every 13-18 steps; displacements are measured
  // against the imposed streaming flow. In a dense bed 40 % of the pairs
  // within 0.05 d do not touch (R = 1: 11.2k of 18.5k touch), within 0.012
  // d 25 % (14.9k). Against the one-level list of 0.05 d: R = 1 +15 %, R = 3
  // +7 to +10 % on one thread; 0.008, 0.016 and 0.02 d were no better, nor
  // were outer skins of 0.05 to 0.085 d (docs/performance.md).
  sim_.neighbors = neighbor::VerletList({.skin = kSkinPerDiameter * d,
                                         .affine_shear_rate = c.flow.shear_rate,
                                         .affine_offset_velocity = c.u0(),
                                         .contact_skin = kContactSkinPerDiameter * d});
  const CellGeometry geo = build_bed_and_walls(c, scales_, sim_.box, sim_.particles);
  intruder_ = geo.intruder;
  counts_ = geo.counts;
  control::WallPair walls;
  walls.half_gap = geo.half_gap;
  walls.area = geo.area;
  walls.pressure = c.flow.pressure;
  walls.mass = geo.wall_mass;
  protocol_ = control::WallProtocol({c.run.pressure_time, c.run.settle_time, c.run.measure_time}, walls);
  controller_ = {scales_.controller_gain, c.flow.shear_rate, c.u0(),
                 c.controller.exclusion_radius * scales_.d_i, {0, 0, 0}};
  sim_.post_force = [this](integrate::Simulation& s) { post_force(s); };
  // The stabilising force acts on bed particles only (fully free): it is
  // applied in the force sweep, range by range, as the contact forces of a
  // range are complete. Its centre is the intruder's, which moves only
  // after post_force.
  sim_.local_force = [this](integrate::Simulation& s, std::uint32_t lo, std::uint32_t hi) {
    auto ctl = controller_;
    const auto& p = s.particles;
    ctl.centre = {p.x[intruder_], p.y[intruder_], p.z[intruder_]};
    ctl.apply_range(s.particles, s.box, lo, hi);
  };
  sim_.on_reorder = [this](integrate::Simulation&) { refresh_indices(); };
  refresh_indices();
}

void ShearCell::refresh_indices() {
  const auto& p = sim_.particles;
  top_.clear();
  bottom_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == kWall) (p.z[i] > 0 ? top_ : bottom_).push_back(static_cast<std::uint32_t>(i));
    else if (p.kind[i] == kIntruder) intruder_ = i;
  }
}

double ShearCell::total_time() const { return protocol_.phases().total_time(); }

void ShearCell::set_measure_time(double t) {
  spec_.run.measure_time = t;
  protocol_.set_measure_time(t);
}

std::uint64_t ShearCell::total_steps() const {
  return static_cast<std::uint64_t>(std::llround(total_time() / sim_.dt));
}

int ShearCell::phase() const { return protocol_.phases().at(sim_.step_count, sim_.dt); }

void ShearCell::post_force(integrate::Simulation& s) {
  auto& p = s.particles;
  const std::size_t I = intruder_;
  const integrate::Decomposition* dom = s.decomposition;
  ifx_ = p.fx[I]; ify_ = p.fy[I]; ifz_ = p.fz[I]; ity_ = p.ty[I];
  double ft = 0, fb = 0, fxt = 0, fxb = 0;
  if (!dom) {
    for (auto i : top_) { ft += p.fz[i]; fxt += p.fx[i]; }
    for (auto i : bottom_) { fb += p.fz[i]; fxb += p.fx[i]; }
  } else {
    // Under MPI: each rank's owned wall particles and, where it is owned,
    // the intruder; the sums are the ranks' partial sums in rank order.
    for (auto i : top_) if (dom->owns(i)) { ft += p.fz[i]; fxt += p.fx[i]; }
    for (auto i : bottom_) if (dom->owns(i)) { fb += p.fz[i]; fxb += p.fx[i]; }
    const double own = dom->owns(I) ? 1.0 : 0.0;
    double v[8] = {own * ifx_, own * ify_, own * ifz_, own * ity_, ft, fb, fxt, fxb};
    dom->sum(v, 8);
    ifx_ = v[0]; ify_ = v[1]; ifz_ = v[2]; ity_ = v[3];
    ft = v[4]; fb = v[5]; fxt = v[6]; fxb = v[7];
  }
  wall_fz_top_ = ft; wall_fz_bottom_ = fb; wall_fx_top_ = fxt; wall_fx_bottom_ = fxb;

  protocol_.update(s.step_count, s.dt, ft, fb);
  const double g0 = spec_.flow.shear_rate, u0 = spec_.u0();
  const auto& w = protocol_.walls();
  const double h = w.half_gap;
  for (auto i : top_) { p.vz[i] = w.velocity; p.vx[i] = g0 * h + u0; }
  for (auto i : bottom_) { p.vz[i] = -w.velocity; p.vx[i] = -g0 * h + u0; }

  if (spec_.intruder.motion == io::IntruderMotion::SpringZ)
    p.fz[I] += -spec_.intruder.spring_stiffness * p.z[I];
}

ShearCell::WallLeaks ShearCell::wall_leaks() const {
  require_synchronised("wall_leaks");
  const auto& p = sim_.particles;
  const double h = protocol_.walls().half_gap, outer = h + 1.9 * scales_.d;
  const integrate::Decomposition* dom = sim_.decomposition;
  WallLeaks w;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != kBed || (dom && !dom->owns(i))) continue;
    const double a = std::abs(p.z[i]);
    w.in_walls += a > h && a <= outer;
    w.beyond += a > outer;
  }
  if (dom) {
    double v[2] = {static_cast<double>(w.in_walls), static_cast<double>(w.beyond)};
    dom->sum(v, 2);
    w.in_walls = static_cast<std::size_t>(v[0]);
    w.beyond = static_cast<std::size_t>(v[1]);
  }
  return w;
}

void ShearCell::step(bool sync) {
  // The walls' half-gap advances with the drift that is about to happen.
  protocol_.advance(sim_.dt);
  sim_.step(sync);
}

void ShearCell::advance(std::uint64_t steps) {
  for (std::uint64_t s = 0; s < steps; ++s) step(s + 1 == steps);
}

void ShearCell::require_synchronised(const char* what) const {
  if (!sim_.synchronised())
    throw std::logic_error(std::string("ShearCell::") + what +
                           ": the state is between fused steps (step(false)); end with step(true)");
}

measure::Sample ShearCell::sample() const {
  require_synchronised("sample");
  const auto& p = sim_.particles;
  measure::Sample s;
  s.time = static_cast<double>(sim_.step_count) * sim_.dt;
  s.phase = phase();
  s.fx = ifx_; s.fy = ify_; s.fz = ifz_; s.ty = ity_;
  s.intruder_z = p.z[intruder_];
  s.intruder_wy = p.wy[intruder_];
  const auto& w = protocol_.walls();
  const double A = w.area;
  s.p_top = wall_fz_top_ / A;
  s.p_bottom = -wall_fz_bottom_ / A;
  s.z_top = w.half_gap;
  s.z_bottom = -w.half_gap;
  s.wall_shear = 0.5 * (wall_fx_bottom_ - wall_fx_top_) / A;
  // Bulk packing fraction: bed particle volume with centres in the slab
  // |z| < h - 4d, outside a sphere of 2 d_i about the intruder.
  const double d = scales_.d, zmax = w.half_gap - 4.0 * d, rex = 2.0 * scales_.d_i;
  const integrate::Decomposition* dom = sim_.decomposition;
  double vol = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != kBed || std::abs(p.z[i]) >= zmax || (dom && !dom->owns(i))) continue;
    const double dx = sim_.box.minimum_image(p.x[i] - p.x[intruder_], 0);
    const double dy = sim_.box.minimum_image(p.y[i] - p.y[intruder_], 1);
    const double dz = p.z[i] - p.z[intruder_];
    if (dx * dx + dy * dy + dz * dz < rex * rex) continue;
    vol += 4.0 / 3.0 * kPi * p.radius[i] * p.radius[i] * p.radius[i];
  }
  // The lift's normal part, from the step's intruder contacts; under MPI
  // the rank that owns the intruder has all of them (others hold copies of
  // the pairs it shares with their particles).
  double fz_normal = 0;
  if (!dom || dom->owns(intruder_))
    for (const auto& k : sim_.intruder_contacts)
      fz_normal += (k.fx * k.nx + k.fy * k.ny + k.fz * k.nz) * k.nz;
  if (dom) {
    // The intruder's spin and height from its owner (a ghost's velocities
    // have had a kick of its partial sums); the volume from everybody.
    const double own = dom->owns(intruder_) ? 1.0 : 0.0;
    double v[4] = {vol, own * s.intruder_z, own * s.intruder_wy, fz_normal};
    dom->sum(v, 4);
    vol = v[0];
    s.intruder_z = v[1];
    s.intruder_wy = v[2];
    fz_normal = v[3];
  }
  s.fz_normal = sim_.record_intruder_contacts ? fz_normal : NAN;
  const double region = A * 2.0 * zmax - 4.0 / 3.0 * kPi * rex * rex * rex;
  s.packing_fraction = region > 0 ? vol / region : 0.0;
  return s;
}

// ---- checkpoints --------------------------------------------------------

void ShearCell::write_checkpoint(const std::string& path,
                                 const std::vector<measure::Sample>& samples,
                                 const std::string& extra) const {
  require_synchronised("write_checkpoint");
  const auto& ps = protocol_.state();
  nlohmann::json h;
  h["case"] = io::case_to_json(spec_);
  h["granlift_version"] = GRANLIFT_VERSION;
  h["time"] = sim_.time;
  h["step_count"] = sim_.step_count;
  h["threads"] = omp_get_max_threads();
  h["wall_protocol"] = {{"half_gap", ps.walls.half_gap},       {"velocity", ps.walls.velocity},
                        {"mass", ps.walls.mass},               {"gap_sum", ps.gap_sum},
                        {"gap_time", ps.gap_time},             {"target_half_gap", ps.target_half_gap},
                        {"gap_frozen", ps.gap_frozen},         {"gap_final", ps.gap_final},
                        {"phase1_gap_sum", ps.phase1_gap_sum}, {"phase1_gap_time", ps.phase1_gap_time}};
  h["forces"] = {{"intruder", {ifx_, ify_, ifz_, ity_}},
                 {"walls", {wall_fz_top_, wall_fz_bottom_, wall_fx_top_, wall_fx_bottom_}}};
  h["counts"] = {{"bed", counts_.bed}, {"wall", counts_.wall}, {"total", counts_.total}};
  const integrate::Decomposition* dom = sim_.decomposition;
  if (!dom) {
    write_checkpoint_file(path, h, sim_.particles, sim_.neighbors.export_history(), samples, extra);
    return;
  }
  // Under MPI rank 0 writes every rank's particles (in tag order) and each
  // contact's history once: the file of a single process, whatever the
  // rank count, plus the subdomain layout.
  const Particles all = dom->gather_particles(sim_.particles);
  const auto history = dom->gather_history(sim_);
  h["decomposition"] = dom->layout();
  if (dom->rank() == 0) write_checkpoint_file(path, h, all, history, samples, extra);
}

void ShearCell::read_checkpoint(const std::string& path, std::vector<measure::Sample>& samples,
                                std::string* extra, bool allow_other_threads) {
  CheckpointData d = read_checkpoint_file(path);
  const auto& h = d.header;
  // The measure phase may be lengthened or shortened on resume (more or
  // fewer samples of the same state); every other key must be the same.
  double stored_measure = 0;
  std::uint64_t step_count = 0;
  double time = 0;
  control::WallProtocolState ps;
  try {
    auto stored = h.at("case");
    const auto here = io::case_to_json(spec_);
    stored_measure = stored.at("run").at("measure_time").get<double>();
    stored["run"]["measure_time"] = here["run"]["measure_time"];
    // Output keys an older build did not know take this case's value.
    for (const auto& [k, v] : here["output"].items())
      if (stored.contains("output") && !stored["output"].contains(k)) stored["output"][k] = v;
    stored["run"]["threads"] = here["run"]["threads"];  // the thread count is checked below
    if (stored != here)
      throw CheckpointError("checkpoint '" + path +
                            "' belongs to a different case: run without --resume, or use the "
                            "case it was written with (only run.measure_time may change)");
    const auto& c = h.at("counts");
    if (c.at("bed").get<std::size_t>() != counts_.bed || c.at("wall").get<std::size_t>() != counts_.wall ||
        c.at("total").get<std::size_t>() != counts_.total || d.particles.size() != counts_.total)
      throw CheckpointError(fmt::format(
          "checkpoint '{}' holds {} particles; this case builds {} (bed {}, wall {})", path,
          d.particles.size(), counts_.total, counts_.bed, counts_.wall));
    const int threads = h.at("threads").get<int>();
    if (threads != omp_get_max_threads() && !allow_other_threads)
      throw CheckpointError(fmt::format(
          "checkpoint '{}' was written by a run on {} thread(s); this one has {}: a resume is "
          "bitwise the uninterrupted run only on as many threads (set run.threads = {}), or allow "
          "the change with --allow-thread-change (the summary then says the result is not "
          "bitwise reproducible)",
          path, threads, omp_get_max_threads(), threads));
    checkpoint_threads_ = threads;
    time = h.at("time").get<double>();
    step_count = h.at("step_count").get<std::uint64_t>();
    const auto& w = h.at("wall_protocol");
    ps.walls = protocol_.walls();
    ps.walls.half_gap = w.at("half_gap").get<double>();
    ps.walls.velocity = w.at("velocity").get<double>();
    ps.walls.mass = w.at("mass").get<double>();
    ps.gap_sum = w.at("gap_sum").get<double>();
    ps.gap_time = w.at("gap_time").get<double>();
    ps.target_half_gap = w.at("target_half_gap").get<double>();
    ps.gap_frozen = w.at("gap_frozen").get<bool>();
    ps.gap_final = w.at("gap_final").get<bool>();
    ps.phase1_gap_sum = w.at("phase1_gap_sum").get<double>();
    ps.phase1_gap_time = w.at("phase1_gap_time").get<double>();
    const auto& fi = h.at("forces").at("intruder");
    const auto& fw = h.at("forces").at("walls");
    ifx_ = fi.at(0); ify_ = fi.at(1); ifz_ = fi.at(2); ity_ = fi.at(3);
    wall_fz_top_ = fw.at(0); wall_fz_bottom_ = fw.at(1); wall_fx_top_ = fw.at(2); wall_fx_bottom_ = fw.at(3);
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointError(fmt::format("checkpoint '{}' is damaged: its header lacks a field ({})",
                                      path, e.what()));
  }
  // An adaptive run (run.target_sem) resumes with the measure phase it had
  // reached.
  if (spec_.run.target_sem > 0 && stored_measure > spec_.run.measure_time)
    set_measure_time(std::min(stored_measure, spec_.run.max_measure_time > 0
                                                  ? spec_.run.max_measure_time
                                                  : 4.0 * spec_.run.measure_time));
  if (step_count > total_steps())
    throw CheckpointError(fmt::format(
        "checkpoint {} is at t = {:.6g} s, past the end of this case (t = {:.6g} s with "
        "run.measure_time = {:.6g} s; it was written with {:.6g} s): give a measure_time that ends "
        "after the checkpoint",
        path, time, total_time(), spec_.run.measure_time, stored_measure));
  sim_.particles = std::move(d.particles);
  samples = std::move(d.samples);
  if (extra) *extra = std::move(d.extra);
  sim_.time = time;
  sim_.step_count = step_count;
  protocol_.restore(ps);
  refresh_indices();
  // The checkpoint was written right after a list build from these very
  // positions: rebuilding now reproduces that list, then the history.
  sim_.neighbors = neighbor::VerletList(sim_.neighbors.settings());
  if (auto* dom = sim_.decomposition) {
    // The same rank grid cuts the cell as the interrupted run did (bitwise
    // continuation); another one cuts it afresh (the run continues, with
    // other round-off).
    decomposition_matches_ = h.contains("decomposition") && dom->set_layout(h["decomposition"]);
    sim_.setup(/*compute_initial_forces=*/false);
    dom->import_history(sim_, d.history);
    return;
  }
  sim_.setup(/*compute_initial_forces=*/false);
  sim_.neighbors.import_history(sim_.particles, d.history);
}

}  // namespace granlift::cell
