// The column map's expressions: precedence, signs, parentheses, names, errors.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "datasets/expression.h"

namespace mubench {
namespace {

// Evaluates `text` with columns a = 2, b = 3, c = 5 (and a `Car.CFL.Tire.FrcC.y` = 7).
double Eval(const std::string& text) {
  const Expression e = Expression::Parse(text, {{"k", 10.0}});
  std::vector<double> values;
  for (const auto& c : e.columns()) {
    if (c == "a") values.push_back(2.0);
    else if (c == "b") values.push_back(3.0);
    else if (c == "c") values.push_back(5.0);
    else if (c == "Car.CFL.Tire.FrcC.y") values.push_back(7.0);
    else if (c == "Speed (km/h)") values.push_back(36.0);
    else if (c == "odd`name") values.push_back(11.0);
    else ADD_FAILURE() << "unexpected column " << c;
  }
  return e.EvaluateOne(values);
}

TEST(Expression, Precedence) {
  EXPECT_DOUBLE_EQ(Eval("a + b * c"), 17.0);
  EXPECT_DOUBLE_EQ(Eval("a * b + c"), 11.0);
  EXPECT_DOUBLE_EQ(Eval("c - b - a"), 0.0);       // left-associative
  EXPECT_DOUBLE_EQ(Eval("c / a / 5"), 0.5);       // (5 / 2) / 5
  EXPECT_DOUBLE_EQ(Eval("a + b / c * a"), 3.2);   // 2 + (3 / 5) * 2
  EXPECT_DOUBLE_EQ(Eval("1 - 2 + 3"), 2.0);
}

TEST(Expression, UnaryMinusAndParentheses) {
  EXPECT_DOUBLE_EQ(Eval("-a"), -2.0);
  EXPECT_DOUBLE_EQ(Eval("--a"), 2.0);
  EXPECT_DOUBLE_EQ(Eval("+a"), 2.0);
  EXPECT_DOUBLE_EQ(Eval("-a * b"), -6.0);
  EXPECT_DOUBLE_EQ(Eval("a * -b"), -6.0);
  EXPECT_DOUBLE_EQ(Eval("a - -b"), 5.0);
  EXPECT_DOUBLE_EQ(Eval("-(a + b) * c"), -25.0);
  EXPECT_DOUBLE_EQ(Eval("(a + b) * c"), 25.0);
  EXPECT_DOUBLE_EQ(Eval("((a))"), 2.0);
  EXPECT_DOUBLE_EQ(Eval(" ( a + b ) / ( c - a ) "), 5.0 / 3.0);
}

TEST(Expression, NumbersNamesAndConstants) {
  EXPECT_DOUBLE_EQ(Eval("1.5e3"), 1500.0);
  EXPECT_DOUBLE_EQ(Eval(".5 * a"), 1.0);
  EXPECT_DOUBLE_EQ(Eval("2E-1"), 0.2);
  EXPECT_DOUBLE_EQ(Eval("Car.CFL.Tire.FrcC.y * -1"), -7.0);
  EXPECT_DOUBLE_EQ(Eval("`Speed (km/h)` / 3.6"), 10.0);
  EXPECT_DOUBLE_EQ(Eval("`odd``name`"), 11.0);
  EXPECT_DOUBLE_EQ(Eval("a * k"), 20.0);  // k is a constant, not a column
  const Expression e = Expression::Parse("a * b + a / k", {{"k", 4.0}});
  EXPECT_EQ(e.columns(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(e.constants_used(), (std::vector<std::string>{"k"}));
  // A backticked name is always a column, even when a constant has that name.
  EXPECT_EQ(Expression::Parse("`k`", {{"k", 4.0}}).columns(), (std::vector<std::string>{"k"}));
}

// The error's position (0-based offset) and a part of its message.
void ExpectSyntaxError(const std::string& text, std::size_t offset, const std::string& part) {
  try {
    Expression::Parse(text);
    ADD_FAILURE() << "no error for '" << text << "'";
  } catch (const ExpressionSyntaxError& e) {
    EXPECT_EQ(e.offset(), offset) << text << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << text << ": " << e.what();
  }
}

TEST(Expression, SyntaxErrorsNameThePosition) {
  ExpectSyntaxError("", 0, "empty expression");
  ExpectSyntaxError("a +", 3, "unexpected end");
  ExpectSyntaxError("a + * b", 4, "lacks its left operand");
  ExpectSyntaxError("(a + b", 0, "'(' is never closed");
  ExpectSyntaxError("a + b)", 5, "unmatched ')'");
  ExpectSyntaxError("a b", 2, "expected an operator");
  ExpectSyntaxError("a # b", 2, "expected an operator");
  ExpectSyntaxError("`abc", 0, "'`' is never closed");
  ExpectSyntaxError("1.2.3", 3, "after the number");
  ExpectSyntaxError("2x", 1, "needs backticks");
  ExpectSyntaxError("1e+", 1, "exponent without digits");
  ExpectSyntaxError("Car.", 3, "ends with '.'");
  ExpectSyntaxError("a * \"b\"", 4, "backticks");
  ExpectSyntaxError("1e999", 0, "out of range");
  ExpectSyntaxError("()", 1, "unexpected ')'");
  ExpectSyntaxError(std::string(300, '(') + "a" + std::string(300, ')'), 201, "nested deeper");
}

TEST(Expression, ColumnWiseEvaluation) {
  const Expression e = Expression::Parse("-(x - 1) * 2 / y");
  const std::vector<double> x = {1, 2, 3, std::numeric_limits<double>::quiet_NaN()}, y = {1, 4, 8, 2};
  const auto out = e.Evaluate({&x, &y}, 4);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_DOUBLE_EQ(out[0], 0.0);
  EXPECT_DOUBLE_EQ(out[1], -0.5);
  EXPECT_DOUBLE_EQ(out[2], -0.5);
  EXPECT_TRUE(std::isnan(out[3]));  // not available stays not available
  const auto constant = Expression::Parse("2 * 3").Evaluate({}, 3);
  EXPECT_EQ(constant, (std::vector<double>{6, 6, 6}));
}

TEST(Expression, DivisionByZeroAndOverflowNameTheRow) {
  const Expression e = Expression::Parse("x / (y - 2)");
  const std::vector<double> x = {1, 1, 1, 1}, y = {1, 3, 2, 5};
  try {
    e.Evaluate({&x, &y}, 4);
    ADD_FAILURE() << "no error";
  } catch (const ExpressionEvalError& err) {
    EXPECT_EQ(err.row(), 2u);
    EXPECT_STREQ(err.what(), "division by zero");
  }
  const std::vector<double> big = {1e300, 1e300};
  try {
    Expression::Parse("x * x").Evaluate({&big}, 2);
    ADD_FAILURE() << "no error";
  } catch (const ExpressionEvalError& err) {
    EXPECT_EQ(err.row(), 0u);
    EXPECT_NE(std::string(err.what()).find("overflows"), std::string::npos);
  }
  EXPECT_THROW(Expression::Parse("1 / 0").Evaluate({}, 1), ExpressionEvalError);
  // 0 / 0 is a division by zero too, never a NaN.
  const std::vector<double> zero = {0.0};
  EXPECT_THROW(Expression::Parse("x / x").Evaluate({&zero}, 1), ExpressionEvalError);
}

}  // namespace
}  // namespace mubench
