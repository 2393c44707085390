// SPDX-License-Identifier: MIT
// The seed paper's screening stage: Table 6 from Table 5 (12-run Plackett-Burman, 7 factors
// and 4 dummy columns), and Table 7 (steepest ascent, Eq. 1 relative errors).

#include <doctest/doctest.h>
#include <yaml-cpp/yaml.h>

#include "test_support.hpp"
#include "tilth_calibrate/anova.hpp"
#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/steepest.hpp"

using namespace tilth::calibration;

namespace {

struct Screening {
  std::vector<FactorRange> ranges;
  std::vector<std::string> names;
  Eigen::MatrixXd actual;
  Eigen::VectorXd y;
};

Screening load_table5() {
  Screening s;
  const CsvTable levels = calibration_test::paper_table("table4_factor_levels.csv");
  for (std::size_t r = 0; r < levels.rows.size(); ++r) {
    s.names.push_back(levels.rows[r][levels.column("symbol")]);
    s.ranges.push_back(FactorRange{s.names.back(), levels.number(r, levels.column("low_level")),
                                   levels.number(r, levels.column("high_level"))});
  }
  const CsvTable table5 = calibration_test::paper_table("table5_plackett_burman.csv");
  s.actual = calibration_test::columns(table5, s.names);
  s.y = calibration_test::column(table5, "Y_deg");
  return s;
}

ModelFit fit_table5(const Screening& s) { return fit_model(s.ranges, model_terms("linear", s.names), s.actual, s.y, "Y_deg"); }

YAML::Node scalars() { return YAML::LoadFile(calibration_test::paper_data("scalars.yaml").string()); }

}  // namespace

TEST_SUITE("paper_pb") {
  TEST_CASE("Table 6 from Table 5 to the printed precision") {
    const Screening s = load_table5();
    const ModelFit fit = fit_table5(s);
    const CsvTable table6 = calibration_test::paper_table("table6_pb_anova_published.csv");
    int rows_checked = 0;
    for (std::size_t r = 0; r < table6.rows.size(); ++r) {
      const auto& row = table6.rows[r];
      const std::string source = row[table6.column("source")];
      CAPTURE(source);
      AnovaLine line;
      if (source == "Model") line = fit.model;
      else if (source == "Residual") line = fit.residual;
      else if (source == "Cor total") line = fit.cor_total;
      else line = fit.term(source).anova;
      CHECK_PRINTED(line.ss, row[table6.column("sum_of_squares")]);
      CHECK_PRINTED(line.df, row[table6.column("df")]);
      if (!row[table6.column("mean_square")].empty()) CHECK_PRINTED(line.ms, row[table6.column("mean_square")]);
      if (!row[table6.column("f_value")].empty()) CHECK_PRINTED(line.f, row[table6.column("f_value")]);
      if (!row[table6.column("p_value")].empty()) CHECK_PRINTED(line.p, row[table6.column("p_value")]);
      const std::string stars = row[table6.column("significance")];
      if (std::isfinite(line.p)) CHECK(stars == (line.p < 0.01 ? "**" : line.p < 0.05 ? "*" : ""));
      ++rows_checked;
    }
    CHECK(rows_checked == 10);
    // A and E tie exactly (the same contrast size, opposite signs).
    CHECK(fit.term("A").anova.ss == doctest::Approx(fit.term("E").anova.ss).epsilon(1e-12));
    CHECK(fit.term("A").coef_coded == doctest::Approx(-fit.term("E").coef_coded).epsilon(1e-12));
    MESSAGE("Table 6: Model SS " << fit.model.ss << " F " << fit.model.f << " p " << fit.model.p << "; G SS "
                                 << fit.term("G").anova.ss << ", C " << fit.term("C").anova.ss << ", A = E "
                                 << fit.term("A").anova.ss << "; residual " << fit.residual.ss << " on "
                                 << fit.residual.df << " df");
    // The paper's order of significance: G, C, then E and A; B, D, F not significant.
    const EffectScreening effects = standardised_effects(fit);
    CHECK(effects.effects[0].term == "G");
    CHECK(effects.effects[1].term == "C");
    for (const char* weak : {"B", "D", "F"}) CHECK(fit.term(weak).anova.p > 0.05);
    CHECK(fit.term("B").coef_coded < 0);  // the negative effect the paper discusses (Figure 12)
  }

  TEST_CASE("the 4 residual degrees of freedom are the 4 dummy columns") {
    const Screening s = load_table5();
    const ModelFit fit = fit_table5(s);
    CHECK(fit.residual.df == 4);
    const Eigen::MatrixXd coded = actual_to_coded(s.actual, s.ranges);
    const Eigen::MatrixXd dummies = complete_orthogonal_array(coded);
    REQUIRE(dummies.cols() == 4);
    // Each dummy column's effect sum of squares, (sum y d)^2 / N, adds up to the residual.
    double dummy_ss = 0.0;
    for (Eigen::Index c = 0; c < 4; ++c) {
      const double contrast = s.y.dot(dummies.col(c));
      dummy_ss += contrast * contrast / 12.0;
    }
    CHECK(dummy_ss == doctest::Approx(fit.residual.ss).epsilon(1e-10));
    CHECK_PRINTED(dummy_ss, "15.13");
    // Fitting all 11 columns saturates the design; the dummies then carry exactly the residual.
    std::vector<FactorRange> ranges = s.ranges;
    std::vector<std::string> names = s.names;
    Eigen::MatrixXd all(12, 11);
    all << coded, dummies;
    for (int c = 0; c < 7; ++c) ranges[static_cast<std::size_t>(c)] = FactorRange{names[static_cast<std::size_t>(c)], -1, 1};
    for (int c = 1; c <= 4; ++c) {
      names.push_back(fmt::format("d{}", c));
      ranges.push_back(FactorRange{names.back(), -1, 1});
    }
    const ModelFit saturated = fit_model(ranges, model_terms("linear", names), all, s.y, "Y_deg");
    CHECK(saturated.residual.df == 0);
    CHECK(saturated.saturated);
    double sum = 0.0;
    for (int c = 1; c <= 4; ++c) sum += saturated.term(fmt::format("d{}", c)).anova.ss;
    CHECK(sum == doctest::Approx(fit.residual.ss).epsilon(1e-10));
    CHECK(saturated.term("G").anova.ss == doctest::Approx(fit.term("G").anova.ss).epsilon(1e-12));
    // With no residual the Pareto chart falls back to Lenth's method.
    CHECK(standardised_effects(saturated).method == "Lenth's pseudo standard error");
  }
}

