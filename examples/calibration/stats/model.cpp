// SPDX-License-Identifier: MIT
#include "tilth_calibrate/model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numeric>
#include <set>

#include "tilth_calibrate/errors.hpp"

namespace tilth::calibration {
namespace {

std::string join(std::span<const std::string> names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

bool is_identifier(std::string_view s) {
  if (s.empty()) return false;
  if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

std::string compact_name(const Term& term, std::span<const std::string> factors, bool explicit_ops) {
  std::string out;
  for (std::size_t f = 0; f < factors.size(); ++f) {
    const int p = term.powers[f];
    if (p == 0) continue;
    if (explicit_ops && !out.empty()) out += '*';
    out += factors[f];
    if (p > 1) {
      if (explicit_ops) out += '^';
      out += std::to_string(p);
    }
  }
  return out;
}

}  // namespace

void validate_factors(std::span<const FactorRange> factors) {
  if (factors.empty()) throw InputError("no factors given");
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const auto& f = factors[i];
    if (!is_identifier(f.name))
      throw InputError(fmt::format(
          "factor name '{}' is not an identifier (letters, digits and '_', not starting with a digit)",
          f.name));
    if (f.name == "Intercept")
      throw InputError("'Intercept' is reserved and cannot be a factor name");
    for (std::size_t j = 0; j < i; ++j)
      if (factors[j].name == f.name) throw InputError(fmt::format("factor '{}' is given twice", f.name));
    if (!std::isfinite(f.low) || !std::isfinite(f.high) || !(f.low < f.high))
      throw InputError(fmt::format("factor '{}': the low level ({}) must be below the high level ({})",
                                   f.name, f.low, f.high));
  }
}

std::vector<std::string> factor_names(std::span<const FactorRange> factors) {
  std::vector<std::string> names;
  for (const auto& f : factors) names.push_back(f.name);
  return names;
}

int Term::order() const { return std::accumulate(powers.begin(), powers.end(), 0); }

Term intercept_term(std::size_t factor_count) { return Term{std::vector<int>(factor_count, 0)}; }

double evaluate(const Term& term, std::span<const double> x) {
  double v = 1.0;
  for (std::size_t f = 0; f < term.powers.size(); ++f)
    for (int k = 0; k < term.powers[f]; ++k) v *= x[f];
  return v;
}

bool divides(const Term& lower, const Term& higher) {
  if (lower.powers.size() != higher.powers.size() || lower == higher) return false;
  for (std::size_t f = 0; f < lower.powers.size(); ++f)
    if (lower.powers[f] > higher.powers[f]) return false;
  return true;
}

std::string term_name(const Term& term, std::span<const std::string> factors) {
  if (term.is_intercept()) return "Intercept";
  std::string compact = compact_name(term, factors, false);
  // Keep the paper's compact spelling when it reads back unambiguously.
  try {
    if (parse_term(compact, factors) == term) return compact;
  } catch (const InputError&) {
  }
  return compact_name(term, factors, true);
}

Term parse_term(std::string_view text, std::span<const std::string> factors) {
  Term term = intercept_term(factors.size());
  if (text == "1" || text == "Intercept" || text == "intercept") return term;
  auto error = [&](std::string_view why) {
    return InputError(fmt::format("cannot read model term '{}': {} (factors: {})", text, why,
                                  join(factors)));
  };
  if (text.empty()) throw error("the name is empty");
  std::size_t pos = 0;
  while (pos < text.size()) {
    if (text[pos] == '*' && pos > 0) ++pos;
    // Longest factor name that matches here.
    std::size_t best = factors.size();
    std::size_t best_length = 0;
    for (std::size_t f = 0; f < factors.size(); ++f) {
      const std::string& name = factors[f];
      if (name.size() > best_length && text.substr(pos, name.size()) == name) {
        best = f;
        best_length = name.size();
      }
    }
    if (best == factors.size())
      throw error(fmt::format("no factor name at '{}'", text.substr(pos)));
    pos += best_length;
    if (pos < text.size() && text[pos] == '^') ++pos;
    int power = 0;
    std::size_t digits = 0;
    while (pos < text.size() && std::isdigit(static_cast<unsigned char>(text[pos]))) {
      power = power * 10 + (text[pos] - '0');
      ++pos;
      if (++digits > 2) throw error("exponent too large");
    }
    if (digits == 0) power = 1;
    if (power == 0) throw error("exponent 0");
    term.powers[best] += power;
  }
  return term;
}

std::vector<Term> polynomial_terms(std::size_t k, int degree, bool interactions_only) {
  std::vector<Term> terms{intercept_term(k)};
  auto unit = [k](std::size_t f, int p) {
    Term t = intercept_term(k);
    t.powers[f] = p;
    return t;
  };
  for (std::size_t f = 0; f < k; ++f) terms.push_back(unit(f, 1));
  if (degree >= 2) {
    for (std::size_t a = 0; a < k; ++a)
      for (std::size_t b = a + 1; b < k; ++b) {
        Term t = intercept_term(k);
        t.powers[a] = t.powers[b] = 1;
        terms.push_back(t);
      }
    if (!interactions_only)
      for (std::size_t f = 0; f < k; ++f) terms.push_back(unit(f, 2));
  }
  if (degree >= 3) {
    // Three-factor interactions, then A^2 B style terms, then cubes.
    for (std::size_t a = 0; a < k; ++a)
      for (std::size_t b = a + 1; b < k; ++b)
        for (std::size_t c = b + 1; c < k; ++c) {
          Term t = intercept_term(k);
          t.powers[a] = t.powers[b] = t.powers[c] = 1;
          terms.push_back(t);
        }
    if (!interactions_only) {
      for (std::size_t a = 0; a < k; ++a)
        for (std::size_t b = 0; b < k; ++b) {
          if (a == b) continue;
          Term t = intercept_term(k);
          t.powers[a] = 2;
          t.powers[b] = 1;
          terms.push_back(t);
        }
      for (std::size_t f = 0; f < k; ++f) terms.push_back(unit(f, 3));
    }
  }
  return terms;
}

std::vector<Term> model_terms(std::string_view spec, std::span<const std::string> factors) {
  const std::size_t k = factors.size();
  if (spec == "linear") return polynomial_terms(k, 1, false);
  if (spec == "2fi") return polynomial_terms(k, 2, true);
  if (spec == "quadratic") return polynomial_terms(k, 2, false);
  if (spec == "cubic") return polynomial_terms(k, 3, false);
  constexpr std::string_view prefix = "terms:";
  if (spec.substr(0, prefix.size()) != prefix)
    throw InputError(fmt::format(
        "unknown model '{}' (use linear, 2fi, quadratic, cubic, or terms:<term>,<term>,...)", spec));
  std::vector<Term> terms{intercept_term(k)};
  std::string_view list = spec.substr(prefix.size());
  std::size_t start = 0;
  while (start <= list.size()) {
    std::size_t end = list.find(',', start);
    if (end == std::string_view::npos) end = list.size();
    std::string_view item = list.substr(start, end - start);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item.empty()) throw InputError(fmt::format("model '{}': an empty term in the list", spec));
    Term t = parse_term(item, factors);
    if (!t.is_intercept()) {
      if (std::find(terms.begin(), terms.end(), t) != terms.end())
        throw InputError(fmt::format("model '{}': term '{}' appears twice", spec, term_name(t, factors)));
      terms.push_back(std::move(t));
    }
    start = end + 1;
  }
  return terms;
}

std::vector<Term> missing_for_hierarchy(std::span<const Term> terms) {
  std::set<std::vector<int>> present;
  for (const auto& t : terms) present.insert(t.powers);
  std::set<std::vector<int>> missing;
  for (const auto& t : terms) {
    // Enumerate every divisor of t (exponent vectors componentwise <=).
    std::vector<int> d(t.powers.size(), 0);
    for (;;) {
      if (!present.count(d)) missing.insert(d);
      std::size_t f = 0;
      while (f < d.size() && d[f] == t.powers[f]) d[f++] = 0;
      if (f == d.size()) break;
      ++d[f];
    }
  }
  std::vector<Term> out;
  for (const auto& m : missing) out.push_back(Term{m});
  std::sort(out.begin(), out.end(), [](const Term& a, const Term& b) { return a.order() < b.order(); });
  return out;
}

bool is_hierarchical(std::span<const Term> terms) { return missing_for_hierarchy(terms).empty(); }

double PolynomialModel::predict_coded(std::span<const double> coded) const {
  double y = 0.0;
  for (std::size_t t = 0; t < terms.size(); ++t) y += coef_coded[t] * evaluate(terms[t], coded);
  return y;
}

double PolynomialModel::predict_actual(std::span<const double> actual) const {
  const std::vector<double> coded = to_coded(actual);
  return predict_coded(coded);
}

std::vector<double> PolynomialModel::gradient_coded(std::span<const double> coded) const {
  std::vector<double> g(factors.size(), 0.0);
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const Term& term = terms[t];
    for (std::size_t f = 0; f < factors.size(); ++f) {
      const int p = term.powers[f];
      if (p == 0) continue;
      // d/dx_f of x_f^p * rest = p x_f^(p-1) * rest
      double v = coef_coded[t] * p;
      for (std::size_t g2 = 0; g2 < factors.size(); ++g2) {
        const int q = g2 == f ? p - 1 : term.powers[g2];
        for (int k = 0; k < q; ++k) v *= coded[g2];
      }
      g[f] += v;
    }
  }
  return g;
}

std::vector<double> PolynomialModel::to_coded(std::span<const double> actual) const {
  std::vector<double> x(factors.size());
  for (std::size_t f = 0; f < factors.size(); ++f) x[f] = factors[f].to_coded(actual[f]);
  return x;
}

std::vector<double> PolynomialModel::to_actual(std::span<const double> coded) const {
  std::vector<double> x(factors.size());
  for (std::size_t f = 0; f < factors.size(); ++f) x[f] = factors[f].to_actual(coded[f]);
  return x;
}

std::size_t PolynomialModel::factor_index(std::string_view name) const {
  for (std::size_t f = 0; f < factors.size(); ++f)
    if (factors[f].name == name) return f;
  const auto names = factor_names(factors);
  throw InputError(fmt::format("unknown factor '{}' (the model's factors are: {})", name, join(names)));
}

bool PolynomialModel::is_first_order() const {
  return std::all_of(terms.begin(), terms.end(), [](const Term& t) { return t.order() <= 1; });
}

}  // namespace tilth::calibration
