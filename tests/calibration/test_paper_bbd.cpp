// SPDX-License-Identifier: MIT
// The seed paper's response-surface stage: Eq. 12 and Table 9 from Table 8 (Box-Behnken,
// 29 runs, C mid level 0.035), the full quadratic on the same data, and Eq. 12 at the
// published optimum against the target 36.03.

#include <doctest/doctest.h>
#include <yaml-cpp/yaml.h>

#include "test_support.hpp"
#include "tilth_calibrate/anova.hpp"
#include "tilth_calibrate/optimize.hpp"

using namespace tilth::calibration;

namespace {

const std::vector<std::string> factors{"G", "C", "E", "A"};

// The reduced quartic: the term list of the published Eq. 12, in its order.
std::vector<Term> equation12_terms() {
  const CsvTable eq12 = calibration_test::paper_table("equation12_coefficients_published.csv");
  std::string spec = "terms:";
  for (std::size_t r = 0; r < eq12.rows.size(); ++r) {
    const std::string& t = eq12.rows[r][eq12.column("term")];
    if (t == "1") continue;
    spec += (spec.size() > 6 ? "," : "") + t;
  }
  return model_terms(spec, factors);
}

ModelFit fit_table8(const std::vector<Term>& terms, const char* c_column = "C") {
  const CsvTable table8 = calibration_test::paper_table("table8_box_behnken.csv");
  const Eigen::MatrixXd actual = calibration_test::columns(table8, {"G", c_column, "E", "A"});
  const Eigen::VectorXd y = calibration_test::column(table8, "Y_deg");
  return fit_model(ranges_from_data(factors, actual), terms, actual, y, "Y_deg");
}

YAML::Node scalars() { return YAML::LoadFile(calibration_test::paper_data("scalars.yaml").string()); }

}  // namespace

