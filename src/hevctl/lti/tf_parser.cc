// SPDX-License-Identifier: GPL-3.0-or-later
//
// TransferFunction::parse: a recursive-descent parser for rational functions of s.
//
//   expression := term (('+' | '-') term)*
//   term       := factor (('*' | '/' | juxtaposition) factor)*      left-associative
//   factor     := ('-' | '+') factor | primary ('^' integer)?
//   primary    := number | 's' | '(' expression ')'
//   number     := digits ['.' digits] [('e' | 'E') ['+' | '-'] digits]   (".5" and "5." too)
//
// Whitespace may separate any two tokens but not split one. Juxtaposition multiplies when the
// right factor starts with 's' or '(' ("100s", "2s^2", "10(s+1)", "(s+1)(s+2)", "s s"); a
// number right after a factor is an error ("s2", "(s+1)2", "1 2").
//
// Values are numerator/denominator polynomial pairs combined by exact rational arithmetic,
// without cancellation:
//   a/b * c/d = ac/bd,   (a/b) / (c/d) = ad/bc,   a/b + c/d = (ad + cb)/bd,
// except that a/b + c/b = (a + c)/b when the denominators are equal.
// Every number and 's' is the pair (p, 1), and multiplying by the polynomial 1 is exact, so a plain
// "num/den" keeps its coefficients exactly as written: nothing is normalized or made monic.
//
// Decisions beyond the grammar (all errors are TfParseError with a 1-based column):
// - An implicit product right after a divisor is rejected as ambiguous: "1/2s" could mean
//   (1/2)s (the left-associative reading) or 1/(2s) (what is usually meant), and likewise
//   "10/(s+1)(s+2)". Write the divisor in parentheses or use '*'.
// - Exponents are integer literals 0..1024; x^0 = 1 for every x (also 0^0). "s^2^3" is rejected.
// - The degree of any intermediate polynomial is limited to 1024 and parentheses/unary signs
//   to 200 levels, so that no input can exhaust time or stack. The exponent limit is the degree
//   limit, so that to_string() of anything parse() accepts (up to s^1024) parses again.
// - A coefficient that overflows to inf/NaN, a number outside the double range, a product whose
//   leading coefficient underflows to zero (which would silently lower its degree), and division
//   by an identically zero divisor ("1/0", "1/(s-s)") are errors at the operator or operand
//   responsible.
// - Columns count bytes. Every byte before the first error is ASCII (anything else is itself an
//   error), so byte and character columns agree wherever an error is reported.

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "hevctl/core/limits.h"
#include "hevctl/lti/polynomial.h"
#include "hevctl/lti/transfer_function.h"

namespace hevctl::lti {
namespace {

constexpr int kMaxDegree = 1024;
constexpr int kMaxExponent = kMaxDegree;
constexpr int kMaxDepth = 200;

struct Rational {
  Polynomial num;
  Polynomial den;
};

enum class Kind {
  kNumber,
  kVariable,
  kPlus,
  kMinus,
  kStar,
  kSlash,
  kCaret,
  kLParen,
  kRParen,
  kEnd
};

// The one-character tokens.
constexpr std::array<std::pair<char, Kind>, 7> kOperators = {{
    {'+', Kind::kPlus},
    {'-', Kind::kMinus},
    {'*', Kind::kStar},
    {'/', Kind::kSlash},
    {'^', Kind::kCaret},
    {'(', Kind::kLParen},
    {')', Kind::kRParen},
}};

struct Token {
  Kind kind = Kind::kEnd;
  std::size_t begin = 0;  // byte offsets into the text, [begin, end)
  std::size_t end = 0;
  double value = 0.0;    // kNumber only
  bool in_range = true;  // kNumber only: representable as a finite double
};

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }

bool is_operator(Kind k) {
  return k == Kind::kPlus || k == Kind::kMinus || k == Kind::kStar || k == Kind::kSlash ||
         k == Kind::kCaret;
}

std::string code_point_name(std::uint32_t cp) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "U+%04X", static_cast<unsigned>(cp));
  return buf;
}

