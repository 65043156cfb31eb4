// `granlift fluid CASE --slip LIST [--wall no-slip|free-slip]
//  [--grid coarse|medium|fine | --grid-size NRxNTxNP] [--outer-radius A]
//  [--far-field limited|central] [--outer-condition zero|outflow] --out DIR`:
// steady Navier-Stokes flow past the fixed, non-rotating intruder in the
// Newtonian analogue of a case (paper Sec. 3.4): d_i = R d, I = gamma0 d /
// sqrt(P0/rho), eta = mu(I) P0 / gamma0, rho_f = rho phi.
// Writes DIR/fluid.csv (one row per slip: forces, modified lifts, Re_i and
// C_D, the analogue's parameters), DIR/fluid_surface_<u>.csv, DIR/fluid_field_<u>.csv (y = 0 plane) and
// DIR/fluid_pathlines_<u>.csv (pathlines of that plane, integrated and
// seeded as the granular ones, measure/pathlines.hpp), each with its
// NAME.units.json (io/csv_table.hpp). Progress on stderr.
// Exit 2 for a bad command line or case (the message names the flag or key).
#ifdef GRANLIFT_HAVE_FLUID  // built only with the fluid part (GRANLIFT_FLUID)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "measure/neighbourhood.hpp"
#include "cli/inputs.hpp"
#include "fluid/fluid.hpp"
#include "fluid/post_processing.hpp"
#include "io/atomic_file.hpp"
#include "io/case.hpp"
#include "io/csv_table.hpp"
#include "measure/pathlines.hpp"
#include "theory/fluid_lift.hpp"
#include "theory/granular_scaling.hpp"

