#include "datasets/expression.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

namespace mubench {

namespace {

bool IsNameStart(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool IsNameChar(char c) { return IsNameStart(c) || (c >= '0' && c <= '9') || c == '.'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// A character as an error message shows it.
std::string ShowChar(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u < 0x20 || u >= 0x7f) return fmt::format("byte \\x{:02x}", u);
  return fmt::format("'{}'", c);
}

}  // namespace

class ExpressionParser {
 public:
  ExpressionParser(std::string_view text, const std::map<std::string, double, std::less<>>& constants, Expression& out)
      : s_(text), constants_(constants), out_(out) {}

  void Run() {
    SkipSpace();
    if (pos_ == s_.size()) throw ExpressionSyntaxError(0, "empty expression: expected a column name or a number");
    ParseExpr(0);
    SkipSpace();
    if (pos_ != s_.size()) {
      const char c = s_[pos_];
      if (c == ')') throw ExpressionSyntaxError(pos_, "unmatched ')'");
      throw ExpressionSyntaxError(pos_, fmt::format("expected an operator (+ - * /) or the end, found {}", ShowChar(c)));
    }
  }

 private:
  static constexpr int kMaxDepth = 200;  // parentheses and unary signs; keeps the recursion bounded

  void SkipSpace() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
  }

  void Emit(Expression::Op op, double value = 0.0, std::size_t index = 0) { out_.code_.push_back({op, value, index}); }

  void ParseExpr(int depth) {
    ParseTerm(depth);
    while (true) {
      SkipSpace();
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) {
        const char op = s_[pos_++];
        ParseTerm(depth);
        Emit(op == '+' ? Expression::Op::kAdd : Expression::Op::kSub);
      } else {
        return;
      }
    }
  }

  void ParseTerm(int depth) {
    ParseUnary(depth);
    while (true) {
      SkipSpace();
      if (pos_ < s_.size() && (s_[pos_] == '*' || s_[pos_] == '/')) {
        const char op = s_[pos_++];
        ParseUnary(depth);
        Emit(op == '*' ? Expression::Op::kMul : Expression::Op::kDiv);
      } else {
        return;
      }
    }
  }

  void ParseUnary(int depth) {
    SkipSpace();
    if (depth > kMaxDepth) throw ExpressionSyntaxError(pos_, fmt::format("nested deeper than {} levels", kMaxDepth));
    if (pos_ < s_.size() && (s_[pos_] == '-' || s_[pos_] == '+')) {
      const char op = s_[pos_++];
      ParseUnary(depth + 1);
      if (op == '-') Emit(Expression::Op::kNeg);
      return;
    }
    ParsePrimary(depth);
  }

  void ParsePrimary(int depth) {
    SkipSpace();
    if (pos_ == s_.size()) throw ExpressionSyntaxError(pos_, "unexpected end: expected a column name, a number or '('");
    const char c = s_[pos_];
    if (c == '(') {
      const std::size_t open = pos_++;
      ParseExpr(depth + 1);
      SkipSpace();
      if (pos_ == s_.size() || s_[pos_] != ')')
        throw ExpressionSyntaxError(pos_ == s_.size() ? open : pos_,
                                    pos_ == s_.size() ? "'(' is never closed" : fmt::format("expected ')', found {}", ShowChar(s_[pos_])));
      ++pos_;
      return;
    }
    if (IsDigit(c) || (c == '.' && pos_ + 1 < s_.size() && IsDigit(s_[pos_ + 1]))) return ParseNumber();
    if (IsNameStart(c)) {
      const std::size_t start = pos_;
      while (pos_ < s_.size() && IsNameChar(s_[pos_])) ++pos_;
      std::string_view name = s_.substr(start, pos_ - start);
      if (name.back() == '.') throw ExpressionSyntaxError(pos_ - 1, fmt::format("name '{}' ends with '.'", name));
      if (auto it = constants_.find(name); it != constants_.end()) {
        Emit(Expression::Op::kConst, it->second);
        if (std::find(out_.constants_used_.begin(), out_.constants_used_.end(), name) == out_.constants_used_.end())
          out_.constants_used_.emplace_back(name);
      } else {
        Column(std::string(name));
      }
      return;
    }
    if (c == '`') {
      const std::size_t open = pos_++;
      std::string name;
      while (true) {
        if (pos_ == s_.size()) throw ExpressionSyntaxError(open, "'`' is never closed");
        if (s_[pos_] == '`') {
          if (pos_ + 1 < s_.size() && s_[pos_ + 1] == '`') {
            name += '`';
            pos_ += 2;
            continue;
          }
          ++pos_;
          break;
        }
        name += s_[pos_++];
      }
      if (name.empty()) throw ExpressionSyntaxError(open, "empty column name ``");
      Column(std::move(name));
      return;
    }
    if (c == ')') throw ExpressionSyntaxError(pos_, "unexpected ')': expected a column name, a number or '('");
    if (c == '*' || c == '/') throw ExpressionSyntaxError(pos_, fmt::format("operator {} lacks its left operand", ShowChar(c)));
    throw ExpressionSyntaxError(pos_, fmt::format("expected a column name, a number or '(', found {}{}", ShowChar(c),
                                                  c == '"' || c == '\'' ? " (quote a column name with backticks: `name`)" : ""));
  }