TEST_SUITE("steepest") {
  TEST_CASE("effects at rounding noise give no direction") {
    // A 2^2 design whose linear effects are exactly 0 (fitted as -2.2e-16).
    Eigen::MatrixXd x(6, 2);
    x << -1, -1, 1, -1, -1, 1, 1, 1, 0, 0, 0, 0;
    Eigen::VectorXd y(6);
    y << 2, 0, 0, 2, 1, 1.1;
    const std::vector<FactorRange> ranges{{"A", -1, 1}, {"B", -1, 1}};
    const PolynomialModel model = fit_model(ranges, model_terms("linear", factor_names(ranges)), x, y).polynomial();
    SteepestOptions options;
    options.rule = StepRule::sign;
    CHECK_THROWS_WITH_AS(steepest_path(model, options), doctest::Contains("gradient is zero"), InputError);
  }

  TEST_CASE("Table 7's path from the Table 5 fit, and its Eq. 1 relative errors") {
    const Screening s = load_table5();
    const PolynomialModel model = fit_table5(s).polynomial();
    const CsvTable table7 = calibration_test::paper_table("table7_steepest_ascent.csv");
    const std::vector<std::string> moving{"G", "C", "E", "A"};
    SteepestOptions options;
    options.rule = StepRule::sign;
    options.step = 0.5;
    options.runs = static_cast<int>(table7.rows.size());
    for (const auto& m : moving) options.moving.push_back(model.factor_index(m));
    // Start at Table 7's first run; the screened-out factors stay at their centres.
    options.start_coded.assign(model.factor_count(), 0.0);
    for (const auto& m : moving) {
      const std::size_t f = model.factor_index(m);
      options.start_coded[f] = model.factors[f].to_coded(table7.number(0, table7.column(m)));
    }
    const SteepestPath path = steepest_path(model, options);
    REQUIRE(path.points.size() == table7.rows.size());
    for (std::size_t r = 0; r < table7.rows.size(); ++r)
      for (const auto& m : moving) {
        CAPTURE(r);
        CAPTURE(m);
        CHECK_PRINTED(path.points[r].actual[model.factor_index(m)], table7.rows[r][table7.column(m)]);
      }
    // B, D and F held at the mid levels the text states (Sec. 4.5).
    const YAML::Node fixed = scalars()["steepest_ascent_fixed_levels"];
    for (const char* held : {"B", "D", "F"})
      for (const auto& p : path.points) CHECK(p.actual[model.factor_index(held)] == doctest::Approx(fixed[held].as<double>()));
    // Direction: up in G, C, E (positive effects), down in A (negative).
    CHECK(path.step_coded[model.factor_index("G")] > 0);
    CHECK(path.step_coded[model.factor_index("A")] < 0);

    const double measured = scalars()["measured_repose_angle"]["value"].as<double>();
    for (std::size_t r = 0; r < table7.rows.size(); ++r) {
      const double error = relative_error_percent(table7.number(r, table7.column("repose_angle_deg")), measured);
      CAPTURE(r);
      CHECK_PRINTED(std::abs(error), table7.rows[r][table7.column("relative_error_pct_reported")]);
      if (r == 0) {
        CHECK(error < 0);  // signed: the first run is below the measurement
        CHECK_PRINTED(error, "-21.90");
      }
    }
  }

  TEST_CASE("proportional (Box-Wilson) and sign rules on a known first-order model") {
    PolynomialModel m;
    m.factors = {{"A", 0, 2}, {"B", 10, 20}, {"C", -1, 1}};
    m.terms = model_terms("linear", std::vector<std::string>{"A", "B", "C"});
    m.coef_coded = {5.0, 2.0, -1.0, 0.5};
    SteepestOptions o;
    o.step = 1.0;
    o.runs = 3;
    SteepestPath p = steepest_path(m, o);
    CHECK(p.key_factor == 0);
    CHECK(p.step_coded == std::vector<double>{1.0, -0.5, 0.25});
    CHECK(p.points[2].coded == std::vector<double>{2.0, -1.0, 0.5});
    CHECK(p.points[2].actual[1] == doctest::Approx(10.0));
    CHECK(p.points[2].predicted == doctest::Approx(5 + 4 + 1 + 0.25));
    CHECK(p.points[2].outside_box);
    CHECK_FALSE(p.points[0].outside_box);
    o.ascent = false;
    p = steepest_path(m, o);
    CHECK(p.step_coded == std::vector<double>{-1.0, 0.5, -0.25});
    CHECK(p.points[1].predicted < p.points[0].predicted);
    o.ascent = true;
    o.rule = StepRule::sign;
    o.moving = {1, 2};
    p = steepest_path(m, o);
    CHECK(p.step_coded == std::vector<double>{0.0, -1.0, 1.0});
    CHECK(p.key_factor == 1);
    m.coef_coded = {5.0, 0.0, 0.0, 0.0};
    CHECK_THROWS(steepest_path(m, o));
    o.step = -1;
    CHECK_THROWS(steepest_path(m, o));
  }

  TEST_CASE("a step so large that the path overflows is refused, not written as empty cells") {
    PolynomialModel m;
    m.factors = {{"A", 0, 2}, {"B", 10, 20}};
    m.terms = model_terms("linear", std::vector<std::string>{"A", "B"});
    m.coef_coded = {5.0, 2.0, -1.0};  // the key factor's coefficient exceeds 1: step * g alone overflowed
    SteepestOptions o;
    o.runs = 2;
    o.step = 1e308;  // the second run's B, 15 - 2.5e308, overflows
    CHECK_THROWS_WITH_AS(steepest_path(m, o), doctest::Contains("run 2 of the path is not a finite point"), InputError);
    o.step = 1e307;
    const SteepestPath p = steepest_path(m, o);
    CHECK(p.points[0].coded == std::vector<double>{0.0, 0.0});  // the start, whatever the step
    CHECK(p.points[1].coded[0] == 1e307);
  }
}
