// `granlift collide`: one two-sphere impact with the engine's contact law,
// reported as JSON beside elastic Hertz theory -- the check a user runs on a
// material before a study.
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/validators.hpp"
#include "integrate/binary_collision.hpp"

namespace granlift::cli {

void add_collide_command(CLI::App& app, CommandContext& ctx) {
  auto setup = std::make_shared<integrate::CollisionSetup>();
  auto* cmd = app.add_subcommand(
      "collide", "Simulate one two-sphere impact; print restitution, contact time, overlap (JSON)");
  const auto pos = positive();
  cmd->add_option("--d1", setup->d1, "diameter of sphere 1 (m)")->required()->check(pos);
  cmd->add_option("--d2", setup->d2, "diameter of sphere 2 (m)")->required()->check(pos);
  cmd->add_option("--density", setup->density, "particle density (kg/m3)")->required()->check(pos);
  cmd->add_option("--youngs-modulus", setup->youngs_modulus, "Young's modulus Y (Pa)")
      ->required()->check(pos);
  cmd->add_option("--poisson-ratio", setup->poisson_ratio, "Poisson ratio, in [0, 0.5)")
      ->required()
      ->check(number_check("in [0, 0.5)", [](double v) { return v >= 0 && v < 0.5; }));
  cmd->add_option("--restitution", setup->restitution, "coefficient of restitution e, in (0, 1]")
      ->required()
      ->check(number_check("in (0, 1]", [](double v) { return v > 0 && v <= 1; }));
  cmd->add_option("--friction", setup->friction, "friction coefficient mu_p (>= 0)")
      ->required()->check(non_negative());
  cmd->add_option("--speed", setup->speed, "relative approach speed (m/s)")->required()->check(pos);
  cmd->add_option("--angle", setup->angle_deg,
                  "angle between relative velocity and line of centres (deg), in [0, 90)")
      ->check(number_check("in [0, 90) degrees", [](double v) { return v >= 0 && v < 90; }));
  cmd->add_option("--spin", setup->spin, "spin of sphere 1 about the axis normal to the impact plane (rad/s)")
      ->check(number_check("finite", [](double v) { return std::isfinite(v); }));
  cmd->add_option("--dt", setup->time_step, "time step (s); default: Hertz contact time / 2000")
      ->check(non_negative());
  cmd->callback([setup, &ctx]() {
    const auto r = integrate::simulate_collision(*setup);
    nlohmann::json j;
    j["restitution"] = r.restitution;
    j["tangential_restitution"] = r.tangential_restitution ? nlohmann::json(*r.tangential_restitution)
                                                           : nlohmann::json(nullptr);
    j["contact_time"] = r.contact_time;
    j["max_overlap"] = r.max_overlap;
    j["max_normal_force"] = r.max_normal_force;
    j["max_tangential_to_friction_ratio"] = r.max_tangential_ratio;
    j["time_step"] = r.time_step;
    j["steps"] = r.steps;
    j["theory"] = {{"model", "elastic Hertz (no damping)"},
                   {"contact_time", r.theory_contact_time},
                   {"max_overlap", r.theory_max_overlap}};
    j["units"] = {{"contact_time", "s"}, {"max_overlap", "m"}, {"max_normal_force", "N"},
                  {"time_step", "s"}, {"restitution", "1"}};
    j["input"] = {{"d1", setup->d1}, {"d2", setup->d2}, {"density", setup->density},
                  {"youngs_modulus", setup->youngs_modulus}, {"poisson_ratio", setup->poisson_ratio},
                  {"restitution", setup->restitution}, {"friction", setup->friction},
                  {"speed", setup->speed}, {"angle_deg", setup->angle_deg}, {"spin", setup->spin}};
    std::cout << j.dump(2) << "\n";
    ctx.exit_code = 0;
  });
}

}  // namespace granlift::cli