TEST_SUITE("paper_bbd") {
  TEST_CASE("Eq. 12: the 25 actual-unit coefficients to their printed decimals") {
    const ModelFit fit = fit_table8(equation12_terms());
    const CsvTable eq12 = calibration_test::paper_table("equation12_coefficients_published.csv");
    REQUIRE(fit.terms.size() == 25);
    REQUIRE(eq12.rows.size() == 25);
    std::string equation;
    for (std::size_t r = 0; r < eq12.rows.size(); ++r) {
      const std::string& name = eq12.rows[r][eq12.column("term")];
      const TermEstimate& t = fit.term(name == "1" ? "Intercept" : name);
      CAPTURE(name);
      CHECK_PRINTED(t.coef_actual, eq12.rows[r][eq12.column("coefficient")]);
      equation += fmt::format(" {:+.2f}{}", t.coef_actual, name == "1" ? "" : " " + name);
    }
    MESSAGE("Eq. 12: Y =" << equation);
    CHECK(fit.actual_equation_exact);
    // The coded factors of the data are the -1/0/+1 levels of Table 8.
    const CsvTable table8 = calibration_test::paper_table("table8_box_behnken.csv");
    const Eigen::MatrixXd coded = calibration_test::columns(table8, {"x_G", "x_C", "x_E", "x_A"});
    CHECK((fit.coded_points - coded).cwiseAbs().maxCoeff() < 1e-12);
  }

  TEST_CASE("with the printed C mid level 0.04 Eq. 12 does not reproduce") {
    const ModelFit fit = fit_table8(equation12_terms(), "C_printed");
    const CsvTable eq12 = calibration_test::paper_table("equation12_coefficients_published.csv");
    int mismatches = 0;
    for (std::size_t r = 0; r < eq12.rows.size(); ++r) {
      const std::string& name = eq12.rows[r][eq12.column("term")];
      if (!calibration_test::matches_printed(fit.term(name == "1" ? "Intercept" : name).coef_actual,
                                             eq12.rows[r][eq12.column("coefficient")]))
        ++mismatches;
    }
    CHECK(mismatches > 10);
  }

  TEST_CASE("Table 9: Type III on coded factors against pure error, to the printed digits") {
    const ModelFit fit = fit_table8(equation12_terms());
    const CsvTable table9 = calibration_test::paper_table("table9_bbd_anova_published.csv");
    int rows_checked = 0;
    for (std::size_t r = 0; r < table9.rows.size(); ++r) {
      const auto& row = table9.rows[r];
      const std::string term = row[table9.column("term")];
      CAPTURE(term);
      AnovaLine line;
      if (term == "Model") line = fit.model;
      else if (term == "Pure error") line = *fit.pure_error;
      else if (term == "Cor total") line = fit.cor_total;
      else line = fit.term(term).anova;
      CHECK_PRINTED(line.ss, row[table9.column("sum_of_squares")]);
      CHECK_PRINTED(line.df, row[table9.column("df")]);
      if (!row[table9.column("mean_square")].empty()) CHECK_PRINTED(line.ms, row[table9.column("mean_square")]);
      if (!row[table9.column("f_value")].empty()) CHECK_PRINTED(line.f, row[table9.column("f_value")]);
      if (!row[table9.column("p_value")].empty()) CHECK_PRINTED(line.p, row[table9.column("p_value")]);
      ++rows_checked;
    }
    CHECK(rows_checked == 27);
    // The residual is all pure error: lack of fit has no degrees of freedom.
    CHECK(fit.residual.df == fit.pure_error->df);
    CHECK(fit.residual.ss == doctest::Approx(fit.pure_error->ss).epsilon(1e-9));
    CHECK(fit.lack_of_fit->df == 0);
    CHECK(fit.saturated);
    CHECK(std::isnan(fit.pred_r2));  // the 24 edge runs have leverage 1
    CHECK(std::isnan(fit.lack_of_fit->f));
    // The summary line of Table 9 (R^2 and adjusted R^2 printed as 1).
    const YAML::Node s = scalars();
    CHECK_PRINTED(fit.r2, s["table9_r_squared_reported"]["value"].as<std::string>());
    CHECK_PRINTED(fit.adj_r2, s["table9_adj_r_squared_reported"]["value"].as<std::string>());
    CHECK_PRINTED(fit.adeq_precision, s["table9_adequate_precision_reported"]["value"].as<std::string>());
    CHECK(fit.runs() == s["bbd_runs"]["value"].as<std::size_t>());
    MESSAGE("Table 9: Model F " << fit.model.f << ", G F " << fit.term("G").anova.f << ", pure error MS "
                                << fit.pure_error->ms << ", R^2 " << fit.r2 << " (saturated), adeq precision "
                                << fit.adeq_precision);
  }

  TEST_CASE("the full quadratic on Table 8: R^2, adjusted and predicted R^2, lack of fit") {
    const ModelFit fit = fit_table8(model_terms("quadratic", factors));
    REQUIRE(fit.terms.size() == 15);
    CHECK(fit.residual.df == 14);
    REQUIRE(fit.lack_of_fit.has_value());
    CHECK(fit.lack_of_fit->df == 10);
    CHECK(fit.pure_error->df == 4);
    CHECK(fit.lack_of_fit->ss + fit.pure_error->ss == doctest::Approx(fit.residual.ss).epsilon(1e-10));
    CHECK_FALSE(fit.saturated);
    CHECK(std::isfinite(fit.pred_r2));
    CHECK(fit.r2 > fit.adj_r2);
    CHECK(fit.adj_r2 > fit.pred_r2);
    // The quartic terms matter: the quadratic leaves a lack of fit far beyond the replicate scatter.
    CHECK(fit.lack_of_fit->p < 0.0001);
    const ModelFit quartic = fit_table8(equation12_terms());
    CHECK(fit.residual.ss > 100.0 * quartic.residual.ss);
    MESSAGE("full quadratic on Table 8: R^2 " << fit.r2 << ", adjusted " << fit.adj_r2 << ", predicted " << fit.pred_r2
                                              << ", lack of fit F " << fit.lack_of_fit->f << " (10, 4 df), p "
                                              << fit.lack_of_fit->p << ", adeq precision " << fit.adeq_precision);
  }

  TEST_CASE("Eq. 12 at the published optimum gives about 35.93, not the target 36.03") {
    const ModelFit fit = fit_table8(equation12_terms());
    const PolynomialModel model = fit.polynomial();
    const YAML::Node s = scalars();
    const double target = s["optimization_target_repose_angle"]["value"].as<double>();
    const YAML::Node optimum = s["published_optimum"];
    std::vector<double> published;
    for (const auto& f : factors) published.push_back(optimum[f].as<double>());
    const double at_optimum = model.predict_actual(published);
    MESSAGE("Eq. 12 at the published optimum: " << fmt::format("{:.4f}", at_optimum) << " (target " << target << ")");
    CHECK(at_optimum == doctest::Approx(35.93).epsilon(0.0002));
    CHECK(std::abs(at_optimum - target) > 0.05);
    // The equation as printed (rounded coefficients) says the same.
    const CsvTable eq12 = calibration_test::paper_table("equation12_coefficients_published.csv");
    double printed = 0.0;
    for (std::size_t r = 0; r < eq12.rows.size(); ++r) {
      const std::string& name = eq12.rows[r][eq12.column("term")];
      printed += eq12.number(r, eq12.column("coefficient")) * evaluate(parse_term(name, factors), published);
    }
    CHECK(printed == doctest::Approx(at_optimum).epsilon(1e-3));

    // The box of Eq. 13 is the design's box.
    const YAML::Node box = s["optimization_box"];
    for (std::size_t f = 0; f < factors.size(); ++f) {
      CHECK(model.factors[f].low == doctest::Approx(box[factors[f]][0].as<double>()));
      CHECK(model.factors[f].high == doctest::Approx(box[factors[f]][1].as<double>()));
    }

    OptimizeOptions options;
    options.target = target;
    options.reference_coded = model.to_coded(published);
    options.samples = 12;
    const OptimizeResult result = optimize_to_target(model, options);
    CHECK(result.attainable);
    CHECK(result.reference.predicted == doctest::Approx(at_optimum));
    CHECK(result.choice.predicted == doctest::Approx(target).epsilon(1e-8));
    CHECK(result.choice.desirability == doctest::Approx(1.0));
    CHECK(result.samples.size() == 12);
    for (const auto& p : result.samples) {
      CHECK(p.predicted == doctest::Approx(target).epsilon(1e-8));
      for (double c : p.coded) CHECK(std::abs(c) <= 1.0 + 1e-12);
      // The rule: nothing found on the surface is nearer the reference than the choice.
      CHECK(p.distance_to_reference >= result.choice.distance_to_reference - 1e-7);
    }
    // The samples are spread: they are not all near one point.
    double widest = 0.0;
    for (const auto& a : result.samples)
      for (const auto& b : result.samples)
        widest = std::max(widest, (Eigen::Map<const Eigen::VectorXd>(a.coded.data(), 4) - Eigen::Map<const Eigen::VectorXd>(b.coded.data(), 4)).norm());
    CHECK(widest > 1.0);
    MESSAGE("nearest point on the 36.03 surface to the published optimum: "
            << fmt::format("G={:.4f} C={:.5f} E={:.4f} A={:.4f}", result.choice.actual[0], result.choice.actual[1],
                           result.choice.actual[2], result.choice.actual[3])
            << fmt::format(" ({:.4f} coded units away)", result.choice.distance_to_reference));
    // Deterministic.
    const OptimizeResult again = optimize_to_target(model, options);
    CHECK(again.choice.coded == result.choice.coded);
    CHECK(again.samples.size() == result.samples.size());
  }
}
