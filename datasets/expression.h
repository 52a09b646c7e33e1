#pragma once
// Arithmetic expressions over the columns of a log (docs/import.md): the
// column map of `mubench import` computes each dataset column from one.
//
// Grammar (recursive descent, usual precedence, left-associative):
//   expr    := term (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*
//   unary   := ('-' | '+') unary | primary
//   primary := NUMBER | NAME | '`' QUOTED '`' | '(' expr ')'
//   NUMBER  := digits ['.' digits] [('e'|'E') ['+'|'-'] digits]  (also '.5')
//   NAME    := [A-Za-z_][A-Za-z0-9_.]*   e.g. Car.CFL.Tire.FrcC.y
//   QUOTED  := any characters but '`'; '``' stands for one '`'  e.g. `Speed (km/h)`
// A bare NAME that is one of the constants given to Parse is that constant; any
// other NAME, and every backticked name, is a column.
//
// Evaluation runs column-wise (a small stack machine over whole columns), so a
// 100,000-row log costs a few passes over its doubles. A division by zero or a
// result out of the range of doubles is an error naming the row; NaN inputs
// ("not available") propagate as NaN.
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mubench {

/// A syntax error: `offset` is the 0-based character position in the text.
class ExpressionSyntaxError : public std::runtime_error {
 public:
  ExpressionSyntaxError(std::size_t offset, const std::string& what) : std::runtime_error(what), offset_(offset) {}
  std::size_t offset() const { return offset_; }

 private:
  std::size_t offset_;
};

/// An evaluation error (division by zero, overflow) at `row` (0-based).
class ExpressionEvalError : public std::runtime_error {
 public:
  ExpressionEvalError(std::size_t row, const std::string& what) : std::runtime_error(what), row_(row) {}
  std::size_t row() const { return row_; }

 private:
  std::size_t row_;
};

class Expression {
 public:
  /// Parses `text`; bare names found in `constants` become those numbers.
  /// Throws ExpressionSyntaxError with the position of the offending character.
  static Expression Parse(std::string_view text, const std::map<std::string, double, std::less<>>& constants = {});

  /// The columns the expression reads, in order of first appearance.
  const std::vector<std::string>& columns() const { return columns_; }
  /// The constants it uses (bare names resolved through Parse's table).
  const std::vector<std::string>& constants_used() const { return constants_used_; }

  /// Evaluates over `rows` rows; `inputs[i]` holds the values of columns()[i]
  /// (at least `rows` of them). Throws ExpressionEvalError naming the row.
  std::vector<double> Evaluate(const std::vector<const std::vector<double>*>& inputs, std::size_t rows) const;
  /// One row: `values[i]` is the value of columns()[i].
  double EvaluateOne(const std::vector<double>& values) const;

 private:
  enum class Op { kConst, kColumn, kNeg, kAdd, kSub, kMul, kDiv };
  struct Instr {
    Op op;
    double value = 0.0;     ///< kConst
    std::size_t index = 0;  ///< kColumn
  };
  friend class ExpressionParser;
  std::vector<Instr> code_;  ///< postfix
  std::vector<std::string> columns_, constants_used_;
};

}  // namespace mubench
