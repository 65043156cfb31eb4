#include "report/render.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace granlift::report {

namespace fs = std::filesystem;

std::map<std::string, fs::path> find_figures(const fs::path& dir) {
  std::map<std::string, fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file() || e.path().extension() != ".png") continue;
    const std::string stem = e.path().stem().string();
    const std::string name = stem.substr(0, stem.find('_'));
    // Several files of one figure: the first in name order.
    auto it = out.find(name);
    if (it == out.end() || e.path().filename() < it->second.filename()) out[name] = e.path();
  }
  return out;
}

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) |
                       (static_cast<unsigned char>(in[i + 1]) << 8) | static_cast<unsigned char>(in[i + 2]);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string particle_steps_text(double ps) {
  return ps > 0 ? fmt::format("{:.3g}", ps) : std::string("unknown");
}

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string md_esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '|') o += "\\|";
    else if (c == '\n') o += ' ';
    else o += c;
  }
  return o;
}

std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "+inf" : "-inf";
  return fmt::format("{:.4g}", v);
}

std::string band_text(const Claim& c) {
  const bool lo = std::isfinite(c.lo), hi = std::isfinite(c.hi);
  if (lo && hi && c.lo == c.hi) return fmt::format("= {}", num(c.lo));
  if (lo && hi) return fmt::format("[{}, {}]", num(c.lo), num(c.hi));
  if (lo) return fmt::format("&ge; {}", num(c.lo));
  if (hi) return fmt::format("&le; {}", num(c.hi));
  return "any";
}

