// `granlift theory CASE --slip LIST`: the fluid-theory curves the paper
// compares the granular lift with (Sec. 3.1, 3.3, Appendix C), for the
// Newtonian analogue of a case: rho_f = rho phi, eta = mu(I) P0 / gamma0,
// a = d_i / 2. Prints CSV (SI units) with one row per slip velocity:
//   slip_velocity      u_s (m/s), as given
//   slip_scaled        u*_s = u_s / (gamma0 (d_i + d))
//   lift_saffman       Saffman (1965), paper eq. C.1 (N)
//   lift_shi_rzehak    Shi & Rzehak (2019), eq. C.2 with McLaughlin J(eps), C.3 (N)
//   lift_leading_hemisphere   Stokes traction on the leading half only (N)
//   lift_positive_pressure    Stokes (P>0, tau=0) modification (N)
//   drag_stokes        -6 pi eta a u_s (N)
// The header is the first line of stdout; the analogue's parameters are
// printed on stderr. Exit 2 for a bad command line or case (the message
// names the flag/key).
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "cli/inputs.hpp"
#include "io/case.hpp"
#include "theory/fluid_lift.hpp"
#include "theory/granular_scaling.hpp"
#include "theory/stokes_sphere.hpp"

namespace granlift::cli {
namespace {

struct TheoryOptions {
  std::string case_path;
  std::string slip_list;
  std::vector<std::string> sets;
  double packing_fraction = theory::kDefaultPackingFraction;
};

}  // namespace

void add_theory_command(CLI::App& app, CommandContext& ctx) {
  auto opt = std::make_shared<TheoryOptions>();
  auto* cmd = app.add_subcommand(
      "theory",
      "Fluid-analogue lift and drag for a case (Saffman, Shi-Rzehak, Stokes leading-hemisphere "
      "and (P>0,tau=0) lifts, Stokes drag) at given slip velocities; prints CSV");
  cmd->add_option("CASE", opt->case_path, "case file (TOML)")->required();
  cmd->add_option("--slip", opt->slip_list,
                  "comma-separated slip velocities u_s in m/s, e.g. 0,0.05,0.1 "
                  "(write --slip=-0.1,0.1 when the first is negative)")
      ->required();
  cmd->add_option("--set", opt->sets, "override a case key, section.key=value (repeatable)");
  cmd->add_option("--packing-fraction", opt->packing_fraction,
                  fmt::format("bed packing fraction phi giving rho_f = rho phi (default {:g}), in (0, 1]",
                              theory::kDefaultPackingFraction))
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            double v = 0.0;
            std::size_t pos = 0;
            try {
              v = std::stod(s, &pos);
            } catch (const std::exception&) {
              pos = 0;
            }
            if (pos == 0 || pos != s.size()) return "'" + s + "' is not a number";
            if (v > 0.0 && v <= 1.0) return {};
            return "value " + s + " is not allowed: must be in (0, 1]";
          },
          "in (0, 1]"));
  cmd->callback([opt, &ctx]() {
    const std::vector<double> slips = parse_velocity_list("--slip", opt->slip_list);
    const auto loaded = load_case_or_report("theory", opt->case_path, opt->sets, ctx);
    if (!loaded) return;
    const io::CaseSpec& c = *loaded;
    const double d = c.bed.diameter, di = c.intruder_diameter();
    const double rho = c.bed.density, P0 = c.flow.pressure, gamma0 = c.flow.shear_rate;
    const double I = theory::inertial_number(gamma0, d, P0, rho);
    const double mu = theory::mu_of_I(I);
    const theory::FluidAnalogue f =
        theory::granular_fluid_analogue(d, di, rho, P0, gamma0, opt->packing_fraction);
    const double uscale = theory::slip_velocity_scale(gamma0, di, d);

    // stdout is the CSV alone (header first); what the analogue is goes to
    // stderr.
    std::cerr << fmt::format(
        "granlift theory {}: SI units (slip_velocity m/s; lifts +z and drag +x in N; "
        "slip_scaled = u_s/(gamma0 (d_i+d))); fluid analogue rho_f={:.10g} kg/m3 (phi={:.10g}), "
        "eta={:.10g} Pa s (mu(I)={:.10g}, I={:.10g}), nu={:.10g} m2/s, a={:.10g} m, "
        "gamma0={:.10g} 1/s, P0={:.10g} Pa, d={:.10g} m, d_i={:.10g} m\n",
        opt->case_path, f.density, opt->packing_fraction, f.viscosity, mu, I,
        f.kinematic_viscosity(), f.radius, gamma0, P0, d, di);
    std::cout << "slip_velocity,slip_scaled,lift_saffman,lift_shi_rzehak,"
                 "lift_leading_hemisphere,lift_positive_pressure,drag_stokes\n";
    for (double u : slips) {
      theory::StokesShearFlow s;
      s.viscosity = f.viscosity;
      s.radius = f.radius;
      s.shear_rate = gamma0;
      s.slip_velocity = u;
      s.pressure = P0;
      // "+ 0.0" prints -0 (from u_s = 0) as 0.
      std::cout << fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n",
                               u + 0.0, u / uscale + 0.0, theory::saffman_lift(f, u) + 0.0,
                               theory::shi_rzehak_lift(f, u) + 0.0,
                               theory::leading_hemisphere_lift(s) + 0.0,
                               theory::positive_pressure_lift(s) + 0.0,
                               theory::stokes_drag(s) + 0.0);
    }
    ctx.exit_code = 0;
  });
}

}  // namespace granlift::cli
