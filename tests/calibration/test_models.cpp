// SPDX-License-Identifier: MIT
// Model terms: names, parsing (multi-letter factor names, longest match), standard models,
// hierarchy, and evaluation of a polynomial model and its gradient.

#include <doctest/doctest.h>

#include "test_support.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/model.hpp"
#include "tilth_calibrate/random.hpp"

using namespace tilth::calibration;

TEST_SUITE("models") {
  TEST_CASE("term names follow the paper: letters concatenated, powers as digits") {
    const std::vector<std::string> f{"G", "C", "E", "A"};
    CHECK(parse_term("G2C2", f).powers == std::vector<int>{2, 2, 0, 0});
    CHECK(parse_term("GE2", f).powers == std::vector<int>{1, 0, 2, 0});
    CHECK(parse_term("A", f).powers == std::vector<int>{0, 0, 0, 1});
    CHECK(parse_term("G^2*C", f).powers == std::vector<int>{2, 1, 0, 0});
    CHECK(parse_term("Intercept", f).is_intercept());
    CHECK(parse_term("1", f).is_intercept());
    CHECK(term_name(parse_term("C2E", f), f) == "C2E");
    CHECK(term_name(intercept_term(4), f) == "Intercept");
    CHECK_THROWS_AS(parse_term("GX", f), InputError);
    CHECK_THROWS_AS(parse_term("", f), InputError);
    CHECK_THROWS_AS(parse_term("G0", f), InputError);
  }

  TEST_CASE("multi-letter factor names: longest match first, unambiguous names written back") {
    const std::vector<std::string> f{"gamma", "mu", "mur", "e"};
    CHECK(parse_term("gammamur2", f).powers == std::vector<int>{1, 0, 2, 0});  // mur, not mu + r
    CHECK(parse_term("mumur", f).powers == std::vector<int>{0, 1, 1, 0});
    CHECK(parse_term("gamma2e", f).powers == std::vector<int>{2, 0, 0, 1});
    SeededRandom rng(3);
    for (int trial = 0; trial < 200; ++trial) {
      Term t = intercept_term(f.size());
      for (auto& p : t.powers) p = static_cast<int>(rng.below(3));
      CHECK(parse_term(term_name(t, f), f) == t);
    }
    // Names ending in digits are written with ^ and * so that they read back the same.
    const std::vector<std::string> x{"x1", "x2", "x12"};
    Term t = intercept_term(3);
    t.powers = {2, 1, 0};
    const std::string name = term_name(t, x);
    CHECK(name == "x1^2*x2");
    CHECK(parse_term(name, x) == t);
    CHECK(parse_term("x12", x).powers == std::vector<int>{0, 0, 1});
  }

  TEST_CASE("standard models have the textbook number of terms") {
    const std::vector<std::string> f{"A", "B", "C", "D", "E"};
    const std::size_t k = f.size();
    CHECK(model_terms("linear", f).size() == k + 1);
    CHECK(model_terms("2fi", f).size() == 1 + k + k * (k - 1) / 2);
    CHECK(model_terms("quadratic", f).size() == (k + 1) * (k + 2) / 2);
    CHECK(model_terms("cubic", f).size() == (k + 1) * (k + 2) * (k + 3) / 6);
    const auto cubic = model_terms("cubic", f);
    for (std::size_t i = 0; i < cubic.size(); ++i)
      for (std::size_t j = 0; j < i; ++j) CHECK_FALSE(cubic[i] == cubic[j]);
    CHECK(model_terms("quadratic", f).front().is_intercept());
    const auto explicit_terms = model_terms("terms:A,B,AB,A2", f);
    CHECK(explicit_terms.size() == 5);
    CHECK(explicit_terms[3].powers == std::vector<int>{1, 1, 0, 0, 0});
    CHECK_THROWS_AS(model_terms("terms:A,A", f), InputError);
    CHECK_THROWS_AS(model_terms("quartic", f), InputError);
    CHECK_THROWS_AS(model_terms("terms:A,,B", f), InputError);
  }

  TEST_CASE("hierarchy: every divisor of a term is present") {
    const std::vector<std::string> f{"G", "C", "E", "A"};
    CHECK(is_hierarchical(model_terms("quadratic", f)));
    CHECK(is_hierarchical(model_terms(
        "terms:G,C,E,A,GC,GE,GA,CE,CA,EA,G2,C2,E2,A2,G2C,G2E,G2A,GC2,GE2,C2E,C2A,CE2,G2C2,G2E2", f)));
    const auto broken = model_terms("terms:G,G2C", f);
    CHECK_FALSE(is_hierarchical(broken));
    const auto missing = missing_for_hierarchy(broken);
    std::vector<std::string> names;
    for (const auto& t : missing) names.push_back(term_name(t, f));
    CHECK(names == std::vector<std::string>{"C", "GC", "G2"});
    CHECK(divides(parse_term("GC", f), parse_term("G2C", f)));
    CHECK_FALSE(divides(parse_term("GC", f), parse_term("GC", f)));
    CHECK_FALSE(divides(parse_term("E", f), parse_term("G2C", f)));
  }

  TEST_CASE("a polynomial model evaluates in coded and actual units, with an exact gradient") {
    PolynomialModel m;
    m.factors = {{"G", 0.2, 0.5}, {"C", 0.02, 0.05}, {"E", 0.3, 0.6}};
    const std::vector<std::string> names{"G", "C", "E"};
    m.terms = model_terms("terms:G,C,E,GC,G2,C2E,G2E2", names);
    m.coef_coded = {1.0, 2.0, -1.5, 0.5, 0.75, -2.0, 1.25, 0.3};
    const std::vector<double> x{0.3, -0.7, 0.45};
    const double expected = 1.0 + 2.0 * 0.3 - 1.5 * -0.7 + 0.5 * 0.45 + 0.75 * 0.3 * -0.7 - 2.0 * 0.09 +
                            1.25 * 0.49 * 0.45 + 0.3 * 0.09 * 0.2025;
    CHECK(m.predict_coded(x) == doctest::Approx(expected).epsilon(1e-14));
    CHECK(m.predict_actual(m.to_actual(x)) == doctest::Approx(expected).epsilon(1e-12));
    const auto g = m.gradient_coded(x);
    for (std::size_t f = 0; f < 3; ++f) {
      std::vector<double> hi = x, lo = x;
      hi[f] += 1e-6;
      lo[f] -= 1e-6;
      CHECK(g[f] == doctest::Approx((m.predict_coded(hi) - m.predict_coded(lo)) / 2e-6).epsilon(1e-7));
    }
    CHECK(m.factor_index("E") == 2);
    CHECK_THROWS_AS(m.factor_index("Z"), InputError);
    CHECK_FALSE(m.is_first_order());
  }

  TEST_CASE("factor validation") {
    CHECK_NOTHROW(validate_factors(std::vector<FactorRange>{{"G", 0.2, 0.5}, {"mu_r", 0, 1}}));
    CHECK_THROWS_AS(validate_factors(std::vector<FactorRange>{{"G", 0.5, 0.2}}), InputError);
    CHECK_THROWS_AS(validate_factors(std::vector<FactorRange>{{"G", 0.2, 0.2}}), InputError);
    CHECK_THROWS_AS(validate_factors(std::vector<FactorRange>{{"2G", 0, 1}}), InputError);
    CHECK_THROWS_AS(validate_factors(std::vector<FactorRange>{{"G", 0, 1}, {"G", 0, 2}}), InputError);
    CHECK_THROWS_AS(validate_factors(std::vector<FactorRange>{}), InputError);
  }
}
