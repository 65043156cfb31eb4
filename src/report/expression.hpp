#pragma once
// A claim's quantity: a column of a table or a small arithmetic expression
// of columns and numbers (+ - * / and parentheses), e.g.
//   scaled.lift
//   drag_law.drag_coefficient * drag_law.reynolds
//   zero_crossing_slip_scaled * (size_ratio + 1)
// Evaluated with its standard error by first-order propagation, the
// operands taken as independent.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace granlift::report {

// A bad expression; what() names the expression, the position and what was
// expected.
struct ExpressionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Measured {
  double value = 0;
  double se = 0;  // 0 = exact
};

class Expression {
 public:
  // Throws ExpressionError on a syntax error.
  explicit Expression(const std::string& text);
  const std::string& text() const { return text_; }
  // The column names it reads, in order of first use.
  const std::vector<std::string>& columns() const { return columns_; }
  // `lookup(column)` gives each operand's value and SE.
  Measured evaluate(const std::function<Measured(const std::string&)>& lookup) const;

  struct Node;

 private:
  std::string text_;
  std::vector<std::string> columns_;
  std::shared_ptr<const Node> root_;
};

}  // namespace granlift::report
