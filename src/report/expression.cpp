#include "report/expression.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

namespace granlift::report {

struct Expression::Node {
  char op = 0;        // 0 number, 'v' column, '~' negation, + - * /
  double number = 0;
  int column = -1;    // index into columns_
  std::shared_ptr<const Node> a, b;
};

namespace {

using NodeP = std::shared_ptr<const Expression::Node>;

class Parser {
 public:
  Parser(const std::string& s, std::vector<std::string>& cols) : s_(s), cols_(cols) {}
  NodeP parse() {
    NodeP n = sum();
    skip();
    if (p_ != s_.size()) fail("an operator (+ - * /) or the end");
    return n;
  }

 private:
  [[noreturn]] void fail(const std::string& expected) const {
    throw ExpressionError(fmt::format("quantity '{}': at character {}: expected {}", s_, p_ + 1,
                                      expected));
  }
  void skip() {
    while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
  }
  NodeP binary(char op, NodeP a, NodeP b) {
    auto n = std::make_shared<Expression::Node>();
    n->op = op;
    n->a = std::move(a);
    n->b = std::move(b);
    return n;
  }
  NodeP sum() {
    NodeP n = product();
    for (;;) {
      skip();
      if (p_ < s_.size() && (s_[p_] == '+' || s_[p_] == '-')) {
        const char op = s_[p_++];
        n = binary(op, n, product());
      } else {
        return n;
      }
    }
  }
  NodeP product() {
    NodeP n = unary();
    for (;;) {
      skip();
      if (p_ < s_.size() && (s_[p_] == '*' || s_[p_] == '/')) {
        const char op = s_[p_++];
        n = binary(op, n, unary());
      } else {
        return n;
      }
    }
  }
  NodeP unary() {
    skip();
    if (p_ < s_.size() && s_[p_] == '-') {
      ++p_;
      auto n = std::make_shared<Expression::Node>();
      n->op = '~';
      n->a = unary();
      return n;
    }
    return atom();
  }
  NodeP atom() {
    skip();
    if (p_ >= s_.size()) fail("a column name, a number or '('");
    const char c = s_[p_];
    if (c == '(') {
      ++p_;
      NodeP n = sum();
      skip();
      if (p_ >= s_.size() || s_[p_] != ')') fail("')'");
      ++p_;
      return n;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const char* begin = s_.c_str() + p_;
      char* end = nullptr;
      const double v = std::strtod(begin, &end);
      if (end == begin) fail("a number");
      p_ += static_cast<std::size_t>(end - begin);
      auto n = std::make_shared<Expression::Node>();
      n->number = v;
      return n;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t b = p_;
      while (p_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[p_])) || s_[p_] == '_' ||
                                s_[p_] == '.'))
        ++p_;
      const std::string name = s_.substr(b, p_ - b);
      auto n = std::make_shared<Expression::Node>();
      n->op = 'v';
      for (std::size_t i = 0; i < cols_.size(); ++i)
        if (cols_[i] == name) n->column = static_cast<int>(i);
      if (n->column < 0) {
        n->column = static_cast<int>(cols_.size());
        cols_.push_back(name);
      }
      return n;
    }
    fail("a column name, a number or '('");
  }

  const std::string& s_;
  std::vector<std::string>& cols_;
  std::size_t p_ = 0;
};

// Value and gradient with respect to the operands.
struct Dual {
  double v = 0;
  std::vector<double> g;
};

Dual eval(const Expression::Node& n, const std::vector<double>& x) {
  Dual r;
  r.g.assign(x.size(), 0.0);
  switch (n.op) {
    case 0:
      r.v = n.number;
      return r;
    case 'v':
      r.v = x[static_cast<std::size_t>(n.column)];
      r.g[static_cast<std::size_t>(n.column)] = 1;
      return r;
    case '~': {
      Dual a = eval(*n.a, x);
      r.v = -a.v;
      for (std::size_t i = 0; i < x.size(); ++i) r.g[i] = -a.g[i];
      return r;
    }
    default:
      break;
  }
  const Dual a = eval(*n.a, x), b = eval(*n.b, x);
  for (std::size_t i = 0; i < x.size(); ++i) {
    switch (n.op) {
      case '+': r.g[i] = a.g[i] + b.g[i]; break;
      case '-': r.g[i] = a.g[i] - b.g[i]; break;
      case '*': r.g[i] = a.g[i] * b.v + a.v * b.g[i]; break;
      default: r.g[i] = (a.g[i] * b.v - a.v * b.g[i]) / (b.v * b.v); break;
    }
  }
  switch (n.op) {
    case '+': r.v = a.v + b.v; break;
    case '-': r.v = a.v - b.v; break;
    case '*': r.v = a.v * b.v; break;
    default: r.v = a.v / b.v; break;
  }
  return r;
}

}  // namespace

Expression::Expression(const std::string& text) : text_(text) {
  Parser p(text_, columns_);
  root_ = p.parse();
}

Measured Expression::evaluate(const std::function<Measured(const std::string&)>& lookup) const {
  std::vector<double> x, se;
  for (const auto& c : columns_) {
    const Measured m = lookup(c);
    x.push_back(m.value);
    se.push_back(m.se);
  }
  const Dual d = eval(*root_, x);
  double var = 0;
  for (std::size_t i = 0; i < x.size(); ++i) var += d.g[i] * d.g[i] * se[i] * se[i];
  return {d.v, std::sqrt(var)};
}

}  // namespace granlift::report
