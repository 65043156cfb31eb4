// `granlift bench`: the speed of one steady shearing state, and the same
// state written for LIGGGHTS 3.8 (data file + input script with the same
// particles, contact model, material, time step, controller and neighbour
// settings), so that bench/run.sh can time both codes side by side.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "cell/shear_cell.hpp"
#include "cli/commands.hpp"

namespace granlift::cli {

namespace {

void write_liggghts(const cell::ShearCell& cell, const std::string& dir, long steps, int repeats,
                    double skin) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const auto& sim = cell.sim();
  const auto& p = sim.particles;
  const auto& c = cell.spec();
  const auto& sc = cell.scales();
  double zmin = 1e9, zmax = -1e9, ztop = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    zmin = std::min(zmin, p.z[i] - p.radius[i]);
    zmax = std::max(zmax, p.z[i] + p.radius[i]);
  }
  const auto s = cell.sample();
  ztop = s.z_top;
  // Types: 1 bed, 2 top wall, 3 bottom wall, 4 intruder.
  auto type = [&](std::size_t i) {
    if (p.kind[i] == static_cast<std::uint8_t>(Kind::Bed)) return 1;
    if (p.kind[i] == static_cast<std::uint8_t>(Kind::Wall)) return p.z[i] > 0 ? 2 : 3;
    return 4;
  };
  {
    std::ofstream f(fs::path(dir) / "data.lmp");
    f << "granlift shear-cell state for LIGGGHTS (atom_style granular), SI units\n\n";
    f << p.size() << " atoms\n4 atom types\n\n";
    f << fmt::format("{:.17g} {:.17g} xlo xhi\n", sim.box.lo[0], sim.box.hi[0]);
    f << fmt::format("{:.17g} {:.17g} ylo yhi\n", sim.box.lo[1], sim.box.hi[1]);
    f << fmt::format("{:.17g} {:.17g} zlo zhi\n\n", zmin - 0.01, zmax + 0.01);
    f << "Atoms\n\n";
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double dens = p.mass[i] / (4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3));
      f << fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, type(i), 2 * p.radius[i],
                       dens, sim.box.wrap(p.x[i], 0), sim.box.wrap(p.y[i], 1), p.z[i]);
    }
    f << "\nVelocities\n\n";
    for (std::size_t i = 0; i < p.size(); ++i)
      f << fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, p.vx[i], p.vy[i],
                       p.vz[i], p.wx[i], p.wy[i], p.wz[i]);
  }
  const double g = c.flow.shear_rate, u0 = c.u0();
  const double rex = c.controller.exclusion_radius * sc.d_i;
  const auto& m = c.material;
  // What both scripts share after the contact model: groups, the frozen
  // bodies, the walls' motion, the integrator, the controller, the runs.
  std::string motion = fmt::format("timestep {:.17g}\n", sim.dt);
  motion += "group bed type 1\ngroup walltop type 2\ngroup wallbot type 3\ngroup intruder type 4\n"
            "group frozen type 2 3 4\n";
  // Frozen particles are infinitely heavy in m*, as in granlift (LIGGGHTS
  // pair_gran_base.h: m* = m_other; LAMMPS pair_granular.cpp the same).
  motion += "fix frz frozen freeze\n";
  motion += fmt::format("fix mvt walltop move linear {:.17g} 0.0 0.0\n", g * ztop + u0);
  motion += fmt::format("fix mvb wallbot move linear {:.17g} 0.0 0.0\n", -g * ztop + u0);
  motion += "fix integr bed nve/sphere\n";
  // The streamwise stabilising force K_s (gamma0 z + u0 - u) outside r_excl.
  motion += fmt::format("variable ks equal {:.17g}\nvariable g equal {:.17g}\nvariable u0 equal {:.17g}\n"
                        "variable rex2 equal {:.17g}\n",
                        sc.controller_gain, g, u0, rex * rex);
  motion += "variable fxc atom v_ks*(v_g*z+v_u0-vx)*((x*x+y*y+z*z)>v_rex2)\n";
  motion += "fix ctl bed addforce v_fxc 0.0 0.0\n";
  motion += "thermo 1000\nrun 0\n";
  for (int r = 0; r < repeats; ++r) motion += fmt::format("run {}\n", steps);
  const std::string neighbor =
      fmt::format("neighbor {:.17g} bin\nneigh_modify delay 0 every 1 check yes\n", skin);
  {
    std::ofstream f(fs::path(dir) / "in.shear");
    f << "# The granlift shear cell (He et al., JFM) in LIGGGHTS 3.8, same state as granlift bench.\n";
    f << "atom_style granular\natom_modify map array\nboundary p p f\nnewton off\n"
         "communicate single vel yes\nunits si\nprocessors * * *\n";
    f << "read_data data.lmp\n" << neighbor;
    f << fmt::format("fix m1 all property/global youngsModulus peratomtype {0} {0} {0} {0}\n", m.youngs_modulus);
    f << fmt::format("fix m2 all property/global poissonsRatio peratomtype {0} {0} {0} {0}\n", m.poisson_ratio);
    f << "fix m3 all property/global coefficientRestitution peratomtypepair 4";
    for (int k = 0; k < 16; ++k) f << " " << m.restitution;
    f << "\nfix m4 all property/global coefficientFriction peratomtypepair 4";
    for (int k = 0; k < 16; ++k) f << " " << m.friction;
    f << "\npair_style gran model hertz tangential history\npair_coeff * *\n" << motion;
  }
  // LAMMPS (29 Sep 2021, Debian `lammps`): pair_style granular with
  // hertz/material (the same Y* = Y/(2(1-nu^2)) and 4/3 Y* sqrt(R* delta)),
  // mindlin (k_t = 8 G* sqrt(R* delta) times the accumulated tangential
  // displacement, as LIGGGHTS' history; LAMMPS keeps the projected
  // displacement's magnitude) and Tsuji damping, eta_n = alpha(e')
  // sqrt(m* 4/3 Y* a). That version has no LIGGGHTS-style damping; its
  // Tsuji polynomial alpha(e) (pair_granular.cpp) is fed the e' at which it
  // equals LIGGGHTS' gamma_n / sqrt(m* 4/3 Y* a) = damping_factor sqrt(3/2),
  // so that the normal damping force is the same; tangential damping
  // x_gammat = gamma_t / gamma_n.
  const contact::PairCoefficients pc = contact::mix(m, m, m.restitution, m.friction);
  const double alpha = pc.damping_factor * std::sqrt(1.5);
  const auto tsuji = [](double e) {
    return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
           18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
  };
  double lo = 0.0, hi = 1.0;  // alpha(e) falls from 1.27 at e = 0 to 0 at e = 1
  for (int it = 0; it < 100; ++it) (tsuji(0.5 * (lo + hi)) > alpha ? lo : hi) = 0.5 * (lo + hi);
  {
    std::ofstream f(fs::path(dir) / "in.lammps");
    f << "# The granlift shear cell (He et al., JFM) in LAMMPS, same state as granlift bench.\n";
    f << "atom_style sphere\natom_modify map array\nboundary p p f\nnewton off\n"
         "comm_modify vel yes\nunits si\nprocessors * * *\n";
    f << "read_data data.lmp\n" << neighbor;
    f << fmt::format("# Tsuji damping at e' = {:.6f}: alpha = {:.6f} = LIGGGHTS' damping factor sqrt(3/2) at e = {}\n",
                     0.5 * (lo + hi), alpha, m.restitution);
    f << fmt::format("pair_style granular\npair_coeff * * hertz/material {:.17g} {:.17g} {:.17g} "
                     "tangential mindlin NULL {:.17g} {:.17g} damping tsuji\n",
                     m.youngs_modulus, 0.5 * (lo + hi), m.poisson_ratio,
                     pc.tangential_damping_ratio, m.friction);
    f << motion;
  }
}

}  // namespace