namespace granlift::cli {
namespace {

// The solver's own defaults (its settings; the flow fields are set from the
// case below).
const fluid::Problem kSolverDefaults(theory::FluidAnalogue{}, 0.0);

struct FluidOptions {
  std::string case_path;
  std::string slip_list;
  std::vector<std::string> sets;
  std::string wall = "no-slip";
  std::string grid = "coarse";
  std::string grid_size;  // "NRxNTxNP", overrides grid
  std::string far_field = "limited";
  double outer_radius = kSolverDefaults.outer_radius;
  std::string outer_condition = "zero";
  double packing_fraction = theory::kDefaultPackingFraction;
  double memory_limit_gb = kSolverDefaults.memory_limit / 1e9;
  std::string out;
};

// "54x8x32" -> {n_r, n_theta, n_phi}; the solver checks the values.
fluid::GridSize parse_grid_size(const std::string& s) {
  fluid::GridSize g;
  char x1 = 0, x2 = 0;
  std::istringstream in(s);
  std::string rest;
  if (!(in >> g.n_r >> x1 >> g.n_theta >> x2 >> g.n_phi) || x1 != 'x' || x2 != 'x' || (in >> rest) ||
      g.n_r < 3 || g.n_theta < 2 || g.n_phi < 8 || g.n_phi % 4 != 0)
    throw CLI::ValidationError("--grid-size", "'" + s + "' is not NRxNTxNP with n_r >= 3, n_theta >= 2 and "
                                              "n_phi >= 8 a multiple of 4, e.g. 54x8x32");
  return g;
}

// File-name tag of a slip velocity: 0.05 -> "0.05", -0.1 -> "-0.1".
std::string slip_tag(double u) { return fmt::format("{:g}", u); }

}  // namespace

void add_fluid_command(CLI::App& app, CommandContext& ctx) {
  auto opt = std::make_shared<FluidOptions>();
  auto* cmd = app.add_subcommand(
      "fluid",
      "Navier-Stokes flow past the fixed intruder in the case's Newtonian analogue: lift, drag, "
      "torque, modified lifts, surface stresses and the y=0 field");
  cmd->add_option("CASE", opt->case_path, "case file (TOML)")->required();
  cmd->add_option("--slip", opt->slip_list,
                  "comma-separated slip velocities u_s in m/s (write --slip=-0.1,0.1 when the "
                  "first is negative)")
      ->required();
  cmd->add_option("--set", opt->sets, "override a case key, section.key=value (repeatable)");
  cmd->add_option("--wall", opt->wall, "intruder surface: no-slip (default) or free-slip")
      ->check(CLI::IsMember({"no-slip", "free-slip"}));
  cmd->add_option("--grid", opt->grid, "grid level: coarse (default), medium or fine")
      ->check(CLI::IsMember({"coarse", "medium", "fine"}));
  cmd->add_option("--grid-size", opt->grid_size,
                  "explicit cells NRxNTxNP (r, theta over the half, phi), overriding --grid")
      ->excludes("--grid");
  cmd->add_option("--far-field", opt->far_field,
                  fmt::format("far-field advection: limited (default; hybrid, artificial viscosity where the "
                              "cell Peclet number exceeds 2, at most {:g} eta) or central",
                              kSolverDefaults.upwind_limit))
      ->check(CLI::IsMember({"limited", "central"}));
  cmd->add_option("--outer-radius", opt->outer_radius,
                  fmt::format("outer boundary radius in intruder radii a (default {:g}), > 2", opt->outer_radius))
      ->check(CLI::Range(2.0 + 1e-9, 1e6));
  cmd->add_option("--outer-condition", opt->outer_condition,
                  "condition on r = R_out: zero (default; u' = 0) or outflow (u' = 0 where the far "
                  "field enters, zero vorticity and head where it leaves)")
      ->check(CLI::IsMember({"zero", "outflow"}));
  cmd->add_option("--packing-fraction", opt->packing_fraction,
                  fmt::format("phi giving rho_f = rho phi (default {:g}), in (0, 1]", opt->packing_fraction))
      ->check(CLI::Range(1e-9, 1.0));
  cmd->add_option("--memory-limit", opt->memory_limit_gb,
                  fmt::format("refuse grids whose estimated memory exceeds this many GB (default {:g})",
                              opt->memory_limit_gb))
      ->check(CLI::Range(1e-3, 1e6));
  cmd->add_option("--out", opt->out, "output directory (created if missing)")->required();
  cmd->callback([opt, &ctx]() {
    const std::vector<double> slips = parse_velocity_list("--slip", opt->slip_list);
    std::optional<fluid::GridSize> explicit_grid;
    if (!opt->grid_size.empty()) explicit_grid = parse_grid_size(opt->grid_size);
    const auto loaded = load_case_or_report("fluid", opt->case_path, opt->sets, ctx);
    if (!loaded) return;
    const io::CaseSpec& c = *loaded;
    const double d = c.bed.diameter, di = c.intruder_diameter();
    const double rho = c.bed.density, P0 = c.flow.pressure, gamma0 = c.flow.shear_rate;
    const theory::FluidAnalogue f =
        theory::granular_fluid_analogue(d, di, rho, P0, gamma0, opt->packing_fraction);
    const double uscale = theory::slip_velocity_scale(gamma0, di, d);
    std::filesystem::create_directories(opt->out);

    fluid::Problem base(f, 0.0);
    base.wall = opt->wall == "free-slip" ? fluid::Wall::FreeSlip : fluid::Wall::NoSlip;
    base.grid = opt->grid == "fine"     ? fluid::GridLevel::Fine
                : opt->grid == "medium" ? fluid::GridLevel::Medium
                                        : fluid::GridLevel::Coarse;
    base.grid_size = explicit_grid;
    base.upwind = opt->far_field == "limited";
    base.outer_radius = opt->outer_radius;
    if (opt->outer_condition == "outflow") base.outer = fluid::OuterBoundary::Outflow;
    base.memory_limit = opt->memory_limit_gb * 1e9;

    const fluid::Estimate est = fluid::estimate(base);
    std::cerr << fmt::format(
        "granlift fluid: grid {}x{}x{} (r, theta, phi; half domain), {} unknowns; estimated "
        "{:.2f} GB and ~{:.0f} s per slip velocity\n",
        est.grid.n_r, est.grid.n_theta, est.grid.n_phi, est.unknowns, est.memory_bytes / 1e9,
        est.seconds);
    if (est.memory_bytes > base.memory_limit)
      throw std::runtime_error(fmt::format("estimated memory {:.2f} GB exceeds --memory-limit {:.2f} GB",
                                           est.memory_bytes / 1e9, opt->memory_limit_gb));

    // One row per slip: slip_scaled = u_s/(gamma0 (d_i+d)); lift/drag along
    // +z/+x; reynolds = rho d_i u_s/eta and drag_coefficient = 8|F_D|/(rho
    // pi d_i^2 u_s^2) with the grains' rho (paper Sec. 3.2, as results.csv
    // drag_law.*); then the analogue's parameters and the solver's settings,
    // the same on every row (read by the report and fluid_data.py). The
    // surface scalars are those of the granular summary's "neighbourhood"
    // (measure/neighbourhood.hpp), from the fluid's surface map; pressures
    // are absolute (P0 added, paper Sec. 2.2), as the paper compares them.
    // outer_radius is in units of a.
    static constexpr io::CsvColumn kColumns[] = {
        {"slip_velocity", "m/s"}, {"slip_scaled", "1"}, {"lift", "N"}, {"drag", "N"},
        {"torque_y", "N m"}, {"lift_leading_hemisphere", "N"}, {"lift_positive_pressure", "N"},
        {"reynolds", "1"}, {"drag_coefficient", "1"}, {"leading_abs_P_z", "Pa"},
        {"trailing_min_pressure", "Pa"}, {"abs_P_z", "N"}, {"abs_tau_z", "N"},
        {"passes_over_top", "1"},
        {"d", "m"}, {"rho", "kg/m3"},
        {"rho_f", "kg/m3"}, {"eta", "Pa s"}, {"a", "m"}, {"gamma0", "1/s"}, {"P0", "Pa"},
        {"wall", ""}, {"grid", ""}, {"grid_size", ""}, {"far_field", ""}, {"outer_radius", "1"},
        {"outer_condition", ""}};
    const std::string csv_path = opt->out + "/fluid.csv";
    io::write_units_sidecar(csv_path, kColumns);
    // The table is rewritten whole (atomically) after each slip: a reader
    // during the run sees the slips done so far, never a half-written row.
    std::string table = io::csv_header(kColumns) + "\n";
    io::write_file_atomically(csv_path, table);  // no rows yet (not a former run's)
    const std::string parameters = fmt::format(
        "{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{},{},{}x{}x{},{},{:g},{}", d, rho,
        f.density, f.viscosity, f.radius, gamma0, P0, opt->wall, explicit_grid ? "explicit" : opt->grid,
        est.grid.n_r, est.grid.n_theta, est.grid.n_phi, opt->far_field, opt->outer_radius,
        opt->outer_condition);
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t q = 0; q < slips.size(); ++q) {
      fluid::Problem p = base;
      p.slip_velocity = slips[q];
      const double done = static_cast<double>(q) / static_cast<double>(slips.size());
      auto progress = [&](std::string_view stage, double frac, double eta) {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double left = static_cast<double>(slips.size() - q - 1) * est.seconds + std::max(eta, 0.0);
        std::cerr << fmt::format("  u_s={:g} m/s [{}/{}] {} {:.0f}%  elapsed {:.0f} s, ETA {:.0f} s\n",
                                 slips[q], q + 1, slips.size(), stage,
                                 100.0 * (done + frac / static_cast<double>(slips.size())), el, left);
      };
      const fluid::Result r = fluid::solve(p, progress);
      const double reynolds = theory::intruder_reynolds(rho, di, slips[q], f.viscosity);
      const double drag_coefficient =
          slips[q] != 0 ? theory::drag_coefficient(r.drag, rho, di, slips[q]) : NAN;
      std::vector<measure::SurfaceBin> bins;
      for (const auto& c : r.surface) {
        measure::SurfaceBin b;
        b.theta = c.theta; b.phi = c.phi;
        b.nx = c.nx; b.ny = c.ny; b.nz = c.nz;
        b.area = c.area;
        b.pressure = c.pressure;
        b.shear_x = c.shear_x; b.shear_y = c.shear_y; b.shear_z = c.shear_z;
        b.P_z = c.P_z; b.tau_z = c.tau_z; b.sigma_z = c.sigma_z;
        bins.push_back(b);
      }
      // Pathlines of the y = 0 plane velocity relative to the intruder (RK4,
      // bilinear between the fluid_field points) with the fig-9 seeding of
      // the granular ones (measure::fig9_seeding), on the inflow edge of the
      // sampled window |x| <= field_half_width a.
      const fluid::PlaneFieldVelocity plane(r.field, f.radius);
      const auto lines = measure::integrate_pathlines(
          plane, {plane.x_min(), plane.x_max(), false}, measure::fig9_seeding(di, d, slips[q], gamma0));
      auto nb = measure::neighbourhood_scalars(bins, {}, f.radius, d, slips[q]);
      nb.passes_over_top = measure::passes_over_top(lines, slips[q]);
      table += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},"
                         "{:.10g},{:.10g},{:.10g},{:.10g},{:g},{}\n",
                         slips[q], slips[q] / uscale, r.lift, r.drag, r.torque_y,
                         r.lift_leading_hemisphere, r.lift_positive_pressure, reynolds, drag_coefficient,
                         nb.leading_abs_P_z, nb.trailing_min_pressure, nb.abs_P_z, nb.abs_tau_z,
                         nb.passes_over_top, parameters);
      io::write_file_atomically(csv_path, table);
      const std::string tag = slip_tag(slips[q]);
      fluid::write_surface_csv(opt->out + "/fluid_surface_" + tag + ".csv", r.surface);
      fluid::write_field_csv(opt->out + "/fluid_field_" + tag + ".csv", r.field);
      measure::write_pathlines(opt->out + "/fluid_pathlines_" + tag + ".csv", lines);
    }
    ctx.exit_code = 0;
  });
}

}  // namespace granlift::cli
#endif  // GRANLIFT_HAVE_FLUID
