// Expanding a study into cases: each group's points (grid or one at a
// time), resolved through the case-file parser, named, and deduplicated.
#include "study/study.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "study/study_file.hpp"

namespace granlift::study {
namespace {

namespace fs = std::filesystem;

// Points of a group: lists of (key, value) assignments.
using Point = std::vector<std::pair<std::string, std::string>>;

std::vector<Point> product(const std::vector<const Axis*>& axes) {
  std::vector<Point> pts{Point{}};
  for (const Axis* a : axes) {
    std::vector<Point> next;
    for (const auto& p : pts)
      for (const auto& vals : a->values) {
        Point q = p;
        for (std::size_t k = 0; k < a->keys.size(); ++k) q.emplace_back(a->keys[k], vals[k]);
        next.push_back(std::move(q));
      }
    pts = std::move(next);
  }
  return pts;
}

std::vector<Point> expand(const Group& g) {
  std::vector<const Axis*> all, cross, single;
  for (const auto& a : g.axes) {
    all.push_back(&a);
    (a.cross ? cross : single).push_back(&a);
  }
  if (g.mode == "grid") return product(all);
  // one_at_a_time: every single-axis value alone (around the base), each
  // crossed with the product of the `cross = true` axes.
  std::vector<Point> out;
  for (const auto& c : product(cross)) {
    if (g.include_base) out.push_back(c);
    for (const Axis* a : single)
      for (const auto& vals : a->values) {
        Point q = c;
        for (std::size_t k = 0; k < a->keys.size(); ++k) q.emplace_back(a->keys[k], vals[k]);
        out.push_back(std::move(q));
      }
  }
  return out;
}

std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

std::string case_hash(const io::CaseSpec& c) {
  // run.threads does not change the simulation; it is set per machine.
  auto j = io::case_to_json(c);
  j["run"].erase("threads");
  const std::uint64_t h = fnv1a(j.dump());
  return fmt::format("{:08x}", static_cast<std::uint32_t>(h ^ (h >> 32)));
}

std::string case_name(const io::CaseSpec& c) {
  const auto j = io::case_to_json(c);
  const auto d = io::case_to_json(io::CaseSpec{});
  static constexpr std::string_view kPhysics[] = {"bed", "material", "intruder",
                                                  "flow", "domain", "controller"};
  std::string slug;
  for (const auto& full : io::case_keys()) {
    const auto dot = full.find('.');
    const std::string sec = full.substr(0, dot), key = full.substr(dot + 1);
    if (std::find(std::begin(kPhysics), std::end(kPhysics), sec) == std::end(kPhysics)) continue;
    if (key == "slip_velocity" && c.flow.slip_velocity_scaled) continue;  // named by u*_s
    const auto& v = j[sec];
    if (!v.contains(key)) continue;
    if (d[sec].contains(key) && d[sec][key] == v[key]) continue;
    std::string text = v[key].is_string() ? v[key].get<std::string>()
                                          : fmt::format("{}", v[key].get<double>());
    std::string part = fmt::format("{}={}", key, text);
    for (auto& ch : part)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '+' ||
            ch == '=' || ch == '_'))
        ch = '_';
    slug += (slug.empty() ? "" : "__") + part;
  }
  if (slug.empty()) slug = "base";
  if (slug.size() > 160) slug.resize(160);  // file names stay well under 255
  return slug + "__" + case_hash(c);
}

Study parse_study(const std::string& text, const std::string& source, const fs::path& base_dir) {
  const StudyFile file = read_study_file(text, source, base_dir);
  Study study;
  study.source = source;
  study.title = file.title;
  const auto& groups = file.groups;
  // Case file texts, read once each.
  std::map<fs::path, std::string> texts;
  auto case_text = [&](const fs::path& p, const std::string& ctx) -> const std::string& {
    auto it = texts.find(p);
    if (it != texts.end()) return it->second;
    std::ifstream in(p, std::ios::binary);
    if (!in || fs::is_directory(p))
      throw StudyError(fmt::format("{}: {}: cannot read case file '{}'", source, ctx, p.string()));
    std::stringstream ss;
    ss << in.rdbuf();
    return texts[p] = ss.str();
  };

  std::map<std::string, std::size_t> by_name;
  for (const auto& g : groups) {
    for (const auto& pt : expand(g)) {
      StudyCase sc;
      sc.case_file = g.base.case_file.value_or(fs::path{});
      sc.overrides = g.base.overrides;
      for (const auto& [k, v] : pt) {
        sc.overrides.push_back(fmt::format("{}={}", k, v));
        sc.varied.push_back(fmt::format("{}={}", k, v));
      }
      const std::string label =
          sc.varied.empty() ? std::string("the base case") : fmt::format("case {}", fmt::join(sc.varied, " "));
      try {
        sc.spec = sc.case_file.empty()
                      ? io::parse_case("", "(paper defaults)", sc.overrides)
                      : io::parse_case(case_text(sc.case_file, fmt::format("group '{}'", g.name)),
                                       sc.case_file.string(), sc.overrides);
      } catch (const io::CaseError& e) {
        throw StudyError(fmt::format("{}: group '{}', {}: {}", source, g.name, label, e.what()));
      }
      sc.name = case_name(sc.spec);
      if (auto it = by_name.find(sc.name); it != by_name.end()) {
        auto& existing = study.cases[it->second].groups;
        if (std::find(existing.begin(), existing.end(), g.name) == existing.end())
          existing.push_back(g.name);
        continue;
      }
      sc.groups = {g.name};
      by_name[sc.name] = study.cases.size();
      study.cases.push_back(std::move(sc));
    }
  }
  return study;
}

Study load_study(const fs::path& path) {
  std::string text;
  try {
    text = io::read_input_file(path.string(), "study file");
  } catch (const io::CaseError& e) {
    throw StudyError(e.what());
  }
  Study s = parse_study(text, path.string(), path.parent_path());
  s.source = path;
  return s;
}

}  // namespace granlift::study