// Hint for a non-ASCII character that looks like something the grammar has.
std::string unicode_hint(std::uint32_t cp) {
  switch (cp) {
    case 0x2212:  // minus sign
    case 0x2010:  // hyphen
    case 0x2011:  // non-breaking hyphen
    case 0x2012:  // figure dash
    case 0x2013:  // en dash
    case 0x2014:  // em dash
      return "use the ASCII '-'";
    case 0x00D7:  // multiplication sign
    case 0x00B7:  // middle dot
    case 0x22C5:  // dot operator
    case 0x2219:  // bullet operator
    case 0x2217:  // asterisk operator
      return "use '*' for a product";
    case 0x00F7:  // division sign
    case 0x2215:  // division slash
      return "use '/' for a quotient";
    case 0x00B9:
    case 0x00B2:
    case 0x00B3:
      return "use '^' for a power, as in s^2";
    case 0x00A0:  // no-break space
    case 0x2009:  // thin space
    case 0x202F:  // narrow no-break space
      return "use a plain space";
    default:
      if (cp >= 0x2070 && cp <= 0x2079) return "use '^' for a power, as in s^2";
      return "";
  }
}

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) { advance(); }

  Rational parse() {
    if (tok_.kind == Kind::kEnd) {
      fail(tok_.begin, "empty transfer function", "write e.g. \"(100s+1)/(s+100)\"");
    }
    Rational r = expression();
    if (tok_.kind == Kind::kRParen) fail(tok_.begin, "unmatched ')'");
    if (tok_.kind != Kind::kEnd) fail(tok_.begin, "unexpected " + describe(tok_));
    return r;
  }

 private:
  // ----- errors -----

  // The text with control characters blanked, so that the quote stays on one line and the
  // caret line below it stays aligned; a text longer than core::kMaxQuotedChars is quoted as
  // the window of that many characters around `pos` ("..." marks what is left out), and
  // `caret` is set to pos's place in the quote.
  std::string echo(std::size_t pos, std::size_t& caret) const {
    const std::size_t n = core::kMaxQuotedChars;
    std::size_t begin = 0;
    if (text_.size() > n && pos > n / 2) begin = std::min(pos - n / 2, text_.size() - n);
    const std::size_t length = std::min(n, text_.size() - begin);
    std::string out = begin > 0 ? "..." : "";
    caret = pos - begin + out.size();
    out += text_.substr(begin, length);
    for (char& c : out) {
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7F) c = ' ';
    }
    if (begin + length < text_.size()) out += "...";
    return out;
  }

  [[noreturn]] void fail(std::size_t pos, const std::string& problem,
                         const std::string& hint = "") const {
    const std::size_t column = pos + 1;
    std::size_t caret = pos;
    const std::string quoted = echo(pos, caret);
    std::string msg =
        "transfer function \"" + quoted + "\": " + problem + " at column " + std::to_string(column);
    if (!hint.empty()) msg += " (" + hint + ")";
    msg += "\n  " + quoted + "\n  " + std::string(caret, ' ') + "^";
    throw TfParseError(msg, column);
  }

  std::string slice(std::size_t begin, std::size_t end) const {
    return std::string(text_.substr(begin, end - begin));
  }

  std::string describe(const Token& t) const {
    switch (t.kind) {
      case Kind::kEnd:
        return "the end of the input";
      case Kind::kNumber:
        return "the number '" + core::excerpt(slice(t.begin, t.end)) + "'";
      default:
        return "'" + core::excerpt(slice(t.begin, t.end)) + "'";
    }
  }

  // ----- lexer -----

  void advance() {
    prev_ = tok_;
    std::size_t p = tok_.end;
    while (p < text_.size() && is_space(text_[p])) ++p;
    Token t;
    t.begin = p;
    t.end = p + 1;
    if (p == text_.size()) {
      t.kind = Kind::kEnd;
      t.end = p;
      tok_ = t;
      return;
    }
    const char c = text_[p];
    const auto* const op = std::find_if(kOperators.begin(), kOperators.end(),
                                        [c](const auto& entry) { return entry.first == c; });
    if (op != kOperators.end()) {
      t.kind = op->second;
    } else if (is_digit(c) || c == '.') {
      t = lex_number(p);
    } else if (is_alpha(c)) {
      t = lex_name(p);
    } else {
      fail_character(p);
    }
    tok_ = t;
  }

  Token lex_number(std::size_t p) const {
    const std::size_t n = text_.size();
    std::size_t q = p;
    bool digits = false;
    while (q < n && is_digit(text_[q])) {
      ++q;
      digits = true;
    }
    if (q < n && text_[q] == '.') {
      ++q;
      while (q < n && is_digit(text_[q])) {
        ++q;
        digits = true;
      }
    }
    if (!digits) {
      fail(p, "malformed number '" + core::excerpt(slice(p, q)) + "'",
           "a number needs at least one digit");
    }
    if (q < n && (text_[q] == 'e' || text_[q] == 'E')) {
      std::size_t e = q + 1;
      if (e < n && (text_[e] == '+' || text_[e] == '-')) ++e;
      if (e >= n || !is_digit(text_[e])) {
        fail(q, "malformed number '" + core::excerpt(slice(p, e)) + "'",
             "the exponent after 'e' needs digits, as in 5e7 or 1.13e-7");
      }
      while (e < n && is_digit(text_[e])) ++e;
      q = e;
    }
    if (q < n && text_[q] == '.') {
      std::size_t r = q;
      while (r < n && (is_digit(text_[r]) || text_[r] == '.')) ++r;
      fail(q, "malformed number '" + core::excerpt(slice(p, r)) + "'",
           "a number has at most one '.'");
    }
    Token t;
    t.kind = Kind::kNumber;
    t.begin = p;
    t.end = q;
    const auto [ptr, ec] =
        std::from_chars(text_.data() + p, text_.data() + q, t.value, std::chars_format::general);
    if (ec == std::errc::result_out_of_range) {
      t.in_range = false;
    } else if (ec != std::errc() || ptr != text_.data() + q) {
      fail(p, "malformed number '" + core::excerpt(slice(p, q)) + "'");
    }
    return t;
  }

  Token lex_name(std::size_t p) const {
    std::size_t q = p;
    while (q < text_.size() && (is_alpha(text_[q]) || is_digit(text_[q]))) ++q;
    const std::string name = slice(p, q);
    if (name == "s") {
      Token t;
      t.kind = Kind::kVariable;
      t.begin = p;
      t.end = q;
      return t;
    }
    if (name[0] == 's' && std::all_of(name.begin() + 1, name.end(), is_digit)) {
      const std::string k = name.substr(1);
      fail(p + 1, "unexpected '" + core::excerpt(k) + "' right after 's'",
           "write \"s^" + core::excerpt(k) + "\" for a power or \"" + core::excerpt(k) +
               "s\" for a product");
    }
    std::string lower = name;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c + 32) : c; });
    if (lower == "inf" || lower == "infinity" || lower == "nan") {
      fail(p, "'" + name + "' is not a finite number", "coefficients must be finite");
    }
    if (name.size() == 1) {
      fail(p, "unexpected character '" + name + "'",
           name == "S" ? "the variable is the lower-case 's'" : "the only variable is 's'");
    }
    fail(p, "unknown name '" + core::excerpt(name) + "'",
         "the only variable is 's'; functions and other names are not supported");
  }

  [[noreturn]] void fail_character(std::size_t p) const {
    const auto u = static_cast<unsigned char>(text_[p]);
    if (u < 0x80) {
      const char c = static_cast<char>(u);
      if (u < 0x20 || u == 0x7F) {
        fail(p, "unexpected control character " + code_point_name(u));
      }
      std::string hint;
      if (c == ',') hint = "use '.' as the decimal point";
      if (c == '[' || c == ']' || c == '{' || c == '}') hint = "use '(' and ')' for grouping";
      if (c == '=') hint = "write only the right-hand side, e.g. (s+1)/(s+2)";
      fail(p, std::string("unexpected character '") + c + "'", hint);
    }
    // Decode one UTF-8 sequence to name the character.
    std::size_t len = 0;
    std::uint32_t cp = 0;
    if ((u & 0xE0) == 0xC0) {
      len = 2;
      cp = u & 0x1Fu;
    } else if ((u & 0xF0) == 0xE0) {
      len = 3;
      cp = u & 0x0Fu;
    } else if ((u & 0xF8) == 0xF0) {
      len = 4;
      cp = u & 0x07u;
    }
    bool valid = len > 0 && p + len <= text_.size();
    for (std::size_t k = 1; valid && k < len; ++k) {
      const auto b = static_cast<unsigned char>(text_[p + k]);
      if ((b & 0xC0) != 0x80) valid = false;
      cp = (cp << 6) | (b & 0x3Fu);
    }
    if (!valid) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02X", static_cast<unsigned>(u));
      fail(p, std::string("invalid UTF-8 byte ") + buf);
    }
    fail(p, "unexpected character '" + slice(p, p + len) + "' (" + code_point_name(cp) + ")",
         unicode_hint(cp));
  }

  // ----- checked rational arithmetic -----

  void check(const Rational& r, std::size_t pos) const {
    for (const Polynomial* p : {&r.num, &r.den}) {
      for (double x : p->coefficients()) {
        if (!std::isfinite(x)) {
          fail(pos, "a coefficient overflows to " + std::string(std::isnan(x) ? "NaN" : "infinity"),
               "the values combined here are too large for a double");
        }
      }
      if (p->degree() > kMaxDegree) {
        fail(pos, "the degree reaches " + std::to_string(p->degree()),
             "polynomials are limited to degree " + std::to_string(kMaxDegree));
      }
    }
    if (r.den.is_zero()) {
      fail(pos, "the denominator underflows to zero",
           "the values combined here are too small for a double");
    }
  }

  // x * y, refusing a product whose leading coefficient underflows (and is stripped).
  Polynomial product(const Polynomial& x, const Polynomial& y, std::size_t pos) const {
    Polynomial r = x * y;
    if (!x.is_zero() && !y.is_zero() && r.degree() != x.degree() + y.degree()) {
      fail(pos, "a product underflows to zero",
           "the values combined here are too small for a double");
    }
    return r;
  }

  Rational multiply(const Rational& a, const Rational& b, std::size_t pos) const {
    Rational r{product(a.num, b.num, pos), product(a.den, b.den, pos)};
    check(r, pos);
    return r;
  }

  Rational divide(const Rational& a, const Rational& b, std::size_t divisor_begin,
                  std::size_t divisor_end, std::size_t pos) const {
    if (b.num.is_zero()) {
      fail(divisor_begin, "division by zero",
           "the divisor '" + core::excerpt(slice(divisor_begin, divisor_end)) +
               "' is identically zero");
    }
    Rational r{product(a.num, b.den, pos), product(a.den, b.num, pos)};
    check(r, pos);
    return r;
  }

  Rational add(const Rational& a, const Rational& b, bool subtract, std::size_t pos) const {
    const Polynomial b_num = subtract ? -b.num : b.num;
    Rational r = a.den == b.den ? Rational{a.num + b_num, a.den}
                                : Rational{product(a.num, b.den, pos) + product(b_num, a.den, pos),
                                           product(a.den, b.den, pos)};
    check(r, pos);
    return r;
  }

  // ----- grammar -----

  Rational expression() {
    Rational acc = term();
    while (tok_.kind == Kind::kPlus || tok_.kind == Kind::kMinus) {
      const Token op = tok_;
      advance();
      const Rational rhs = term();
      acc = add(acc, rhs, op.kind == Kind::kMinus, op.begin);
    }
    return acc;
  }

  Rational term() {
    Rational acc = factor();
    bool after_divisor = false;
    std::size_t divisor_begin = 0;
    std::size_t divisor_end = 0;
    for (;;) {
      if (tok_.kind == Kind::kStar || tok_.kind == Kind::kSlash) {
        const Token op = tok_;
        advance();
        const std::size_t operand_begin = tok_.begin;
        const Rational rhs = factor();
        if (op.kind == Kind::kStar) {
          acc = multiply(acc, rhs, op.begin);
          after_divisor = false;
        } else {
          divisor_begin = operand_begin;
          divisor_end = prev_.end;
          acc = divide(acc, rhs, divisor_begin, divisor_end, op.begin);
          after_divisor = true;
        }
      } else if (tok_.kind == Kind::kVariable || tok_.kind == Kind::kLParen) {
        if (after_divisor) {
          fail(tok_.begin,
               "ambiguous implicit product after the divisor '" +
                   core::excerpt(slice(divisor_begin, divisor_end)) + "'",
               "a/b c could mean (a/b)*c or a/(b c): put the whole divisor in parentheses, "
               "or write '*'");
        }
        const std::size_t pos = tok_.begin;
        const Rational rhs = factor();
        acc = multiply(acc, rhs, pos);
      } else if (tok_.kind == Kind::kNumber) {
        fail(tok_.begin, "missing operator before " + describe(tok_), "write '*' for a product");
      } else {
        return acc;
      }
    }
  }

  Rational factor() {
    if (++depth_ > kMaxDepth) {
      fail(tok_.begin, "the expression is nested too deeply",
           "at most " + std::to_string(kMaxDepth) + " levels of parentheses and signs");
    }
    Rational r;
    if (tok_.kind == Kind::kMinus || tok_.kind == Kind::kPlus) {
      const bool negate = tok_.kind == Kind::kMinus;
      advance();
      r = factor();
      if (negate) r.num = -r.num;
    } else {
      const Rational base = primary();
      if (tok_.kind == Kind::kCaret) {
        const std::size_t caret = tok_.begin;
        advance();
        const int n = exponent();
        if (base.num == Polynomial{1.0, 0.0} && base.den == Polynomial::constant(1.0)) {
          // s^n directly, in O(n): to_string() writes every term as c s^k, and reading a
          // degree-1024 polynomial back must not cost O(n^3).
          std::vector<double> c(static_cast<std::size_t>(n) + 1, 0.0);
          c.front() = 1.0;
          r = Rational{Polynomial(std::move(c)), base.den};
        } else {
          r = Rational{Polynomial::constant(1.0), Polynomial::constant(1.0)};
          for (int k = 0; k < n; ++k) r = multiply(r, base, caret);
        }
        if (tok_.kind == Kind::kCaret) {
          fail(tok_.begin, "chained '^'", "group with parentheses, as in (s^2)^3");
        }
      } else {
        r = base;
      }
    }
    --depth_;
    return r;
  }

  int exponent() {
    const Token t = tok_;
    const std::string hint =
        "a power is s^k with an integer literal k from 0 to " + std::to_string(kMaxExponent);
    if (t.kind == Kind::kMinus) {
      fail(t.begin, "negative exponent", hint + "; write 1/s^2 for s^-2, or 1e-3 for 10^-3");
    }
    if (t.kind != Kind::kNumber) {
      fail(t.begin, "expected an integer exponent after '^', found " + describe(t), hint);
    }
    const std::string digits = slice(t.begin, t.end);
    if (!std::all_of(digits.begin(), digits.end(), is_digit)) {
      fail(t.begin, "the exponent '" + digits + "' is not a non-negative integer", hint);
    }
    const std::size_t first = std::min(digits.find_first_not_of('0'), digits.size());
    const std::string significant = digits.substr(first);
    const int n = significant.empty()      ? 0
                  : significant.size() > 4 ? kMaxExponent + 1
                                           : std::stoi(significant);
    if (n > kMaxExponent) {
      fail(t.begin, "the exponent " + digits + " is too large", hint);
    }
    advance();
    return n;
  }

  Rational primary() {
    const Polynomial one = Polynomial::constant(1.0);
    switch (tok_.kind) {
      case Kind::kNumber: {
        if (!tok_.in_range) {
          fail(tok_.begin, describe(tok_) + " is out of the range of a double",
               "magnitudes from about 4.9e-324 to 1.8e308 are representable");
        }
        Rational r{Polynomial::constant(tok_.value), one};
        advance();
        return r;
      }
      case Kind::kVariable:
        advance();
        return Rational{Polynomial{1.0, 0.0}, one};
      case Kind::kLParen: {
        const std::size_t open = tok_.begin;
        advance();
        if (tok_.kind == Kind::kRParen) fail(tok_.begin, "empty parentheses");
        Rational r = expression();
        if (tok_.kind != Kind::kRParen) {
          fail(tok_.begin, "expected ')'",
               "to close the '(' at column " + std::to_string(open + 1) + "; found " +
                   describe(tok_));
        }
        advance();
        return r;
      }
      default: {
        std::string hint;
        if (is_operator(prev_.kind)) hint = "after " + describe(prev_) + ", ";
        hint += "found " + describe(tok_);
        if (prev_.kind == Kind::kStar && tok_.kind == Kind::kStar) {
          hint += "; use '^' for a power";
        }
        fail(tok_.begin, "expected a number, 's' or '('", hint);
      }
    }
  }

  std::string_view text_;
  Token tok_;   // the lookahead
  Token prev_;  // the token consumed last
  int depth_ = 0;
};

}  // namespace

TransferFunction TransferFunction::parse(std::string_view text) {
  Rational r = Parser(text).parse();
  return TransferFunction(std::move(r.num), std::move(r.den));
}

}  // namespace hevctl::lti
