#pragma once
// One CSV line -> cells (RFC 4180 quoting), for tests that read the CSV
// files granlift writes.
#include <string>
#include <vector>

namespace granlift::test_support {

inline std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out{""};
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q && c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
    else if (c == '"') q = !q;
    else if (c == ',' && !q) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

}  // namespace granlift::test_support
