#include "controller/polynomial_parser.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace hybridnav::controller {

PolynomialParseError::PolynomialParseError(std::string expression, std::size_t column, std::string reason)
    : std::runtime_error(reason + " at column " + std::to_string(column) + "\n  " + expression + "\n  " +
                         std::string(column > 0 ? column - 1 : 0, ' ') + "^"),
      expression_(std::move(expression)),
      column_(column),
      reason_(std::move(reason)) {}

std::string PolynomialParseError::caret_lines(std::string_view indent) const {
  std::string out(indent);
  out += expression_;
  out += "\n";
  out += indent;
  out += std::string(column_ > 0 ? column_ - 1 : 0, ' ');
  out += "^";
  return out;
}

std::size_t coefficient_bits(const Polynomial& p) {
  std::size_t bits = 0;
  for (const auto& [m, c] : p.terms()) {
    bits = std::max({bits, mpz_sizeinbase(c.get_num_mpz_t(), 2), mpz_sizeinbase(c.get_den_mpz_t(), 2)});
  }
  return bits;
}

namespace {

enum class TokenKind { Number, Identifier, Plus, Minus, Star, Slash, Caret, LParen, RParen, End };

struct Token {
  TokenKind kind{TokenKind::End};
  std::string_view text;
  std::size_t pos{0};  // 0-based
};

std::string describe(const Token& t) {
  if (t.kind == TokenKind::End) return "end of expression";
  return "'" + std::string(t.text) + "'";
}

class Parser {
 public:
  Parser(std::string_view text, const VariableSet& vars, const PolynomialParseLimits& limits)
      : text_(text), vars_(vars), limits_(limits) {}

  Polynomial parse() {
    if (text_.size() > limits_.max_length) {
      fail(1, "expression longer than " + std::to_string(limits_.max_length) + " characters");
    }
    advance();
    if (current_.kind == TokenKind::End) fail(current_.pos, "empty expression");
    Polynomial p = parse_sum();
    if (current_.kind != TokenKind::End) {
      if (current_.kind == TokenKind::Identifier || current_.kind == TokenKind::Number ||
          current_.kind == TokenKind::LParen) {
        fail(current_.pos, "unexpected " + describe(current_) + " (missing operator?)");
      }
      fail(current_.pos, "unexpected " + describe(current_));
    }
    return p;
  }

 private:
  [[noreturn]] void fail(std::size_t pos0, const std::string& reason) const {
    throw PolynomialParseError(std::string(text_), pos0 + 1, reason);
  }

