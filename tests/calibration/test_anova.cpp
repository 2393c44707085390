// SPDX-License-Identifier: MIT
// The fit and its ANOVA on designs and data that are not the paper's: small cases solved by
// hand, generated designs with known coefficients plus noise, and identities every correct
// implementation satisfies (Type III = extra sum of squares, PRESS = leave-one-out).

#include <doctest/doctest.h>

#include <boost/math/distributions/students_t.hpp>
#include <algorithm>
#include <cmath>
#include <fmt/ranges.h>

#include "test_support.hpp"
#include "tilth_calibrate/anova.hpp"
#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/model_json.hpp"
#include "tilth_calibrate/random.hpp"

using namespace tilth::calibration;

namespace {

// Normal deviates from the seeded generator (Box-Muller), reproducible everywhere.
double normal_deviate(SeededRandom& rng) {
  const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

std::vector<FactorRange> unit_ranges(int k) {
  std::vector<FactorRange> r;
  for (int f = 0; f < k; ++f) r.push_back(FactorRange{std::string(1, static_cast<char>('A' + f)), -1.0, 1.0});
  return r;
}

// Residual sum of squares of an ordinary least-squares fit, by an independent method (SVD).
double rss(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  const Eigen::VectorXd b = x.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(y);
  return (y - x * b).squaredNorm();
}

}  // namespace

TEST_SUITE("anova") {
  TEST_CASE("simple linear regression against the hand formulas") {
    // y = a + b x on four points; b = Sxy / Sxx, SS_regression = Sxy^2 / Sxx.
    Eigen::MatrixXd x(4, 1);
    x << 1.0, 2.0, 4.0, 5.0;
    Eigen::VectorXd y(4);
    y << 2.0, 3.0, 7.0, 8.0;
    const double xbar = 3.0, ybar = 5.0;
    double sxx = 0, sxy = 0, syy = 0;
    for (int i = 0; i < 4; ++i) {
      sxx += (x(i, 0) - xbar) * (x(i, 0) - xbar);
      sxy += (x(i, 0) - xbar) * (y(i) - ybar);
      syy += (y(i) - ybar) * (y(i) - ybar);
    }
    const double slope = sxy / sxx, intercept = ybar - slope * xbar;
    const ModelFit fit = fit_model({{"X", 1.0, 5.0}}, model_terms("linear", std::vector<std::string>{"X"}), x, y);
    CHECK(fit.term("X").coef_actual == doctest::Approx(slope).epsilon(1e-12));
    CHECK(fit.term("Intercept").coef_actual == doctest::Approx(intercept).epsilon(1e-12));
    CHECK(fit.term("X").coef_coded == doctest::Approx(slope * 2.0).epsilon(1e-12));  // half-range 2
    CHECK(fit.model.ss == doctest::Approx(sxy * sxy / sxx).epsilon(1e-12));
    CHECK(fit.cor_total.ss == doctest::Approx(syy).epsilon(1e-12));
    const double ss_res = syy - sxy * sxy / sxx;
    CHECK(fit.residual.ss == doctest::Approx(ss_res).epsilon(1e-10));
    CHECK(fit.residual.df == 2);
    const double se_slope = std::sqrt(ss_res / 2.0 / sxx);
    CHECK(fit.term("X").se_actual == doctest::Approx(se_slope).epsilon(1e-10));
    // For one degree of freedom F = t^2 and p is the two-sided t probability.
    const double t = slope / se_slope;
    CHECK(fit.term("X").anova.f == doctest::Approx(t * t).epsilon(1e-10));
    const boost::math::students_t_distribution<double> student(2.0);
    CHECK(fit.term("X").anova.p == doctest::Approx(2.0 * boost::math::cdf(boost::math::complement(student, t))).epsilon(1e-8));
    CHECK(fit.r2 == doctest::Approx(sxy * sxy / (sxx * syy)).epsilon(1e-12));
    CHECK(fit.adj_r2 == doctest::Approx(1.0 - (ss_res / 2.0) / (syy / 3.0)).epsilon(1e-12));
    CHECK_FALSE(fit.saturated);
    CHECK_FALSE(fit.pure_error.has_value());
    CHECK_FALSE(fit.lack_of_fit.has_value());
  }

  TEST_CASE("a generated face-centred CCD with known coefficients plus noise") {
    const int k = 3;
    const Design d = central_composite(k, 1.0, 5);
    const std::vector<FactorRange> ranges{{"T", 10.0, 30.0}, {"P", 1.0, 3.0}, {"v", 0.1, 0.5}};
    const Eigen::MatrixXd actual = coded_to_actual(d.coded, ranges);
    // y = 10 + 2 T - 3 P + 0.5 v + 1.5 T P - 2 T^2 (coded units) + N(0, 0.1^2)
    const std::vector<double> truth{10, 2, -3, 0.5, 1.5, 0, 0, -2, 0, 0};
    const auto terms = model_terms("quadratic", factor_names(ranges));
    SeededRandom rng(11);
    const Eigen::MatrixXd x = model_matrix(terms, d.coded);
    Eigen::VectorXd y = x * Eigen::Map<const Eigen::VectorXd>(truth.data(), 10);
    for (Eigen::Index r = 0; r < y.size(); ++r) y(r) += 0.1 * normal_deviate(rng);

    const ModelFit fit = fit_model(ranges, terms, actual, y, "Y");
    REQUIRE(fit.terms.size() == 10);
    for (std::size_t j = 0; j < 10; ++j) {
      CAPTURE(fit.terms[j].name);
      CHECK(std::abs(fit.terms[j].coef_coded - truth[j]) < 4.0 * fit.terms[j].se_coded);
    }
    CHECK(fit.residual.df == static_cast<double>(d.runs() - 10));
    CHECK(fit.pure_error->df == 4);  // 5 centre runs
    CHECK(fit.lack_of_fit->df == fit.residual.df - 4);
    CHECK(fit.lack_of_fit->ss + fit.pure_error->ss == doctest::Approx(fit.residual.ss).epsilon(1e-10));
    CHECK(fit.lack_of_fit->p > 0.001);  // the model is the true one
    CHECK_THROWS_AS(fit.term("A"), InputError);
    // Pure error by hand: the centre runs' scatter about their mean.
    double centre_mean = 0.0, ss_pure = 0.0;
    for (Eigen::Index r = d.runs() - 5; r < d.runs(); ++r) centre_mean += y(r) / 5.0;
    for (Eigen::Index r = d.runs() - 5; r < d.runs(); ++r) ss_pure += (y(r) - centre_mean) * (y(r) - centre_mean);
    CHECK(fit.pure_error->ss == doctest::Approx(ss_pure).epsilon(1e-10));

    SUBCASE("Type III sum of squares = the extra sum of squares of refitting without the term") {
      for (std::size_t j = 1; j < terms.size(); ++j) {
        Eigen::MatrixXd without(x.rows(), x.cols() - 1);
        without << x.leftCols(static_cast<Eigen::Index>(j)), x.rightCols(x.cols() - static_cast<Eigen::Index>(j) - 1);
        CAPTURE(fit.terms[j].name);
        CHECK(fit.terms[j].anova.ss == doctest::Approx(rss(without, y) - rss(x, y)).epsilon(1e-8));
        CHECK(fit.terms[j].anova.f == doctest::Approx(fit.terms[j].anova.ss / (fit.residual.ss / fit.residual.df)).epsilon(1e-12));
      }
    }
    SUBCASE("predicted R^2 from PRESS = leave-one-out refits") {
      double press = 0.0;
      for (Eigen::Index out = 0; out < x.rows(); ++out) {
        Eigen::MatrixXd xs(x.rows() - 1, x.cols());
        Eigen::VectorXd ys(x.rows() - 1);
        for (Eigen::Index r = 0, i = 0; r < x.rows(); ++r) {
          if (r == out) continue;
          xs.row(i) = x.row(r);
          ys(i++) = y(r);
        }
        const Eigen::VectorXd b = xs.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(ys);
        const double e = y(out) - x.row(out).dot(b);
        press += e * e;
      }
      CHECK(fit.press == doctest::Approx(press).epsilon(1e-9));
      CHECK(fit.pred_r2 == doctest::Approx(1.0 - press / fit.cor_total.ss).epsilon(1e-9));
    }
    SUBCASE("actual-unit coefficients equal a direct fit in actual units") {
      const Eigen::MatrixXd xa = model_matrix(terms, actual);
      const Eigen::VectorXd b = xa.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(y);
      for (std::size_t j = 0; j < terms.size(); ++j) {
        CAPTURE(fit.terms[j].name);
        CHECK(fit.terms[j].coef_actual == doctest::Approx(b(static_cast<Eigen::Index>(j))).epsilon(1e-7));
      }
      // And both equations give the same predictions.
      const PolynomialModel m = fit.polynomial();
      for (Eigen::Index r = 0; r < actual.rows(); ++r) {
        std::vector<double> a(static_cast<std::size_t>(k));
        for (int f = 0; f < k; ++f) a[static_cast<std::size_t>(f)] = actual(r, f);
        double by_actual = 0.0;
        for (std::size_t j = 0; j < terms.size(); ++j) by_actual += fit.terms[j].coef_actual * evaluate(terms[j], a);
        CHECK(by_actual == doctest::Approx(m.predict_actual(a)).epsilon(1e-10));
      }
    }
    SUBCASE("R^2, adjusted R^2 and adequate precision follow their definitions") {
      const double n = static_cast<double>(y.size()), p = 10.0;
      CHECK(fit.r2 == doctest::Approx(1.0 - fit.residual.ss / fit.cor_total.ss));
      CHECK(fit.adj_r2 == doctest::Approx(1.0 - (fit.residual.ss / (n - p)) / (fit.cor_total.ss / (n - 1))));
      const double range = fit.fitted.maxCoeff() - fit.fitted.minCoeff();
      // Average prediction variance computed from the leverages: mean(h) s^2.
      const double mean_variance = fit.leverage.mean() * fit.residual.ss / (n - p);
      CHECK(fit.adeq_precision == doctest::Approx(range / std::sqrt(mean_variance)).epsilon(1e-9));
      CHECK(fit.leverage.sum() == doctest::Approx(p));
    }
    SUBCASE("Type III in actual units differs for lower-order terms but not for the highest ones") {
      const ModelFit in_actual = fit_model(ranges, terms, actual, y, "Y", Coding::actual);
      CHECK(in_actual.term("TP").anova.ss == doctest::Approx(fit.term("TP").anova.ss).epsilon(1e-8));
      CHECK(in_actual.term("T2").anova.ss == doctest::Approx(fit.term("T2").anova.ss).epsilon(1e-8));
      CHECK(std::abs(in_actual.term("T").anova.ss - fit.term("T").anova.ss) > 1e-3 * fit.term("T").anova.ss);
      CHECK(in_actual.residual.ss == doctest::Approx(fit.residual.ss).epsilon(1e-9));
    }
  }

  TEST_CASE("saturated models are flagged, and R^2 = 1 is not presented as a fit") {
    SUBCASE("as many terms as distinct points, with replicates") {
      Eigen::MatrixXd x(6, 1);
      x << -1, -1, 0, 0, 1, 1;
      Eigen::VectorXd y(6);
      y << 1.0, 1.2, 3.0, 3.1, 2.0, 2.3;
      const ModelFit fit = fit_model(unit_ranges(1), model_terms("quadratic", std::vector<std::string>{"A"}), x, y);
      CHECK(fit.saturated);
      CHECK(fit.distinct_points == 3);
      REQUIRE(fit.lack_of_fit.has_value());
      CHECK(fit.lack_of_fit->df == 0);
      CHECK(std::isnan(fit.lack_of_fit->f));
      CHECK(fit.pure_error->df == 3);
      CHECK(fit.residual.ss == doctest::Approx(fit.pure_error->ss));
      CHECK(std::isfinite(fit.pred_r2));  // leverage 1/2 everywhere: PRESS exists
      bool noted = false;
      for (const auto& n : fit.notes) noted = noted || n.find("saturated") != std::string::npos;
      CHECK(noted);
    }
    SUBCASE("no residual degrees of freedom at all") {
      const Design d = full_factorial(2, 2, 0);
      Eigen::VectorXd y(4);
      y << 1, 4, 2, 7;
      const ModelFit fit = fit_model(unit_ranges(2), model_terms("2fi", std::vector<std::string>{"A", "B"}), d.coded, y);
      CHECK(fit.saturated);
      CHECK(fit.residual.df == 0);
      CHECK(fit.r2 == doctest::Approx(1.0));
      CHECK(std::isnan(fit.adj_r2));
      CHECK(std::isnan(fit.pred_r2));  // every run has leverage 1
      CHECK(std::isnan(fit.term("AB").anova.f));
      CHECK(std::isnan(fit.term("AB").se_coded));
      CHECK(fit.term("AB").coef_coded == doctest::Approx((1.0 - 4.0 - 2.0 + 7.0) / 4.0));
    }
  }

  TEST_CASE("aliased terms are named, not silently dropped") {
    const Design d = box_behnken(3, 3);
    Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(d.runs(), 1.0, 2.0);
    try {
      fit_model(unit_ranges(3), model_terms("cubic", std::vector<std::string>{"A", "B", "C"}), d.coded, y);
      FAIL("expected an AliasError");
    } catch (const AliasError& e) {
      // On three levels x^3 = x; the Box-Behnken design also confounds A^2 B with A B^2 partners.
      const auto& a = e.aliased_terms;
      CHECK(std::find(a.begin(), a.end(), "A3") != a.end());
      CHECK(std::find(a.begin(), a.end(), "B3") != a.end());
      CHECK(std::find(a.begin(), a.end(), "A") == a.end());
      CHECK(std::string(e.what()).find("A3 = 1*A") != std::string::npos);
    }
    Eigen::MatrixXd x(3, 1);
    x << 0, 1, 2;
    CHECK_THROWS_AS(fit_model({{"A", 0, 2}}, model_terms("cubic", std::vector<std::string>{"A"}), x, Eigen::Vector3d(1, 2, 3)),
                    AliasError);
  }

  TEST_CASE("backward reduction keeps hierarchy and stops at alpha out") {
    const Design d = box_behnken(3, 4);
    const auto names = std::vector<std::string>{"A", "B", "C"};
    SeededRandom rng(17);
    // True model: A, B, AB and A^2 only; C has no effect.
    Eigen::VectorXd y(d.runs());
    for (Eigen::Index r = 0; r < d.runs(); ++r) {
      const double a = d.coded(r, 0), b = d.coded(r, 1);
      y(r) = 20 + 3 * a - 2 * b + 1.5 * a * b - 2.5 * a * a + 0.2 * normal_deviate(rng);
    }
    const ReducedFit reduced = reduce_backward(unit_ranges(3), model_terms("quadratic", names), d.coded, y, "Y", Coding::coded, 0.1);
    std::vector<std::string> kept;
    for (const auto& t : reduced.fit.terms) kept.push_back(t.name);
    MESSAGE("kept: " << fmt::format("{}", fmt::join(kept, " ")));
    for (const char* must : {"A", "B", "AB", "A2"}) CHECK(std::find(kept.begin(), kept.end(), must) != kept.end());
    CHECK(std::find(kept.begin(), kept.end(), "C2") == kept.end());
    CHECK(is_hierarchical(reduced.fit.polynomial().terms));
    for (const auto& s : reduced.removed) CHECK(s.p > 0.1);
    // The terms that could still be removed all pass alpha out.
    for (std::size_t j = 1; j < reduced.fit.terms.size(); ++j) {
      bool contained = false;
      for (const auto& other : reduced.fit.terms) contained = contained || divides(reduced.fit.terms[j].term, other.term);
      if (!contained) CHECK(reduced.fit.terms[j].anova.p <= 0.1);
    }
    CHECK(reduced.removed.size() + reduced.fit.terms.size() == 10);
  }

  TEST_CASE("hierarchy keeps a weak main effect under a strong square") {
    const Design d = box_behnken(3, 3);
    SeededRandom rng(23);
    Eigen::VectorXd y(d.runs());
    for (Eigen::Index r = 0; r < d.runs(); ++r) y(r) = 5 + 4 * d.coded(r, 2) * d.coded(r, 2) + 2 * d.coded(r, 1) + 0.05 * normal_deviate(rng);
    const ReducedFit reduced = reduce_backward(unit_ranges(3), model_terms("quadratic", std::vector<std::string>{"A", "B", "C"}), d.coded, y);
    std::vector<std::string> kept;
    for (const auto& t : reduced.fit.terms) kept.push_back(t.name);
    CHECK(std::find(kept.begin(), kept.end(), "C2") != kept.end());
    CHECK(std::find(kept.begin(), kept.end(), "C") != kept.end());  // p large, kept for hierarchy
    CHECK(reduced.fit.term("C").anova.p > 0.1);
  }

  TEST_CASE("Lenth's pseudo standard error for a saturated two-level screening design") {
    const Design d = full_factorial(3, 2, 0);
    Eigen::VectorXd y(8);
    y << 10, 18, 11, 19, 12, 21, 12.5, 20;
    std::vector<std::string> names{"A", "B", "C"};
    const ModelFit fit = fit_model(unit_ranges(3), model_terms("terms:A,B,C,AB,AC,BC,ABC", names), d.coded, y);
    const EffectScreening s = standardised_effects(fit);
    CHECK(s.method == "Lenth's pseudo standard error");
    // By hand: s0 = 1.5 median |c|, PSE = 1.5 median of |c| < 2.5 s0.
    std::vector<double> c;
    for (std::size_t j = 1; j < fit.terms.size(); ++j) c.push_back(std::abs(fit.terms[j].coef_coded));
    std::vector<double> sorted = c;
    std::sort(sorted.begin(), sorted.end());
    const double s0 = 1.5 * sorted[3];
    std::vector<double> small;
    for (double v : sorted)
      if (v < 2.5 * s0) small.push_back(v);
    const double median_small = small.size() % 2 ? small[small.size() / 2] : 0.5 * (small[small.size() / 2 - 1] + small[small.size() / 2]);
    const double pse = 1.5 * median_small;
    CHECK(s.effects.front().term == "A");
    CHECK(s.effects.front().t == doctest::Approx(fit.term("A").coef_coded / pse));
    CHECK(s.df == doctest::Approx(7.0 / 3.0));
    for (std::size_t i = 1; i < s.effects.size(); ++i) CHECK(std::abs(s.effects[i - 1].t) >= std::abs(s.effects[i].t));
  }

  TEST_CASE("bad input is refused with a reason") {
    Eigen::MatrixXd x(3, 1);
    x << 0, 1, 2;
    const Eigen::Vector3d y(1, 2, 3);
    CHECK_THROWS_AS(fit_model({{"A", 0, 2}, {"B", 0, 1}}, model_terms("linear", std::vector<std::string>{"A", "B"}), x, y), InputError);
    CHECK_THROWS_AS(fit_model({{"A", 0, 2}}, model_terms("linear", std::vector<std::string>{"A"}), x, Eigen::Vector2d(1, 2)), InputError);
    Eigen::MatrixXd constant(3, 1);
    constant << 1, 1, 1;
    CHECK_THROWS_AS(ranges_from_data({"A"}, constant), InputError);
    CHECK(relative_error_percent(28.14, 36.03) == doctest::Approx((28.14 - 36.03) / 36.03 * 100.0));
    CHECK_THROWS_AS(relative_error_percent(1.0, 0.0), InputError);
    CHECK(relative_error_percent(10.0, -2.0) == doctest::Approx(600.0));  // above a negative measurement: positive
  }

  TEST_CASE("rounding noise is not information") {
    // Actual levels whose centre codes to -5.6e-16: ABC is zero in every Box-Behnken run.
    const Design bbd = box_behnken(3, 3);
    const std::vector<FactorRange> ranges{{"A", 0.1, 0.2}, {"B", 0.2, 0.35}, {"C", 0.3, 0.5}};
    const Eigen::MatrixXd actual = coded_to_actual(bbd.coded, ranges);
    SeededRandom rng(5);
    Eigen::VectorXd y(bbd.runs());
    for (Eigen::Index r = 0; r < y.size(); ++r) y(r) = 10 + 2 * bbd.coded(r, 0) - bbd.coded(r, 1) + 0.1 * normal_deviate(rng);
    CHECK_THROWS_AS(fit_model(ranges, model_terms("terms:A,B,C,ABC", factor_names(ranges)), actual, y), AliasError);
    // Lack of fit far below the total: its sum of squares is still residual - pure error, not 0.
    const Design four = box_behnken(4, 3);
    const std::vector<FactorRange> unit{{"A", -1, 1}, {"B", -1, 1}, {"C", -1, 1}, {"D", -1, 1}};
    Eigen::VectorXd smooth(four.runs());
    for (Eigen::Index r = 0; r < smooth.size(); ++r) {
      const double a = four.coded(r, 0), b = four.coded(r, 1);
      smooth(r) = 50 + 10 * a + 5 * b * b + 1e-6 * normal_deviate(rng);  // residual ~1e-12 of the total
    }
    const ModelFit fine = fit_model(unit, model_terms("quadratic", factor_names(unit)), four.coded, smooth);
    REQUIRE(fine.lack_of_fit);
    CHECK(fine.lack_of_fit->ss > 0.0);
    CHECK(fine.lack_of_fit->ss + fine.pure_error->ss == doctest::Approx(fine.residual.ss).epsilon(1e-6));
    // A constant response, and one whose squares overflow, are refused.
    CHECK_THROWS_WITH_AS(fit_model(ranges, model_terms("linear", factor_names(ranges)), actual, Eigen::VectorXd::Constant(bbd.runs(), 1.0)),
                         doctest::Contains("the same in every run"), InputError);
    Eigen::VectorXd huge = y;
    huge(0) = 1e308;
    CHECK_THROWS_WITH_AS(fit_model(ranges, model_terms("linear", factor_names(ranges)), actual, huge), doctest::Contains("overflow"),
                         InputError);
  }

  TEST_CASE("a fit of the intercept alone: R^2 0 and a formula --model reads back") {
    const std::vector<FactorRange> ranges{{"A", -1, 1}, {"B", -1, 1}};
    Eigen::MatrixXd x(5, 2);
    x << -1, -1, 1, -1, -1, 1, 1, 1, 0, 0;
    const Eigen::VectorXd y = (Eigen::VectorXd(5) << 0.3, 0.1, 0.7, 0.2, 0.9).finished();
    const ModelFit fit = fit_model(ranges, model_terms("terms:1", factor_names(ranges)), x, y);
    CHECK(fit.r2 == 0.0);
    const std::string formula = model_fit_to_json(fit).at("formula").as_string();
    CHECK(formula == "terms:1");
    CHECK(model_terms(formula, factor_names(ranges)).size() == 1);
  }

  TEST_CASE("actual coding keeps its digits where a factor's offset is large against its range") {
    // B^2's Type III sum of squares in actual units does not depend on A's offset.
    const Design bbd = box_behnken(3, 3);
    SeededRandom rng(9);
    Eigen::VectorXd y(bbd.runs());
    for (Eigen::Index r = 0; r < y.size(); ++r)
      y(r) = 3 + bbd.coded(r, 0) + 0.4 * bbd.coded(r, 1) * bbd.coded(r, 1) + 0.05 * normal_deviate(rng);
    const auto fit_with_a_from = [&](double a_low) {
      const std::vector<FactorRange> ranges{{"A", a_low, a_low + 10}, {"B", 0.2, 0.35}, {"C", 0.3, 0.5}};
      return fit_model(ranges, model_terms("quadratic", factor_names(ranges)), coded_to_actual(bbd.coded, ranges), y, "Y",
                       Coding::actual);
    };
    const ModelFit near = fit_with_a_from(0.0), far = fit_with_a_from(1e6);
    CHECK(far.term("B2").anova.ss == doctest::Approx(near.term("B2").anova.ss).epsilon(1e-8));
    CHECK(far.term("B2").anova.p == doctest::Approx(near.term("B2").anova.p).epsilon(1e-8));
  }

  TEST_CASE("agreement: the difference of two means in standard errors") {
    // Two runs of sd 2 against 5 tests of sd 1: se = sqrt(1/5 + 4/2).
    const Agreement both = agreement(33.0, 2.0, 2, 36.0, 1.0, 5);
    CHECK_FALSE(both.simulated_sd_assumed);
    CHECK(both.standard_error == doctest::Approx(std::sqrt(0.2 + 2.0)));
    CHECK(both.z == doctest::Approx(-3.0 / std::sqrt(2.2)));
    // One run: its scatter is taken as one test's, se = sqrt(1/5 + 1).
    const Agreement one = agreement(33.0, std::nan(""), 1, 36.0, 1.0, 5);
    CHECK(one.simulated_sd_assumed);
    CHECK(one.z == doctest::Approx(-3.0 / std::sqrt(1.2)));
    CHECK(std::isnan(agreement(33.0, 2.0, 2, 36.0, std::nan(""), 5).z));  // no measured sd
    CHECK(std::isnan(agreement(33.0, 0.0, 3, 36.0, 0.0, 5).z));          // no scatter at all
  }
}
