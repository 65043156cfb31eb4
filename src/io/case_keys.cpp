// The table of the case file's keys (io/case_keys.hpp).
#include "io/case_keys.hpp"

#include "io/case_limits.hpp"

namespace granlift::io::case_table {
namespace {

template <class Enum>
KeyDef choice_key(std::string_view sec, std::string_view name, std::string_view comment,
                  std::vector<std::string_view> choices,
                  std::function<Enum&(CaseSpec&)> ref) {
  // Choices are listed in the order of the enum's values.
  auto names = choices;
  return KeyDef{sec,
                name,
                Kind::Choice,
                comment,
                choices,
                [ref, names](const CaseSpec& c) -> Value {
                  auto& cc = const_cast<CaseSpec&>(c);
                  return std::string(names.at(static_cast<std::size_t>(ref(cc))));
                },
                [ref, names](CaseSpec& c, const Value& v) {
                  const auto& s = std::get<std::string>(v);
                  for (std::size_t i = 0; i < names.size(); ++i)
                    if (names[i] == s) ref(c) = static_cast<Enum>(i);
                }};
}

}  // namespace

#define GL_REAL(sec, field, member, comment)                                      \
  KeyDef {                                                                        \
    #sec, #field, Kind::Real, comment, {},                                        \
        [](const CaseSpec& c) -> Value { return c.member.field; },               \
        [](CaseSpec& c, const Value& v) { c.member.field = std::get<double>(v); } \
  }

const std::vector<KeyDef>& keys() {
  // Immutable description of the layout (constant data, not state), built
  // on first use.
  static const std::vector<KeyDef> k = [] {
    std::vector<KeyDef> v;
    v.push_back(GL_REAL(bed, diameter, bed, "m, mean bed particle diameter d"));
    v.push_back(GL_REAL(bed, polydispersity, bed, "+- fraction of d, uniform distribution"));
    v.push_back(GL_REAL(bed, density, bed, "kg/m3, particle density (bed and intruder)"));
    v.push_back(GL_REAL(material, youngs_modulus, material, "Pa, Young's modulus E"));
    v.push_back(GL_REAL(material, poisson_ratio, material, "Poisson's ratio nu"));
    v.push_back(GL_REAL(material, friction, material, "particle friction coefficient mu_p"));
    v.push_back(GL_REAL(material, restitution, material, "coefficient of restitution e"));
    v.push_back(GL_REAL(intruder, size_ratio, intruder, "R = d_i / d"));
    v.push_back(choice_key<IntruderMotion>(
        "intruder", "motion", "vertical degree of freedom of the intruder",
        {"fixed", "free_z", "spring_z"},
        [](CaseSpec& c) -> IntruderMotion& { return c.intruder.motion; }));
    v.push_back(GL_REAL(intruder, spring_stiffness, intruder, "N/m, vertical spring (spring_z)"));
    v.push_back(choice_key<IntruderRotation>(
        "intruder", "rotation", "rotation of the intruder about y", {"none", "free", "imposed"},
        [](CaseSpec& c) -> IntruderRotation& { return c.intruder.rotation; }));
    v.push_back(GL_REAL(intruder, angular_velocity_scaled, intruder,
                        "omega0* = omega0 / gamma0 about +y (rotation = \"imposed\")"));
    v.push_back(GL_REAL(flow, pressure, flow, "Pa, overburden pressure P0"));
    v.push_back(GL_REAL(flow, shear_rate, flow, "1/s, imposed shear rate gamma0"));
    v.push_back(GL_REAL(flow, slip_velocity, flow, "m/s, u_s = -u0"));
    v.push_back(KeyDef{"flow", "slip_velocity_scaled", Kind::OptionalReal,
                       "u*_s = u_s / (gamma0 (d_i + d)); replaces slip_velocity",
                       {},
                       [](const CaseSpec& c) -> Value {
                         if (c.flow.slip_velocity_scaled) return *c.flow.slip_velocity_scaled;
                         return std::monostate{};
                       },
                       [](CaseSpec& c, const Value& v) {
                         if (std::holds_alternative<double>(v))
                           c.flow.slip_velocity_scaled = std::get<double>(v);
                         else
                           c.flow.slip_velocity_scaled.reset();
                       }});
    v.push_back(GL_REAL(domain, length, domain, "l_x / d_i, streamwise (periodic)"));
    v.push_back(GL_REAL(domain, width, domain, "l_y / d_i, spanwise (periodic)"));
    v.push_back(GL_REAL(domain, height, domain, "l_z / d_i, between the walls"));
    v.push_back(GL_REAL(controller, gain, controller, "K~_s, dimensionless stabilising gain"));
    v.push_back(GL_REAL(controller, exclusion_radius, controller,
                        "in d_i, no control within this radius of the intruder"));
    v.push_back(GL_REAL(run, time_step, run, "s"));
    v.push_back(GL_REAL(run, pressure_time, run, "s, phase 1: walls under +-P0"));
    v.push_back(GL_REAL(run, settle_time, run, "s, phase 2: fixed volume, not measured"));
    v.push_back(GL_REAL(run, measure_time, run, "s, phase 3: fixed volume, averaged"));
    v.push_back(GL_REAL(run, sample_interval, run, "s, between samples in phase 3"));
    v.push_back(GL_REAL(run, target_sem, run,
                        "target standard error of F*_L: phase 3 is lengthened until it is reached "
                        "(0 = off)"));
    v.push_back(GL_REAL(run, max_measure_time, run,
                        "s, the longest phase 3 with run.target_sem (0 = 4 x run.measure_time)"));
    v.push_back(KeyDef{"run", "seed", Kind::Integer, "random seed (>= 0)", {},
                       [](const CaseSpec& c) -> Value {
                         return static_cast<std::int64_t>(c.run.seed);
                       },
                       [](CaseSpec& c, const Value& v) {
                         c.run.seed = static_cast<std::uint64_t>(std::get<std::int64_t>(v));
                       }});
    v.push_back(KeyDef{"run", "threads", Kind::Integer, "OpenMP threads, 0 = all cores", {},
                       [](const CaseSpec& c) -> Value {
                         return static_cast<std::int64_t>(c.run.threads);
                       },
                       [](CaseSpec& c, const Value& v) {
                         c.run.threads = static_cast<int>(std::get<std::int64_t>(v));
                       }});
    v.push_back(GL_REAL(output, checkpoint_interval, output, "simulated s, 0 = off"));
    v.push_back(GL_REAL(output, snapshot_interval, output, "simulated s, 0 = off"));
    v.push_back(KeyDef{"output", "surface_bins", Kind::Integer,
                       "about this many equal-area bins on the intruder surface (stress maps)", {},
                       [](const CaseSpec& c) -> Value {
                         return static_cast<std::int64_t>(c.output.surface_bins);
                       },
                       [](CaseSpec& c, const Value& v) {
                         // Clamped so that a huge value fails validation, not wraps.
                         c.output.surface_bins = static_cast<int>(std::clamp<std::int64_t>(
                             std::get<std::int64_t>(v), -1, 1 << 30));
                       }});
    v.push_back(GL_REAL(output, field_bin, output, "in d, xz bin size of the flow field"));
    v.push_back(GL_REAL(output, dump_interval, output,
                        "simulated s between LAMMPS dump files (dumps/), 0 = off"));
    v.push_back(choice_key<VtkCompression>(
        "output", "vtk_compression", "binary arrays of the ParaView files", {"zlib", "none"},
        [](CaseSpec& c) -> VtkCompression& { return c.output.vtk_compression; }));
    return v;
  }();
  return k;
}
#undef GL_REAL

const KeyDef* find_key(std::string_view section, std::string_view name) {
  for (const auto& k : keys())
    if (k.section == section && k.name == name) return &k;
  return nullptr;
}


}  // namespace granlift::io::case_table