  void advance() {
    std::size_t i = next_;
    while (i < text_.size() && std::isspace(static_cast<unsigned char>(text_[i]))) ++i;
    current_.pos = i;
    if (i >= text_.size()) {
      current_.kind = TokenKind::End;
      current_.text = {};
      next_ = i;
      return;
    }
    const char c = text_[i];
    auto single = [&](TokenKind k) {
      current_.kind = k;
      current_.text = text_.substr(i, 1);
      next_ = i + 1;
    };
    switch (c) {
      case '+':
        return single(TokenKind::Plus);
      case '-':
        return single(TokenKind::Minus);
      case '*':
        return single(TokenKind::Star);
      case '/':
        return single(TokenKind::Slash);
      case '^':
        return single(TokenKind::Caret);
      case '(':
        return single(TokenKind::LParen);
      case ')':
        return single(TokenKind::RParen);
      default:
        break;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      std::size_t j = i;
      while (j < text_.size() && std::isdigit(static_cast<unsigned char>(text_[j]))) ++j;
      if (j < text_.size() && text_[j] == '.') {
        ++j;
        while (j < text_.size() && std::isdigit(static_cast<unsigned char>(text_[j]))) ++j;
      }
      if (j < text_.size() && (text_[j] == 'e' || text_[j] == 'E')) {
        std::size_t k = j + 1;
        if (k < text_.size() && (text_[k] == '+' || text_[k] == '-')) ++k;
        if (k < text_.size() && std::isdigit(static_cast<unsigned char>(text_[k]))) {
          while (k < text_.size() && std::isdigit(static_cast<unsigned char>(text_[k]))) ++k;
          j = k;
        }
      }
      current_.kind = TokenKind::Number;
      current_.text = text_.substr(i, j - i);
      next_ = j;
      return;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (j < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[j])) || text_[j] == '_')) {
        ++j;
      }
      current_.kind = TokenKind::Identifier;
      current_.text = text_.substr(i, j - i);
      next_ = j;
      return;
    }
    if (static_cast<unsigned char>(c) >= 0x80 || !std::isprint(static_cast<unsigned char>(c))) {
      fail(i, "unexpected character (byte 0x" + hex(static_cast<unsigned char>(c)) + ")");
    }
    fail(i, std::string("unexpected character '") + c + "'");
  }

  static std::string hex(unsigned v) {
    const char* digits = "0123456789abcdef";
    return std::string{digits[(v >> 4) & 0xF], digits[v & 0xF]};
  }

  struct DepthGuard {
    Parser& p;
    explicit DepthGuard(Parser& parser, std::size_t pos) : p(parser) {
      if (++p.depth_ > p.limits_.max_nesting) {
        p.fail(pos, "expression nested deeper than " + std::to_string(p.limits_.max_nesting));
      }
    }
    ~DepthGuard() { --p.depth_; }
  };

  Polynomial multiply_checked(const Polynomial& a, const Polynomial& b, std::size_t pos) {
    if (a.term_count() * b.term_count() > limits_.max_term_products) {
      fail(pos, "polynomial too large to expand (more than " + std::to_string(limits_.max_term_products) +
                    " term products)");
    }
    const std::size_t bits = coefficient_bits(a) + coefficient_bits(b);
    check_bits(bits, pos);
    const double words = (64.0 + static_cast<double>(bits)) / 64.0;
    work_ += static_cast<double>(a.term_count() * b.term_count()) * words * words;
    if (work_ > limits_.max_expansion_work) {
      fail(pos,
           "polynomial too costly to expand exactly (term products weighted by the size of their coefficients: "
           "more than " +
               shortest_work(limits_.max_expansion_work) + "); use smaller exponents or simpler coefficients");
    }
    return a * b;
  }

  static std::string shortest_work(double w) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", w);
    return buf;
  }

  // Refuses a result whose coefficients would need more than the limit's bits (checked before
  // the product is formed: a tower of powers of 1e4000 would otherwise exhaust memory).
  void check_bits(std::size_t bits, std::size_t pos) const {
    if (bits > limits_.max_coefficient_bits) {
      fail(pos, "coefficients too large (more than " + std::to_string(limits_.max_coefficient_bits) +
                    " bits, about 10^" + std::to_string(limits_.max_coefficient_bits * 3 / 10) + ")");
    }
  }

  Polynomial parse_sum() {
    Polynomial acc = parse_product();
    while (current_.kind == TokenKind::Plus || current_.kind == TokenKind::Minus) {
      const bool minus = current_.kind == TokenKind::Minus;
      advance();
      Polynomial rhs = parse_product();
      if (minus) {
        acc -= rhs;
      } else {
        acc += rhs;
      }
    }
    return acc;
  }

  Polynomial parse_product() {
    Polynomial acc = parse_unary();
    while (current_.kind == TokenKind::Star || current_.kind == TokenKind::Slash) {
      const Token op = current_;
      advance();
      const std::size_t rhs_pos = current_.pos;
      Polynomial rhs = parse_unary();
      if (op.kind == TokenKind::Star) {
        acc = multiply_checked(acc, rhs, op.pos);
      } else {
        if (!rhs.is_constant()) fail(rhs_pos, "division by a non-constant polynomial");
        const Rational divisor = rhs.constant_term();
        if (divisor == 0) fail(rhs_pos, "division by zero");
        check_bits(coefficient_bits(acc) + coefficient_bits(rhs), op.pos);
        acc = acc * Polynomial(Rational(1) / divisor);
      }
    }
    return acc;
  }

  Polynomial parse_unary() {
    if (current_.kind == TokenKind::Minus || current_.kind == TokenKind::Plus) {
      const bool minus = current_.kind == TokenKind::Minus;
      DepthGuard guard(*this, current_.pos);
      advance();
      Polynomial operand = parse_unary();
      return minus ? -operand : operand;
    }
    return parse_power();
  }

  Polynomial parse_power() {
    Polynomial base = parse_primary();
    if (current_.kind != TokenKind::Caret) return base;
    const std::size_t caret_pos = current_.pos;
    advance();
    if (current_.kind != TokenKind::Number || current_.text.find_first_not_of("0123456789") != std::string_view::npos) {
      fail(current_.pos, "exponent must be a non-negative integer");
    }
    // Leading zeros do not count: x^0000000064 is x^64.
    std::string_view digits = current_.text;
    while (digits.size() > 1 && digits.front() == '0') digits.remove_prefix(1);
    if (digits.size() > 9) {
      fail(current_.pos,
           "exponent " + std::string(digits) + " exceeds the limit " + std::to_string(limits_.max_exponent));
    }
    const auto exponent = static_cast<std::uint32_t>(std::stoul(std::string(digits)));
    if (exponent > limits_.max_exponent) {
      fail(current_.pos,
           "exponent " + std::to_string(exponent) + " exceeds the limit " + std::to_string(limits_.max_exponent));
    }
    advance();
    if (current_.kind == TokenKind::Caret) {
      fail(current_.pos, "chained '^' is ambiguous: use parentheses");
    }
    Polynomial result(Rational(1));
    Polynomial factor = base;
    std::uint32_t e = exponent;
    while (e > 0) {
      if (e & 1u) result = multiply_checked(result, factor, caret_pos);
      e >>= 1u;
      if (e > 0) factor = multiply_checked(factor, factor, caret_pos);
    }
    return result;
  }

  Polynomial parse_primary() {
    const Token t = current_;
    switch (t.kind) {
      case TokenKind::Number: {
        auto q = parse_decimal(t.text);
        if (!q) fail(t.pos, "malformed or out-of-range number '" + std::string(t.text) + "'");
        advance();
        return Polynomial(*q);
      }
      case TokenKind::Identifier: {
        const long idx = vars_.find(t.text);
        if (idx < 0) {
          fail(t.pos, "unknown variable '" + std::string(t.text) +
                          "' (known: " + (vars_.size() ? vars_.joined() : std::string("none")) + ")");
        }
        advance();
        return Polynomial::variable(static_cast<VarIndex>(idx));
      }
      case TokenKind::LParen: {
        DepthGuard guard(*this, t.pos);
        advance();
        if (current_.kind == TokenKind::RParen) fail(current_.pos, "unexpected ')'");
        Polynomial inner = parse_sum();
        if (current_.kind != TokenKind::RParen) {
          fail(current_.pos,
               "expected ')' to close '(' at column " + std::to_string(t.pos + 1) + ", found " + describe(current_));
        }
        advance();
        return inner;
      }
      case TokenKind::End:
        fail(t.pos, "unexpected end of expression (expected a number, variable or '(')");
      default:
        fail(t.pos, "unexpected " + describe(t));
    }
  }

  std::string_view text_;
  const VariableSet& vars_;
  const PolynomialParseLimits& limits_;
  Token current_;
  std::size_t next_{0};
  std::size_t depth_{0};
  double work_{0.0};  // of the products so far (PolynomialParseLimits::max_expansion_work)
};

}  // namespace

Polynomial parse_polynomial(std::string_view text, const VariableSet& vars, const PolynomialParseLimits& limits) {
  Parser parser(text, vars, limits);
  return parser.parse();
}

}  // namespace hybridnav::controller
