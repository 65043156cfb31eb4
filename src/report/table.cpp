#include "report/table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace granlift::report {

bool Table::has(const std::string& column) const { return index(column) >= 0; }

int Table::index(const std::string& column) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == column) return static_cast<int>(i);
  return -1;
}

namespace {

// Splits one logical CSV record starting at `pos`; advances `pos` past it
// and counts the lines it spans.
std::vector<std::string> split_record(const std::string& text, std::size_t& pos, int& line,
                                      const std::string& source) {
  std::vector<std::string> fields;
  std::string cur;
  bool quoted = false;
  const int first_line = line;
  while (pos < text.size()) {
    const char c = text[pos++];
    if (quoted) {
      if (c == '"') {
        if (pos < text.size() && text[pos] == '"') {
          cur += '"';
          ++pos;
        } else {
          quoted = false;
        }
      } else {
        if (c == '\n') ++line;
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(cur);
      cur.clear();
    } else if (c == '\n') {
      ++line;
      break;
    } else if (c != '\r') {
      cur += c;
    }
  }
  if (quoted)
    throw TableError(fmt::format("{}:{}: a quoted field is not closed", source, first_line));
  fields.push_back(cur);
  return fields;
}

}  // namespace

Table parse_table(const std::string& text, const std::string& source) {
  Table t;
  t.source = source;
  std::size_t pos = 0;
  int line = 1;
  bool have_header = false;
  while (pos < text.size()) {
    const int this_line = line;
    if (text[pos] == '#') {
      const auto end = text.find('\n', pos);
      const std::size_t stop = end == std::string::npos ? text.size() : end;
      t.comments.push_back(text.substr(pos + 1, stop - pos - 1));
      pos = stop + 1;
      ++line;
      continue;
    }
    auto fields = split_record(text, pos, line, source);
    if (fields.size() == 1 && fields[0].empty()) continue;  // blank line
    if (!have_header) {
      t.header = std::move(fields);
      have_header = true;
      continue;
    }
    if (fields.size() > t.header.size())
      throw TableError(fmt::format("{}:{}: {} fields, but the header has {} columns", source,
                                   this_line, fields.size(), t.header.size()));
    fields.resize(t.header.size());
    t.rows.push_back(std::move(fields));
  }
  if (!have_header) throw TableError(fmt::format("{}: no header line", source));
  return t;
}

std::optional<Table> read_table(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TableError(fmt::format("{}: cannot be read", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_table(ss.str(), path);
}

std::optional<double> to_number(const std::string& cell) {
  const auto b = cell.find_first_not_of(" \t");
  if (b == std::string::npos) return std::nullopt;
  const auto e = cell.find_last_not_of(" \t");
  const std::string s = cell.substr(b, e - b + 1);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE) return std::nullopt;
  return v;
}

}  // namespace granlift::report