  void ParseNumber() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() && IsDigit(s_[pos_])) ++pos_;
    if (pos_ < s_.size() && s_[pos_] == '.') {
      ++pos_;
      while (pos_ < s_.size() && IsDigit(s_[pos_])) ++pos_;
    }
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      std::size_t p = pos_ + 1;
      if (p < s_.size() && (s_[p] == '+' || s_[p] == '-')) ++p;
      if (p == s_.size() || !IsDigit(s_[p])) throw ExpressionSyntaxError(pos_, "exponent without digits");
      while (p < s_.size() && IsDigit(s_[p])) ++p;
      pos_ = p;
    }
    if (pos_ < s_.size() && (IsNameChar(s_[pos_]) || s_[pos_] == '`'))
      throw ExpressionSyntaxError(pos_, fmt::format("unexpected {} after the number '{}' (a column name starting with a digit "
                                                    "needs backticks: `{}...`)",
                                                    ShowChar(s_[pos_]), s_.substr(start, pos_ - start), s_.substr(start, pos_ - start)));
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(s_.data() + start, s_.data() + pos_, v);
    if (ec != std::errc() || ptr != s_.data() + pos_ || !std::isfinite(v))
      throw ExpressionSyntaxError(start, fmt::format("number '{}' is out of range", s_.substr(start, pos_ - start)));
    Emit(Expression::Op::kConst, v);
  }

  void Column(std::string name) {
    auto& cols = out_.columns_;
    auto it = std::find(cols.begin(), cols.end(), name);
    const auto index = static_cast<std::size_t>(it - cols.begin());
    if (it == cols.end()) cols.push_back(std::move(name));
    Emit(Expression::Op::kColumn, 0.0, index);
  }

  std::string_view s_;
  const std::map<std::string, double, std::less<>>& constants_;
  Expression& out_;
  std::size_t pos_ = 0;
};

Expression Expression::Parse(std::string_view text, const std::map<std::string, double, std::less<>>& constants) {
  Expression e;
  ExpressionParser(text, constants, e).Run();
  return e;
}

std::vector<double> Expression::Evaluate(const std::vector<const std::vector<double>*>& inputs, std::size_t rows) const {
  if (inputs.size() != columns_.size())
    throw std::invalid_argument(fmt::format("Expression::Evaluate: {} inputs for {} columns", inputs.size(), columns_.size()));
  for (const auto* in : inputs)
    if (!in || in->size() < rows) throw std::invalid_argument("Expression::Evaluate: an input column is shorter than rows");
  // A stack of whole columns; a constant stays a scalar until it meets a column.
  struct Value {
    bool scalar = true;
    double c = 0.0;
    std::vector<double> v;
    double at(std::size_t r) const { return scalar ? c : v[r]; }
  };
  std::vector<Value> stack;
  auto check = [](double x, std::size_t r, const char* what) {
    if (std::isinf(x)) throw ExpressionEvalError(r, fmt::format("{} overflows the range of doubles", what));
  };
  for (const Instr& in : code_) {
    switch (in.op) {
      case Op::kConst:
        stack.push_back({true, in.value, {}});
        break;
      case Op::kColumn: {
        const auto& col = *inputs[in.index];
        stack.push_back({false, 0.0, std::vector<double>(col.begin(), col.begin() + static_cast<std::ptrdiff_t>(rows))});
        break;
      }
      case Op::kNeg: {
        Value& a = stack.back();
        if (a.scalar) a.c = -a.c;
        else
          for (double& x : a.v) x = -x;
        break;
      }
      default: {
        Value b = std::move(stack.back());
        stack.pop_back();
        Value& a = stack.back();
        const Op op = in.op;
        const char* what = op == Op::kAdd ? "a sum" : op == Op::kSub ? "a difference" : op == Op::kMul ? "a product" : "a quotient";
        auto apply = [&](double x, double y, std::size_t r) {
          double z = 0.0;
          switch (op) {
            case Op::kAdd: z = x + y; break;
            case Op::kSub: z = x - y; break;
            case Op::kMul: z = x * y; break;
            default:
              if (y == 0.0) throw ExpressionEvalError(r, "division by zero");
              z = x / y;
          }
          check(z, r, what);
          return z;
        };
        if (a.scalar && b.scalar) {
          // Constant folding; an error here concerns every row, reported at the first.
          a.c = apply(a.c, b.c, 0);
        } else {
          if (a.scalar) {
            a.v.assign(rows, a.c);
            a.scalar = false;
          }
          for (std::size_t r = 0; r < rows; ++r) a.v[r] = apply(a.v[r], b.at(r), r);
        }
      }
    }
  }
  Value& top = stack.back();
  if (top.scalar) return std::vector<double>(rows, top.c);
  return std::move(top.v);
}

double Expression::EvaluateOne(const std::vector<double>& values) const {
  std::vector<std::vector<double>> cols;
  cols.reserve(values.size());
  for (double v : values) cols.push_back({v});
  std::vector<const std::vector<double>*> inputs;
  for (const auto& c : cols) inputs.push_back(&c);
  return Evaluate(inputs, 1).at(0);
}

}  // namespace mubench
