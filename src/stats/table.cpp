#include "stats/table.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace granlift::stats {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(trim(cur));
  return out;
}

std::vector<std::string> split_ws(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream ss(line);
  std::string tok;
  while (ss >> tok) out.push_back(tok);
  return out;
}

// Strict number parse: the whole field, finite.
std::optional<double> parse_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string quote_list(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) out += ", ";
    out += "'" + names[i] + "'";
  }
  return out;
}

std::size_t find_column(const std::vector<std::string>& header, const std::string& col,
                        const std::string& source) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == col) return i;
  throw TableError(source + ": no column '" + col + "'; available columns: " + quote_list(header));
}

double need_number(const std::string& field, const std::string& source, std::size_t line,
                   const std::string& column) {
  const auto v = parse_number(field);
  if (!v) {
    throw TableError(source + ":" + std::to_string(line) + ": column '" + column + "' value '" +
                     field + "' is not a finite number");
  }
  return *v;
}

bool all_numeric(const std::vector<std::string>& toks) {
  if (toks.empty()) return false;
  for (const auto& t : toks)
    if (!parse_number(t)) return false;
  return true;
}

}  // namespace

ColumnData read_csv_column(const std::string& text, const std::string& source,
                           const ColumnRequest& req) {
  ColumnData out;
  out.format = TableFormat::Csv;
  // A UTF-8 byte-order mark (spreadsheet exports) would otherwise stick to
  // the first header name.
  std::istringstream in(text.rfind("\xEF\xBB\xBF", 0) == 0 ? text.substr(3) : text);
  std::string raw;
  std::size_t lineno = 0, col = 0, header_line = 0;
  bool have_header = false;
  while (std::getline(in, raw)) {
    ++lineno;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    auto fields = split_csv(line);
    if (!have_header) {
      for (auto& f : fields)
        if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = f.substr(1, f.size() - 2);
      out.header = fields;
      col = find_column(out.header, req.column, source);
      have_header = true;
      header_line = lineno;
      continue;
    }
    if (fields.size() != out.header.size()) {
      throw TableError(source + ":" + std::to_string(lineno) + ": " +
                       std::to_string(fields.size()) + " fields, but the header (line " +
                       std::to_string(header_line) + ") has " +
                       std::to_string(out.header.size()));
    }
    if (req.skip_until) {
      const double t = need_number(fields[0], source, lineno, out.header[0]);
      if (t < *req.skip_until) {
        ++out.rows_skipped;
        continue;
      }
    }
    out.values.push_back(need_number(fields[col], source, lineno, req.column));
  }
  if (!have_header) throw TableError(source + ": no header row (the file has no data lines)");
  return out;
}

bool looks_like_thermo_log(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::size_t header_width = 0;
  while (std::getline(in, line)) {
    const auto toks = split_ws(line);
    if (header_width) {
      if (toks.size() == header_width && all_numeric(toks)) return true;
      header_width = 0;
    }
    if (!toks.empty() && toks[0] == "Step") header_width = toks.size();
  }
  return false;
}

ColumnData read_thermo_column(const std::string& text, const std::string& source,
                              const ColumnRequest& req) {
  ColumnData out;
  out.format = TableFormat::ThermoLog;
  std::istringstream in(text);
  std::string line;
  std::size_t lineno = 0;
  std::vector<std::string> header;  // of the current block; empty: none
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::size_t col = kNone;  // index of the column in the current block
  std::optional<double> last_step;
  std::vector<std::vector<std::string>> headers_seen;
  bool found = false;
  while (std::getline(in, line)) {
    ++lineno;
    const auto toks = split_ws(line);
    if (!toks.empty() && toks[0] == "Step") {
      header = toks;
      headers_seen.push_back(toks);
      col = kNone;
      for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == req.column) col = i;
      // A later run with a different thermo_style still has the quantity by
      // name, so its rows are appended; the first such header is reported.
      if (col != kNone) {
        if (!found) out.header = header;
        found = true;
      }
      continue;
    }
    if (header.empty()) continue;
    if (!toks.empty() && toks[0].rfind("WARNING", 0) == 0) continue;
    if (toks.size() != header.size() || !all_numeric(toks)) {
      header.clear();  // end of the block ("Loop time ...", blank line, ...)
      continue;
    }
    if (col == kNone) continue;
    const double step = *parse_number(toks[0]);
    if (last_step && step == *last_step) continue;  // run boundary repeats a step
    last_step = step;
    if (req.skip_until && step < *req.skip_until) {
      ++out.rows_skipped;
      continue;
    }
    out.values.push_back(need_number(toks[col], source, lineno, req.column));
  }
  if (headers_seen.empty()) {
    throw TableError(source + ": no thermo table (no line starting with 'Step')");
  }
  if (!found) {
    std::vector<std::string> names;
    for (const auto& h : headers_seen)
      for (const auto& n : h)
        if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    throw TableError(source + ": no thermo column '" + req.column +
                     "'; available columns: " + quote_list(names));
  }
  return out;
}

ColumnData read_column(const std::string& path, const ColumnRequest& req) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw TableError("cannot read '" + path + "': no such file");
  if (fs::is_directory(path, ec)) throw TableError("cannot read '" + path + "': it is a directory");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw TableError("cannot read '" + path + "': cannot open it");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw TableError("cannot read '" + path + "': read error");
  const std::string text = ss.str();
  switch (req.format) {
    case TableFormat::Csv:
      return read_csv_column(text, path, req);
    case TableFormat::ThermoLog:
      return read_thermo_column(text, path, req);
    case TableFormat::Auto:
      break;
  }
  return looks_like_thermo_log(text) ? read_thermo_column(text, path, req)
                                     : read_csv_column(text, path, req);
}

}  // namespace granlift::stats
