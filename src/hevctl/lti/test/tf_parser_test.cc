// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/lti/polynomial.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::lti {
namespace {

using std::complex;

// Points away from every pole and zero used below.
const std::vector<complex<double>> kPoints = {
    {0.3, 0.7}, {-1.3, 2.0}, {0.0, 5.0}, {10.0, -3.0}, {-0.05, 0.02}};

// G1(s) = G2(s) at kPoints, relative to max(1, |G2|). The tolerance allows for the
// different rounding of the two representations (coefficients at most degree 8 here).
void expect_same_response(const TransferFunction& g1, const TransferFunction& g2,
                          const std::string& what) {
  for (const auto& s : kPoints) {
    const complex<double> a = g1(s);
    const complex<double> b = g2(s);
    EXPECT_LE(std::abs(a - b), 1e-12 * std::max(1.0, std::abs(b)))
        << what << " at s = " << s << ": " << a << " vs " << b;
  }
}

struct ExactCase {
  const char* text;
  std::vector<double> num;  // expected coefficients, highest power first
  std::vector<double> den;
  const char* source;
};

// Each row: the string, the exact coefficients the parser must produce (rational arithmetic
// without cancellation, see tf_parser.cc), and where the string comes from.
const std::vector<ExactCase> kExactCases = {
    {"6349/(s^3+689.7s^2+1.82e4s+2.54e4)", {6349}, {1, 689.7, 1.82e4, 2.54e4}, "paper eq (17)"},
    {"5e7/(s^5+691.7s^4+1.95e4s^3+6.17e4s^2+5.08e4s+25.4)",
     {5e7},
     {1, 691.7, 1.95e4, 6.17e4, 5.08e4, 25.4},
     "paper eq (28)"},
    {"2/(s^2+s+0.01)", {2}, {1, 1, 0.01}, "paper eq (55), W1"},
    {"5", {5}, {1}, "paper eq (55), W2"},
    {"(100s+1)/(s+100)", {100, 1}, {1, 100}, "paper eq (55), W3"},
    {"(0.23s^7 + 183.7s^6 + 2.1e4s^5 + 5e5s^4 + 2.1e6s^3 + 3.1e6s^2 + 1.53e6s + 770.2)"
     "/(s^7 + 824.4s^6 + 1.15e5s^5 + 5.16e6s^4 + 1.12e8s^3 + 1.23e9s^2 + 1.13e9s + 1.13e7)",
     {0.23, 183.7, 2.1e4, 5e5, 2.1e6, 3.1e6, 1.53e6, 770.2},
     {1, 824.4, 1.15e5, 5.16e6, 1.12e8, 1.23e9, 1.13e9, 1.13e7},
     "paper eq (56), the 7th-order H-infinity controller"},
    {"770.2/1.13e7", {770.2}, {1.13e7}, "paper appendix, zeroth-order controller"},
    {"(1.53e6s + 770.2)/(1.13e9s + 1.13e7)",
     {1.53e6, 770.2},
     {1.13e9, 1.13e7},
     "paper appendix, first-order controller"},
    {"10*(s+1)/(s*(s+2))", {10, 10}, {1, 2, 0}, "header example"},
    {"-s+1", {-1, 1}, {1}, "unary minus"},
    {"1/s", {1}, {1, 0}, "integrator"},
    {"s", {1, 0}, {1}, "differentiator"},
    {"(s+1)^2", {1, 2, 1}, {1}, "power"},
    {"2.5e-3", {2.5e-3}, {1}, "gain"},
    {" ( s + 1 ) / ( s + 2 ) ", {1, 1}, {1, 2}, "whitespace"},
    {"\t(s+1)\n/\r\n(s +2)\f", {1, 1}, {1, 2}, "every kind of whitespace"},
    // Numbers.
    {"12", {12}, {1}, "integer"},
    {"1.5", {1.5}, {1}, "decimal"},
    {".5", {0.5}, {1}, "no integer part"},
    {"5.", {5}, {1}, "no fraction part"},
    {"5e7", {5e7}, {1}, "exponent"},
    {"5E7", {5e7}, {1}, "upper-case exponent"},
    {"1.13e-7", {1.13e-7}, {1}, "negative exponent"},
    {"2.2e+4", {2.2e4}, {1}, "explicit positive exponent"},
    {"007", {7}, {1}, "leading zeros"},
    {"4.9e-324", {4.9e-324}, {1}, "smallest subnormal"},
    {"1.7976931348623157e308", {1.7976931348623157e308}, {1}, "largest double"},
    {"0", {}, {1}, "zero gain: the zero polynomial"},
    {"0/s", {}, {1, 0}, "zero numerator keeps its denominator"},
    // Juxtaposition.
    {"100s", {100, 0}, {1}, "number times s"},
    {"2s^2", {2, 0, 0}, {1}, "'^' binds tighter than juxtaposition"},
    {"(s+1)(s+2)", {1, 3, 2}, {1}, "parentheses juxtaposed"},
    {"10(s+1)", {10, 10}, {1}, "number before '('"},
    {"s(s+1)", {1, 1, 0}, {1}, "s before '('"},
    {"s s", {1, 0, 0}, {1}, "s s"},
    {"2 (s+1)^2 (s+3)", {2, 10, 14, 6}, {1}, "mixed"},
    {"1.95*10^4", {1.95e4}, {1}, "paper's 1.95 . 10^4 notation"},
    // Signs and powers.
    {"--s", {1, 0}, {1}, "double negation"},
    {"+s", {1, 0}, {1}, "unary plus"},
    {"-(s+1)", {-1, -1}, {1}, "negated group"},
    {"-s^2", {-1, 0, 0}, {1}, "-s^2 = -(s^2)"},
    {"-2^2", {-4}, {1}, "-2^2 = -(2^2)"},
    {"1 - -2", {3}, {1}, "binary then unary minus"},
    {"2^10", {1024}, {1}, "constant power"},
    {"s^0", {1}, {1}, "zeroth power"},
    {"0^0", {1}, {1}, "x^0 = 1 for every x"},
    {"(1/s)^2", {1}, {1, 0, 0}, "power of a quotient"},
    // Rational arithmetic, no cancellation.
    {"1/s + 1/s", {2}, {1, 0}, "equal denominators are kept"},
    {"1/s + 1/(s+1)", {2, 1}, {1, 1, 0}, "(ad + cb)/bd"},
    {"s + 1/s", {1, 0, 1}, {1, 0}, "polynomial plus quotient"},
    {"1/s - 1/s", {}, {1, 0}, "difference is zero, denominator kept"},
    {"(s+1)/(s+1)", {1, 1}, {1, 1}, "no cancellation"},
    {"1/(1/s)", {1, 0}, {1}, "(a/b)/(c/d) = ad/bc"},
    {"1/s*2", {2}, {1, 0}, "explicit '*' after '/' is left-associative"},
    {"(s+1)/(s+2)/(s+3)", {1, 1}, {1, 5, 6}, "chained division"},
    {"s^2 + 2*0.5*3s + 9", {1, 3, 9}, {1}, "2 zeta omega s"},
};

TEST(TfParserTest, ExactCoefficients) {
  for (const auto& c : kExactCases) {
    SCOPED_TRACE(std::string(c.text) + "  [" + c.source + "]");
    const TransferFunction g = TransferFunction::parse(c.text);
    EXPECT_EQ(g.num().coefficients(), c.num);
    EXPECT_EQ(g.den().coefficients(), c.den);
    expect_same_response(g, TransferFunction(Polynomial(c.num), Polynomial(c.den)), c.text);
  }
}

TEST(TfParserTest, LargestPower) {
  std::vector<double> expected(65, 0.0);
  expected.front() = 1.0;
  const TransferFunction g = TransferFunction::parse("s^064");  // leading zeros allowed
  EXPECT_EQ(g.num().coefficients(), expected);
  EXPECT_EQ(g.den().coefficients(), (std::vector<double>{1}));
  EXPECT_EQ(TransferFunction::parse("(s+1)^64").num().degree(), 64);
  // C(64, 32), beyond 2^53: the additions round, to a few ulps.
  EXPECT_NEAR(TransferFunction::parse("(s+1)^64").num().coefficient(32), 1832624140942590534.0,
              1e-13 * 1832624140942590534.0);
}

// Strings whose value is checked against a TransferFunction built by hand (from roots,
// operators or coefficients): the representations may differ, the responses must not.
TEST(TfParserTest, SameResponseAsHandBuilt) {
  const Polynomial s{1.0, 0.0};
  const Polynomial one = Polynomial::constant(1.0);
  const auto tf = [](const Polynomial& n, const Polynomial& d) { return TransferFunction(n, d); };
  struct Case {
    const char* text;
    TransferFunction expected;
  };
  const std::vector<Case> cases = {
      {"10*(s+1)/(s*(s+2))",
       TransferFunction(Polynomial::from_roots({-1.0}, 10.0), Polynomial::from_roots({0.0, -2.0}))},
      {"(s+1)(s+2)/((s+3)(s+4))", TransferFunction(Polynomial::from_roots({-1.0, -2.0}),
                                                   Polynomial::from_roots({-3.0, -4.0}))},
      {"1/(s+1) - 1/(s+2)", tf(one, Polynomial{1, 3, 2})},
      {"(s^2 + 0.4s + 4)/((s + 0.5)^3)",
       TransferFunction(Polynomial::from_roots({{-0.2, std::sqrt(3.96)}, {-0.2, -std::sqrt(3.96)}}),
                        Polynomial::from_roots({-0.5, -0.5, -0.5}))},
      {"2/(s^2+s+0.01) * 5 / ((100s+1)/(s+100))",
       TransferFunction(Polynomial{10.0, 1000.0}, Polynomial{100, 101, 2, 0.01})},
      {"1 + 1/s + s/(0.01s + 1)",  // PID with a filtered derivative
       TransferFunction(one, one) + tf(one, s) + tf(s, Polynomial{0.01, 1})},
      {"-(s-1)/(s+1)^2", tf(Polynomial{-1, 1}, Polynomial{1, 2, 1})},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    expect_same_response(TransferFunction::parse(c.text), c.expected, c.text);
  }
}

struct ErrorCase {
  const char* text;
  std::size_t column;
  const char* message_part;
};

const std::vector<ErrorCase> kErrorCases = {
    {"", 1, "empty"},
    {"   ", 4, "empty"},
    {"2/(s^2+s", 9, "expected ')' at column 9 (to close the '(' at column 3"},
    {"(s+1))", 6, "unmatched ')'"},
    {")", 1, "found ')'"},
    {"s+", 3, "after '+', found the end of the input"},
    {"-", 2, "after '-', found the end of the input"},
    {"*s", 1, "expected a number, 's' or '('"},
    {"s*/2", 3, "after '*', found '/'"},
    {"2**3", 3, "use '^' for a power"},
    {"()", 2, "empty parentheses"},
    {"(s+1)/()", 8, "empty parentheses"},
    {"s2", 2, "\"s^2\""},
    {"3s12+1", 3, "\"s^12\""},
    {"2x", 2, "unexpected character 'x'"},
    {"S+1", 1, "lower-case 's'"},
    {"sin(s)", 1, "unknown name 'sin'"},
    {"s % 2", 3, "unexpected character '%'"},
    {"1,5s", 2, "unexpected character ','"},
    {"[s+1]", 1, "unexpected character '['"},
    {"s\x01", 2, "control character U+0001"},
    {"s\u2212 1", 2, "U+2212"},
    {"(s+1)\u00b7(s+2)", 6, "use '*'"},
    {"s\xff", 2, "invalid UTF-8 byte 0xFF"},
    {"1e999", 1, "'1e999' is out of the range of a double"},
    {"1e-999s", 1, "out of the range"},
    {"nan", 1, "'nan' is not a finite number"},
    {"1/Inf", 3, "'Inf' is not a finite number"},
    {"5e", 2, "malformed number '5e'"},
    {"5e+s", 2, "malformed number '5e+'"},
    {"1.2.3", 4, "malformed number '1.2.3'"},
    {".", 1, "malformed number '.'"},
    {"1/0", 3, "division by zero"},
    {"1/(s-s)", 3, "the divisor '(s-s)' is identically zero"},
    {"(s+1)/(1/s - 1/s)", 7, "division by zero"},
    {"s^-1", 3, "negative exponent"},
    {"s^1.5", 3, "the exponent '1.5' is not a non-negative integer"},
    {"s^2.0", 3, "not a non-negative integer"},
    {"s^1e1", 3, "not a non-negative integer"},
    {"s^1025", 3, "the exponent 1025 is too large"},
    {"s^99999999999999999999999", 3, "too large"},
    {"s^", 3, "expected an integer exponent after '^', found the end of the input"},
    {"s^s", 3, "found 's'"},
    {"s^(2)", 3, "found '('"},
    {"s^2^3", 4, "chained '^'"},
    {"1/2s", 4, "ambiguous implicit product"},
    {"10/(s+1)(s+2)", 9, "ambiguous implicit product"},
    {"(s+1)2", 6, "missing operator before the number '2'"},
    {"1 2", 3, "missing operator"},
    {"s+1 )", 5, "unmatched ')'"},
    {"1e300*1e300", 6, "overflows to infinity"},
    {"1e308+1e308", 6, "overflows to infinity"},
    {"(1e200s+1)^2", 11, "overflows to infinity"},
    {"1e-200*1e-200", 7, "underflows to zero"},
    {"1/1e-200/1e-200", 9, "underflows to zero"},
    {"(1e-200s+1)(1e-200s+1)", 12, "underflows to zero"},
    {"(s^64)^64", 7, "the degree reaches"},
};

TEST(TfParserTest, MalformedStrings) {
  for (const auto& c : kErrorCases) {
    SCOPED_TRACE(std::string("text: \"") + c.text + "\"");
    try {
      const TransferFunction g = TransferFunction::parse(c.text);
      ADD_FAILURE() << "parsed as " << g.to_string();
    } catch (const TfParseError& e) {
      EXPECT_EQ(e.column(), c.column) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message_part), std::string::npos)
          << "message: " << e.what();
      // The message quotes the text (control characters blanked) and names the column.
      EXPECT_NE(std::string(e.what()).find("transfer function \""), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("at column " + std::to_string(c.column)),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(TfParserTest, MessageHasCaretLine) {
  try {
    TransferFunction::parse("2/(s^2+s");
    FAIL() << "no error";
  } catch (const TfParseError& e) {
    EXPECT_EQ(std::string(e.what()),
              "transfer function \"2/(s^2+s\": expected ')' at column 9 (to close the '(' at "
              "column 3; found the end of the input)\n"
              "  2/(s^2+s\n"
              "          ^");
  }
}

TEST(TfParserTest, LongTextIsQuotedAsAWindowAroundTheError) {
  // Issue 28: a 1 MB controller string in a TOML config printed 2 MB on one error line. A text
  // longer than core::kMaxQuotedChars = 100 is quoted as the 100 characters around the error
  // ("..." for the rest), the caret under the error; names and numbers quoted at most 100.
  const std::string text = std::string(300, '1') + "/(s+1)@" + std::string(300, '2');
  try {
    TransferFunction::parse(text);
    FAIL() << "no error";
  } catch (const TfParseError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.column(), 307u);
    const std::string first = what.substr(0, what.find('\n'));
    EXPECT_LT(first.size(), 200u) << first;
    EXPECT_NE(first.find("\"...1111"), std::string::npos) << first;
    EXPECT_NE(first.find("/(s+1)@2222"), std::string::npos) << first;
    EXPECT_NE(first.find("2222...\": unexpected character '@' at column 307"), std::string::npos)
        << first;
    // The caret line points at the '@' of the quoted window.
    const std::size_t quote_line = what.find('\n') + 3;
    const std::size_t caret_line = what.find('\n', quote_line) + 3;
    const std::size_t at = what.find('@', quote_line) - quote_line;
    EXPECT_EQ(what.substr(caret_line), std::string(at, ' ') + "^");
  }
  EXPECT_THROW(
      {
        try {
          TransferFunction::parse("1/(s+1)" + std::string(1000000, 'x'));
        } catch (const TfParseError& e) {
          EXPECT_LT(std::string(e.what()).size(), 600u);
          throw;
        }
      },
      TfParseError);
}

TEST(TfParserTest, ErrorIsInvalidArgument) {
  EXPECT_THROW(TransferFunction::parse("1/(s+"), std::invalid_argument);
  EXPECT_THROW(TransferFunction::parse("1/(s+"), TfParseError);
}

TEST(TfParserTest, NestingLimit) {
  const std::string ok = std::string(150, '(') + "s+1" + std::string(150, ')');
  EXPECT_EQ(TransferFunction::parse(ok).num().coefficients(), (std::vector<double>{1, 1}));
  EXPECT_EQ(TransferFunction::parse(std::string(150, '-') + "s").num().coefficients(),
            (std::vector<double>{1, 0}));

  const std::string deep = std::string(300, '(') + "s" + std::string(300, ')');
  try {
    TransferFunction::parse(deep);
    FAIL() << "no error";
  } catch (const TfParseError& e) {
    EXPECT_EQ(e.column(), 201u);
    EXPECT_NE(std::string(e.what()).find("nested too deeply"), std::string::npos);
  }
  EXPECT_THROW(TransferFunction::parse(std::string(300, '-') + "s"), TfParseError);
}

// to_string prints %.6g coefficients, so values with at most 6 significant digits must come
// back exactly.
TEST(TfParserTest, RoundTripExact) {
  const std::vector<TransferFunction> systems = {
      TransferFunction::parse("5e7/(s^5+691.7s^4+1.95e4s^3+6.17e4s^2+5.08e4s+25.4)"),
      TransferFunction::parse("(0.23s^7 + 183.7s^6 + 2.1e4s^5 + 5e5s^4 + 2.1e6s^3 + 3.1e6s^2 + "
                              "1.53e6s + 770.2)/(s^7 + 824.4s^6 + 1.15e5s^5 + 5.16e6s^4 + "
                              "1.12e8s^3 + 1.23e9s^2 + 1.13e9s + 1.13e7)"),
      TransferFunction(Polynomial{-2.5e-5, 0, -1}, Polynomial{-3, 1e-300, 0}),
      TransferFunction(Polynomial{1, -1}, Polynomial{1, 0}),
      TransferFunction(Polynomial{-1}, Polynomial{2}),
      TransferFunction(Polynomial(), Polynomial{1, 1}),
      TransferFunction(6.82e-5),
  };
  for (const auto& g : systems) {
    const std::string text = g.to_string();
    SCOPED_TRACE(text);
    const TransferFunction back = TransferFunction::parse(text);
    EXPECT_EQ(back.num().coefficients(), g.num().coefficients());
    EXPECT_EQ(back.den().coefficients(), g.den().coefficients());
  }
}

// Products may reach degree 1024 (tf_parser.cc), and to_string() writes such a degree as one
// power: the exponent limit is the degree limit, so the text parses again. Before, exponents
// stopped at 64 and this input, found by fuzz/tf_parser_fuzzer.cc, did not read back.
TEST(TfParserTest, RoundTripOfAHighDegreeProduct) {
  const TransferFunction g = TransferFunction::parse("(s+1)^6/(s^2+2s+s^6s^52)^3");
  EXPECT_EQ(g.den().degree(), 174);
  const TransferFunction back = TransferFunction::parse(g.to_string());
  EXPECT_EQ(back.num().coefficients(), g.num().coefficients());
  EXPECT_EQ(back.den().coefficients(), g.den().coefficients());
  EXPECT_EQ(TransferFunction::parse("s^1024").num().degree(), 1024);
}

// Arbitrary coefficients come back to the 6 significant digits printed.
TEST(TfParserTest, RoundTripSixDigits) {
  std::mt19937 rng(20240617);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-8, 8);
  std::uniform_int_distribution<int> degree(0, 6);
  for (int trial = 0; trial < 200; ++trial) {
    auto random_poly = [&](bool nonzero_lead) {
      std::vector<double> c(static_cast<std::size_t>(degree(rng) + 1));
      for (double& x : c) x = mantissa(rng) * std::pow(10.0, exponent(rng));
      if (nonzero_lead && c.front() == 0.0) c.front() = 1.0;
      return Polynomial(c);
    };
    const TransferFunction g(random_poly(false), random_poly(true));
    const std::string text = g.to_string();
    SCOPED_TRACE(text);
    const TransferFunction back = TransferFunction::parse(text);
    ASSERT_EQ(back.num().degree(), g.num().degree());
    ASSERT_EQ(back.den().degree(), g.den().degree());
    for (int k = 0; k <= g.num().degree(); ++k) {
      EXPECT_NEAR(back.num().coefficient(k), g.num().coefficient(k),
                  1e-5 * std::abs(g.num().coefficient(k)));
    }
    for (int k = 0; k <= g.den().degree(); ++k) {
      EXPECT_NEAR(back.den().coefficient(k), g.den().coefficient(k),
                  1e-5 * std::abs(g.den().coefficient(k)));
    }
  }
}

}  // namespace
}  // namespace hevctl::lti