void add_bench_command(CLI::App& app, CommandContext& ctx) {
  struct Opts {
    std::string case_path, liggghts_dir, from;
    double liggghts_skin = 0.0;  // m; 0: 0.1 d
    std::vector<std::string> sets;
    long warmup = 2000, steps = 2000;
    int repeats = 3;
    std::vector<int> threads;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand(
      "bench", "Time the steady sheared cell of a case (one JSON line per thread count: rate, list, and step_phases_us, where a step goes); optionally write the same state for LIGGGHTS");
  cmd->add_option("CASE", o->case_path, "case file (TOML)")->required();
  cmd->add_option("--set", o->sets, "override a case key: section.key=value (repeatable)");
  cmd->add_option("--warmup", o->warmup, "pressure-controlled steps before timing")->check(CLI::Range(1L, 1000000000L));
  cmd->add_option("--steps", o->steps, "timed steps per repeat (fused steps, as a run takes between samples; synchronised at the end of each repeat)")->check(CLI::Range(1L, 1000000000L));
  cmd->add_option("--repeats", o->repeats, "timed repeats (median reported)")->check(CLI::Range(1, 1000));
  cmd->add_option("--threads", o->threads,
                  "thread counts to time one after the other after a single warm-up (default: "
                  "OMP_NUM_THREADS / all cores); one JSON line each")
      ->delimiter(',')
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--from", o->from,
                  "start from the state in RUNDIR/checkpoint.bin (a `granlift run` of this very "
                  "case, e.g. RUNDIR/case.resolved.toml) instead of building the cell and warming "
                  "up: a fully developed shearing state; --warmup is then ignored");
  cmd->add_option("--liggghts-dir", o->liggghts_dir,
                  "write data.lmp and in.shear for LIGGGHTS (same state, same settings) here");
  cmd->add_option("--liggghts-skin", o->liggghts_skin,
                  "LIGGGHTS' neighbour skin in m (default 0.1 d, the usual DEM choice and "
                  "LIGGGHTS' faster one here; granlift's own is 0.1 d for its cell search and 0.012 d for its contact list, see docs/performance.md)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->callback([o, &ctx]() {
    io::CaseSpec c;
    try {
      c = io::load_case(o->case_path, o->sets);
      if (!o->from.empty()) {
        // The checkpoint belongs to the case as it was run: its phases stay
        // (stepping on past its end is fine: the gap stays fixed).
        if (!std::filesystem::exists(std::filesystem::path(o->from) / "checkpoint.bin"))
          throw io::CaseError("--from: no checkpoint.bin in '" + o->from +
                              "' (give the --out directory of a `granlift run` of this case)");
      } else {
        // Phase 1 for the warm-up, walls settle at once, then fixed volume.
        c.run.pressure_time = o->warmup * c.run.time_step;
        c.run.settle_time = 20 * c.run.time_step;
        c.run.measure_time =
            (o->steps * o->repeats * std::max<std::size_t>(1, o->threads.size()) + 40) * c.run.time_step;
        c.run.sample_interval = std::min(c.run.sample_interval, c.run.measure_time);  // not sampled here
        io::validate_case(c);
      }
    } catch (const io::CaseError& e) {
      std::cerr << "granlift bench: " << e.what() << "\n";
      ctx.exit_code = 2;
      return;
    }
    cell::ShearCell cell(c);
    auto& sim = cell.sim();
    if (o->from.empty()) {
      sim.setup();
      cell.advance(o->warmup + 40);
    } else {
      std::vector<measure::Sample> samples;
      try {
        cell.read_checkpoint((std::filesystem::path(o->from) / "checkpoint.bin").string(), samples);
      } catch (const std::exception& e) {
        std::cerr << "granlift bench: --from " << o->from << ": " << e.what() << "\n";
        ctx.exit_code = 2;
        return;
      }
      std::cerr << fmt::format("granlift bench: from {} at t = {:.4f} s (phase {})\n", o->from,
                               sim.time, cell.phase());
    }
    const double liggghts_skin = o->liggghts_skin > 0 ? o->liggghts_skin : 0.1 * cell.scales().d;
    if (!o->liggghts_dir.empty())
      write_liggghts(cell, o->liggghts_dir, o->steps, o->repeats, liggghts_skin);
    const double start_time = sim.time;
    std::vector<int> counts = o->threads;
    if (counts.empty()) counts.push_back(omp_get_max_threads());
    for (int threads : counts) {
      omp_set_num_threads(threads);
      std::vector<double> rates, cpu_rates;
      const std::size_t builds0 = sim.neighbors.builds();
      const std::size_t selections0 = sim.neighbors.selections();
      // Where the steps of each repeat went (the median repeat's is reported).
      std::vector<integrate::Simulation::PhaseTimes> phase_times;
      sim.time_phases = true;
      for (int r = 0; r < o->repeats; ++r) {
        sim.phase_times = {};
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        cell.advance(o->steps);
        phase_times.push_back(sim.phase_times);
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // Process CPU time (all threads): robust to other jobs on the machine.
        const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        rates.push_back(static_cast<double>(o->steps) * sim.particles.size() / el);
        cpu_rates.push_back(static_cast<double>(o->steps) * sim.particles.size() / cpu);
      }
      sim.time_phases = false;
      // Listed bulk pairs that touch now: the share of the list the contact
      // law does real work for (the rest are within the skin only).
      std::size_t touching = 0;
      {
        const auto& p = sim.particles;
        const auto& nl = sim.neighbors;
        const MinimumImage image(sim.box);
        contact::PairState s;
        for (std::size_t k = 0; k < nl.pair_count(); ++k) {
          contact::fill_pair_geometry(p, image, nl.owner[k], nl.partner[k], s);
          touching += contact::in_contact(s);
        }
      }
      std::vector<double> sorted = rates;
      std::sort(sorted.begin(), sorted.end());
      // Mean microseconds per step in each part of it, in the median repeat
      // (the first repeat on two threads is often twice as slow as the others).
      const auto median_repeat = static_cast<std::size_t>(
          std::find(rates.begin(), rates.end(), sorted[sorted.size() / 2]) - rates.begin());
      const auto& pt = phase_times[median_repeat];
      const auto us = [&](double s) { return pt.steps ? 1e6 * s / pt.steps : 0.0; };
      const nlohmann::json phases = {{"integrate", us(pt.integrate)},
                                     {"rebuild_check", us(pt.rebuild_check)},
                                     {"neighbor_build", us(pt.build)},
                                     {"forces", us(pt.forces)},
                                     {"finish", us(pt.finish)}};
      nlohmann::json j = {{"code", "granlift"},
                          {"version", GRANLIFT_VERSION},
                          {"particles", sim.particles.size()},
                          {"steps", o->steps},
                          {"start", o->from.empty() ? "warm-up" : "checkpoint " + o->from},
                          {"start_time", start_time},
                          {"repeats", o->repeats},
                          {"threads", threads},
                          {"kernel", sim.contact_forces.kernel().name},
                          {"particle_steps_per_second", sorted[sorted.size() / 2]},
                          {"wall_seconds_median", o->steps * sim.particles.size() / sorted[sorted.size() / 2]},
                          {"rates", rates},
                          {"particle_steps_per_cpu_second", [&] {
                             auto v = cpu_rates;
                             std::sort(v.begin(), v.end());
                             return v[v.size() / 2];
                           }()},
                          {"neighbor_builds", sim.neighbors.builds() - builds0},
                          {"contact_list_selections", sim.neighbors.selections() - selections0},
                          {"candidate_pairs", sim.neighbors.candidate_pair_count()},
                          {"pairs", sim.neighbors.pair_count()},
                          {"pairs_touching", touching},
                          {"skin", sim.neighbors.settings().skin},
                          {"liggghts_skin", liggghts_skin},
                          {"time_step", sim.dt},
                          {"step_phases_us", phases}};
      std::cout << j.dump() << std::endl;
    }
    ctx.exit_code = 0;
  });
}

}  // namespace granlift::cli
