// SPDX-License-Identifier: MIT
#pragma once
// Factors, coding, and polynomial model terms.
//
// A term is a monomial in the factors, stored as one exponent per factor. Its name is the
// factor names concatenated with exponent digits after a power above one ("G2C2" = G^2 C^2);
// the intercept is "Intercept". Where that spelling would be ambiguous (a factor name that
// ends in a digit, or one that is the concatenation of others), names use '^' and '*'
// ("x1^2*x2"), which the parser also accepts.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace tilth::calibration {

// A factor's name and the actual values coded as -1 (low) and +1 (high).
struct FactorRange {
  std::string name;
  double low = -1.0;
  double high = 1.0;

  double centre() const { return 0.5 * (low + high); }
  double half_range() const { return 0.5 * (high - low); }
  double to_coded(double actual) const { return (actual - centre()) / half_range(); }
  double to_actual(double coded) const { return centre() + coded * half_range(); }
};

// Throws InputError unless every name is an identifier ([A-Za-z_][A-Za-z0-9_]*), names are
// distinct, and low < high (both finite).
void validate_factors(std::span<const FactorRange> factors);
std::vector<std::string> factor_names(std::span<const FactorRange> factors);

struct Term {
  std::vector<int> powers;  // one exponent per factor

  int order() const;  // total degree; 0 for the intercept
  bool is_intercept() const { return order() == 0; }
  friend bool operator==(const Term&, const Term&) = default;
};

Term intercept_term(std::size_t factor_count);
// Value of the monomial at x (one coordinate per factor).
double evaluate(const Term& term, std::span<const double> x);
// True when `lower` divides `higher` (every exponent <=) and they differ.
bool divides(const Term& lower, const Term& higher);

std::string term_name(const Term& term, std::span<const std::string> factors);
// Parses a term name by matching factor names, longest first, each followed by an optional
// exponent ('^' optional, digits), with optional '*' between factors. "1" and "Intercept"
// are the intercept. Throws InputError naming the text and the factors.
Term parse_term(std::string_view text, std::span<const std::string> factors);

// The terms of a named model: "linear", "2fi", "quadratic", "cubic", or
// "terms:<name>,<name>,..." (an explicit list; the intercept is added first if missing).
// The intercept is always the first term. Throws InputError for unknown names or duplicates.
std::vector<Term> model_terms(std::string_view spec, std::span<const std::string> factors);
// Terms of total degree 1..degree, all of them (degree 2 = full quadratic), in the order
// Design-Expert lists them: main effects, interactions, then powers.
std::vector<Term> polynomial_terms(std::size_t factor_count, int degree, bool interactions_only);

// Every divisor of every term is itself a term (the set is closed downwards). Then the model
// is the same model in coded and in actual units, and the equations convert exactly.
bool is_hierarchical(std::span<const Term> terms);
// The divisors that are missing for the set to be hierarchical.
std::vector<Term> missing_for_hierarchy(std::span<const Term> terms);

// A fitted polynomial response model, as needed to evaluate it: the factors and their
// coding, the terms and the coefficients in coded units.
struct PolynomialModel {
  std::vector<FactorRange> factors;
  std::vector<Term> terms;
  std::vector<double> coef_coded;
  std::string response = "Y";
  double response_min = 0.0;  // observed range of the response (desirability limits)
  double response_max = 0.0;

  std::size_t factor_count() const { return factors.size(); }
  double predict_coded(std::span<const double> coded) const;
  double predict_actual(std::span<const double> actual) const;
  // Gradient with respect to the coded coordinates.
  std::vector<double> gradient_coded(std::span<const double> coded) const;
  std::vector<double> to_coded(std::span<const double> actual) const;
  std::vector<double> to_actual(std::span<const double> coded) const;
  // Index of a factor by name; throws InputError listing the names.
  std::size_t factor_index(std::string_view name) const;
  // Only main effects (and the intercept).
  bool is_first_order() const;
};

}  // namespace tilth::calibration
