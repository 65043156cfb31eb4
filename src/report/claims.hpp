#pragma once
// The paper's quantitative claims as data (examples/paper-claims.toml) and
// their parser. docs/report.md describes the format.
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace granlift::report {

// A bad claims file; what() names the file:line, the claim, the key, the
// value and what is allowed.
struct ClaimsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One condition on a row: KEY OP VALUE, or KEY in [v1, v2, ...].
// KEY is a case key (section.key, matched against case.section.key of
// results.csv or the data-set column of fits.csv) or a column name.
struct Filter {
  std::string key;
  std::string op;                   // = != < <= > >= in
  std::vector<std::string> values;  // one, or several for "in"
  std::string text;                 // as written
};

// Which rows: study groups (a row in any of them) and filters (all hold).
struct Selection {
  std::vector<std::string> groups;  // empty = every group
  std::vector<Filter> where;
  std::string quantity;             // expression (see expression.hpp)
};

enum class Source { Results, Fits, Fluid };
enum class Kind { Band, Paired, Monotonic, Spread, NotMeasurableYet };
enum class Over { Each, Mean, Max, Min };
enum class Combine { Difference, Ratio, Sum, ShiftRatio };

struct Claim {
  std::string id;
  std::string figure;         // granlift figure name (fig2, fig12a, figA1, ...)
  std::string paper_figure;   // the paper's figure/section label, for display
  std::string statement;
  Kind kind = Kind::Band;
  Source source = Source::Results;
  Selection cases;            // the rows compared with the paper
  // Band the paper gives: [lo, hi]; open ends are -inf / +inf.
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  std::optional<double> paper;  // the paper's central value, when it gives one
  std::string paper_text;       // how the paper states it (optional)
  std::string justification;    // why this tolerance
  double sigma = 2;             // standard errors allowed outside the band
  Over over = Over::Each;
  // paired
  Selection against;
  Source against_source = Source::Results;  // against.source: its own table (default: source)
  std::vector<std::string> match;  // keys rows are matched on
  bool mirror = false;             // match the first key of `match` at -value
  Combine combine = Combine::Difference;
  // combine = "shift_ratio": a third set, (a - b) / (b - c) with c its row
  // of the same `match` keys (from the table of `against`)
  std::optional<Selection> also;
  // monotonic
  std::string along;
  bool increasing = true;
  // not_measurable_yet
  std::string missing;
  int line = 0;  // in the claims file
};

struct ClaimsFile {
  std::string source;
  std::vector<Claim> claims;
};

ClaimsFile load_claims(const std::string& path);
ClaimsFile parse_claims(const std::string& toml_text, const std::string& source);

const char* to_string(Kind k);
const char* to_string(Source s);
const char* to_string(Over o);
const char* to_string(Combine c);

}  // namespace granlift::report