std::string plain_band(const Claim& c) {
  std::string s = band_text(c);
  for (auto [from, to] : {std::pair<std::string, std::string>{"&ge;", ">="}, {"&le;", "<="}})
    if (auto p = s.find(from); p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

std::string paper_text(const Claim& c) {
  if (!c.paper_text.empty()) return c.paper_text;
  if (c.paper) return num(*c.paper);
  return "";
}

std::string value_text(const ClaimResult& r) {
  if (!r.value) return "&mdash;";
  std::string s = fmt::format("{} &plusmn; {}", num(r.value->value), num(r.value->se));
  if (r.partial) s += " (partial)";
  return s;
}

std::string what_is_compared(const Claim& c) {
  switch (c.kind) {
    case Kind::Band: return fmt::format("{} ({})", c.cases.quantity, to_string(c.over));
    case Kind::Paired:
      return fmt::format("{} of {} and {}{}{} ({})", to_string(c.combine), c.cases.quantity,
                         c.against.quantity, c.match.empty() ? "" : " matched on ",
                         c.match.empty() ? std::string() : c.match.front() + (c.mirror ? " mirrored" : ""),
                         to_string(c.over));
    case Kind::Monotonic:
      return fmt::format("smallest step of {} along {} ({})", c.cases.quantity, c.along,
                         c.increasing ? "increasing" : "decreasing");
    case Kind::Spread: return fmt::format("largest spread (max - min) of {}", c.cases.quantity);
    case Kind::NotMeasurableYet: return "";
  }
  return "";
}

std::string verdict_class(Verdict v) {
  switch (v) {
    case Verdict::Pass: return "pass";
    case Verdict::Fail: return "fail";
    case Verdict::NotRun: return "notrun";
    case Verdict::NotMeasurableYet: return "notyet";
  }
  return "";
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Counts {
  int pass = 0, fail = 0, notrun = 0, notyet = 0;
  double particle_steps = 0;
};
Counts count(const std::vector<ClaimResult>& rs) {
  Counts c;
  for (const auto& r : rs) {
    switch (r.verdict) {
      case Verdict::Pass: ++c.pass; break;
      case Verdict::Fail: ++c.fail; break;
      case Verdict::NotRun: ++c.notrun; break;
      case Verdict::NotMeasurableYet: ++c.notyet; break;
    }
  }
  return c;
}

// Distinct missing cases over all claims, with their particle-steps.
std::map<std::string, const NeededCase*> all_missing(const std::vector<ClaimResult>& rs) {
  std::map<std::string, const NeededCase*> m;
  for (const auto& r : rs)
    for (const auto& n : r.missing) m.emplace(n.name, &n);
  return m;
}

constexpr const char* kStyle = R"(
body{font-family:sans-serif;margin:1.5em;max-width:1400px;color:#222}
table{border-collapse:collapse;margin:0.5em 0}
td,th{border:1px solid #bbb;padding:3px 6px;vertical-align:top;font-size:90%}
th{background:#eee}
.pass{background:#c8f0c8}.fail{background:#f6c0c0}.notrun{background:#f3e6b0}.notyet{background:#dde}
.claim{display:flex;gap:1.5em;border-top:2px solid #888;padding:0.8em 0}
.claim .text{flex:1 1 55%}.claim .fig{flex:0 0 40%}
.claim img{max-width:100%;border:1px solid #ccc}
.small{font-size:85%;color:#555}
code{background:#f4f4f4}
)";

}  // namespace

std::string render_html(const PageInputs& in) {
  const auto& rs = *in.results;
  const Counts n = count(rs);
  const auto missing = all_missing(rs);
  double missing_ps = 0;
  for (const auto& [name, c] : missing) missing_ps += c->particle_steps;
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  h += "<title>granlift report: " + esc(in.data->dir.string()) + "</title>\n";
  h += "<style>" + std::string(kStyle) + "</style></head><body>\n";
  h += "<h1>The paper's claims against granlift</h1>\n";
  if (!in.stamp.empty()) h += fmt::format("<p class=\"small\">{}</p>\n", esc(in.stamp));
  h += fmt::format("<p>Study directory <code>{}</code>; claims <code>{}</code>; {}.<br>{}</p>\n",
                   esc(in.data->dir.string()), esc(in.claims->source), esc(in.data->study_note),
                   esc(in.figures_note));
  h += fmt::format(
      "<p><span class=\"pass\">&nbsp;{} pass&nbsp;</span> <span class=\"fail\">&nbsp;{} fail&nbsp;</span> "
      "<span class=\"notrun\">&nbsp;{} not run&nbsp;</span> <span class=\"notyet\">&nbsp;{} not "
      "measurable yet&nbsp;</span> of {} claims. Cases still to run for the not-run claims: {} "
      "({} particle-steps).</p>\n",
      n.pass, n.fail, n.notrun, n.notyet, rs.size(), missing.size(), particle_steps_text(missing_ps));
  h += "<p class=\"small\">A claim passes when granlift's value &plusmn; sigma standard errors reaches "
       "the paper's band (for <i>each</i>: every row does). Not run: a case, table or column it needs "
       "is missing. Not measurable yet: granlift does not write the quantity.</p>\n";
  h += "<table><tr><th>id</th><th>paper fig.</th><th>statement</th><th>paper</th><th>band</th>"
       "<th>granlift &plusmn; SE</th><th>verdict</th></tr>\n";
  for (const auto& r : rs) {
    const Claim& c = *r.claim;
    h += fmt::format("<tr><td><a href=\"#{0}\">{0}</a></td><td>{1}</td><td>{2}</td><td>{3}</td><td>{4}</td>"
                     "<td>{5}</td><td class=\"{6}\">{7}</td></tr>\n",
                     esc(c.id), esc(c.paper_figure), esc(c.statement), esc(paper_text(c)),
                     c.kind == Kind::NotMeasurableYet ? "" : band_text(c), value_text(r),
                     verdict_class(r.verdict), to_string(r.verdict));
  }
  h += "</table>\n";
  for (const auto& r : rs) {
    const Claim& c = *r.claim;
    h += fmt::format("<div class=\"claim\" id=\"{}\"><div class=\"text\">\n", esc(c.id));
    h += fmt::format("<h3>{} <span class=\"{}\">&nbsp;{}&nbsp;</span></h3>\n", esc(c.id),
                     verdict_class(r.verdict), to_string(r.verdict));
    h += fmt::format("<p>{}</p>\n", esc(c.statement));
    h += "<table>";
    h += fmt::format("<tr><th>paper figure</th><td>{} (granlift {})</td></tr>", esc(c.paper_figure), esc(c.figure));
    if (c.kind != Kind::NotMeasurableYet) {
      h += fmt::format("<tr><th>compared</th><td><code>{}</code> from {}</td></tr>",
                       esc(what_is_compared(c)), to_string(c.source));
      h += fmt::format("<tr><th>paper</th><td>{} &rarr; band {} (sigma = {})</td></tr>",
                       esc(paper_text(c)), band_text(c), num(c.sigma));
      h += fmt::format("<tr><th>granlift</th><td>{} <span class=\"small\">{}</span></td></tr>",
                       value_text(r), esc(r.value_label));
    }
    if (!c.justification.empty())
      h += fmt::format("<tr><th>tolerance</th><td>{}</td></tr>", esc(c.justification));
    h += "</table>\n";
    if (!r.reasons.empty()) {
      h += "<ul>";
      for (const auto& why : r.reasons) h += "<li>" + esc(why) + "</li>";
      h += "</ul>\n";
    }
    if (!r.missing.empty()) {
      h += fmt::format("<p>Needs {} more case(s), {} particle-steps:</p><table><tr><th>case</th>"
                       "<th>status</th><th>particle-steps</th></tr>",
                       r.missing.size(), particle_steps_text(r.missing_particle_steps));
      const std::size_t shown = std::min<std::size_t>(r.missing.size(), 12);
      for (std::size_t i = 0; i < shown; ++i)
        h += fmt::format("<tr><td><code>{}</code></td><td>{}</td><td>{}</td></tr>", esc(r.missing[i].name),
                         esc(r.missing[i].status), particle_steps_text(r.missing[i].particle_steps));
      if (shown < r.missing.size())
        h += fmt::format("<tr><td colspan=\"3\">... and {} more</td></tr>", r.missing.size() - shown);
      h += "</table>\n";
    }
    if (!r.items.empty()) {
      h += "<details><summary>rows</summary><table><tr><th>row</th><th>value &plusmn; SE</th><th>in band</th></tr>";
      for (const auto& it : r.items)
        h += fmt::format("<tr><td><code>{}</code></td><td>{} &plusmn; {}</td><td class=\"{}\">{}</td></tr>",
                         esc(it.label), num(it.m.value), num(it.m.se), it.consistent ? "pass" : "fail",
                         it.consistent ? "yes" : "no");
      h += "</table></details>\n";
    }
    h += "</div><div class=\"fig\">";
    if (auto f = in.figures.find(c.figure); f != in.figures.end())
      h += fmt::format("<img alt=\"{}\" src=\"data:image/png;base64,{}\">", esc(c.figure),
                       base64(read_file(f->second)));
    else
      h += fmt::format("<p class=\"small\">(no figure {} drawn)</p>", esc(c.figure));
    h += "</div></div>\n";
  }
  h += "</body></html>\n";
  return h;
}

std::string render_markdown(const PageInputs& in, const fs::path& md_dir, bool link_figures) {
  const auto& rs = *in.results;
  const Counts n = count(rs);
  const auto missing = all_missing(rs);
  double missing_ps = 0;
  for (const auto& [name, c] : missing) missing_ps += c->particle_steps;
  std::string m;
  m += "# The paper's claims against granlift\n\n";
  if (!in.stamp.empty()) m += fmt::format("{}\n\n", in.stamp);
  m += fmt::format("Study directory `{}`; claims `{}`; {}. {}\n\n", in.data->dir.string(),
                   in.claims->source, in.data->study_note, in.figures_note);
  m += fmt::format("{} pass, {} fail, {} not run, {} not measurable yet, of {} claims. Cases still to "
                   "run for the not-run claims: {} ({} particle-steps).\n\n",
                   n.pass, n.fail, n.notrun, n.notyet, rs.size(), missing.size(),
                   particle_steps_text(missing_ps));
  m += "| id | paper fig. | statement | paper | band | granlift ± SE | verdict |\n";
  m += "|---|---|---|---|---|---|---|\n";
  for (const auto& r : rs) {
    const Claim& c = *r.claim;
    std::string v = r.value ? fmt::format("{} ± {}{}", num(r.value->value), num(r.value->se),
                                          r.partial ? " (partial)" : "")
                            : "—";
    m += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", c.id, md_esc(c.paper_figure),
                     md_esc(c.statement), md_esc(paper_text(c)),
                     c.kind == Kind::NotMeasurableYet ? "" : plain_band(c), v, to_string(r.verdict));
  }
  m += "\n";
  for (const auto& r : rs) {
    const Claim& c = *r.claim;
    m += fmt::format("## {} — {}\n\n{}\n\n", c.id, to_string(r.verdict), c.statement);
    if (c.kind != Kind::NotMeasurableYet) {
      m += fmt::format("- compared: `{}` from {}\n", what_is_compared(c), to_string(c.source));
      m += fmt::format("- paper: {} → band {} (sigma = {})\n", paper_text(c), plain_band(c), num(c.sigma));
      if (r.value)
        m += fmt::format("- granlift: {} ± {}{} ({})\n", num(r.value->value), num(r.value->se),
                         r.partial ? " (partial)" : "", r.value_label);
    }
    if (!c.justification.empty()) m += fmt::format("- tolerance: {}\n", c.justification);
    for (const auto& why : r.reasons) m += fmt::format("- {}\n", why);
    if (!r.missing.empty()) {
      m += fmt::format("- needs {} more case(s), {} particle-steps: ", r.missing.size(),
                       particle_steps_text(r.missing_particle_steps));
      const std::size_t shown = std::min<std::size_t>(r.missing.size(), 12);
      for (std::size_t i = 0; i < shown; ++i)
        m += fmt::format("{}`{}` ({})", i ? ", " : "", r.missing[i].name, r.missing[i].status);
      if (shown < r.missing.size()) m += fmt::format(" and {} more", r.missing.size() - shown);
      m += "\n";
    }
    if (auto f = in.figures.find(c.figure); f != in.figures.end() && link_figures) {
      std::error_code ec;
      auto rel = fs::relative(f->second, md_dir, ec);
      m += fmt::format("\n![{}]({})\n", c.figure, (ec ? f->second : rel).generic_string());
    }
    m += "\n";
  }
  return m;
}

}  // namespace granlift::report
