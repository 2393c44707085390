// SPDX-License-Identifier: MIT
#pragma once
// Least-squares fit of a polynomial response model and its analysis of variance, computed
// the way Design-Expert reports it: Type III (partial) sums of squares per term on coded
// factors, lack of fit against pure error from replicated points, R^2, adjusted and
// predicted R^2 (PRESS), adequate precision, coefficients in coded and actual units.

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tilth_calibrate/model.hpp"

namespace tilth::calibration {

inline constexpr double not_available = std::numeric_limits<double>::quiet_NaN();

// Factors coded to [-1, 1] from their ranges (Design-Expert's default), or taken in actual
// units, for the Type III sums of squares. The coefficients are reported in both either way.
enum class Coding { coded, actual };

// One row of an ANOVA table; NaN where an entry does not apply (written as null).
struct AnovaLine {
  double ss = not_available;
  double df = not_available;
  double ms = not_available;
  double f = not_available;
  double p = not_available;
};

struct TermEstimate {
  Term term;
  std::string name;
  double coef_coded = not_available;
  double se_coded = not_available;
  double coef_actual = not_available;
  double se_actual = not_available;
  double vif = not_available;  // variance inflation factor (coded), NaN for the intercept
  AnovaLine anova;             // Type III sum of squares; all NaN for the intercept

  double t_value() const { return coef_coded / se_coded; }
};

struct ModelFit {
  std::vector<FactorRange> factors;
  std::string response;
  Coding coding = Coding::coded;
  std::vector<TermEstimate> terms;  // the intercept first

  AnovaLine model;
  AnovaLine residual;
  std::optional<AnovaLine> lack_of_fit;  // only with replicated points
  std::optional<AnovaLine> pure_error;   // only with replicated points
  AnovaLine cor_total;

  double r2 = not_available;
  double adj_r2 = not_available;
  double pred_r2 = not_available;  // NaN when a run has leverage 1
  double press = not_available;
  double adeq_precision = not_available;
  double std_dev = not_available;
  double mean = not_available;
  double cv_percent = not_available;
  std::size_t distinct_points = 0;
  // No degrees of freedom for lack of fit: as many terms as distinct design points, so the
  // model passes through every point and R^2 says nothing about how well it fits.
  bool saturated = false;
  bool hierarchical = true;
  // Coded and actual equations are the same model (true for hierarchical term sets); when
  // false the actual coefficients come from a separate fit in actual units.
  bool actual_equation_exact = true;

  Eigen::MatrixXd actual_points;  // runs x factors
  Eigen::MatrixXd coded_points;
  Eigen::VectorXd observed;
  Eigen::VectorXd fitted;
  Eigen::VectorXd residuals;
  Eigen::VectorXd leverage;
  Eigen::VectorXd studentized_residuals;  // internally studentised; NaN where undefined

  std::vector<std::string> notes;  // plain-language remarks for reports

  std::size_t runs() const { return static_cast<std::size_t>(observed.size()); }
  std::size_t parameters() const { return terms.size(); }
  PolynomialModel polynomial() const;
  const TermEstimate& term(std::string_view name) const;  // throws InputError
};

// Columns = terms evaluated at each row of `points`.
Eigen::MatrixXd model_matrix(const std::vector<Term>& terms, const Eigen::MatrixXd& points);

// Low and high of each factor from the data's min and max (coded -1 and +1). Throws
// InputError for a factor that does not vary.
std::vector<FactorRange> ranges_from_data(const std::vector<std::string>& names, const Eigen::MatrixXd& actual);

// Fits the model by column-pivoted Householder QR (not the normal equations). Throws
// AliasError naming each term that is a linear combination of earlier terms, and InputError
// for inconsistent sizes or non-finite data.
ModelFit fit_model(std::vector<FactorRange> factors, std::vector<Term> terms, const Eigen::MatrixXd& actual,
                   const Eigen::VectorXd& response, std::string response_name = "Y",
                   Coding coding = Coding::coded);

struct ReductionStep {
  std::string term;
  double p = not_available;
};
struct ReducedFit {
  ModelFit fit;
  std::vector<ReductionStep> removed;  // in the order they were removed
  double alpha_out = 0.1;
};
// Design-Expert's backward elimination: repeatedly remove the term with the largest p-value
// above alpha_out among the terms that no remaining term contains (so hierarchy is kept),
// then refit. The intercept stays.
ReducedFit reduce_backward(std::vector<FactorRange> factors, std::vector<Term> terms, const Eigen::MatrixXd& actual,
                           const Eigen::VectorXd& response, std::string response_name = "Y",
                           Coding coding = Coding::coded, double alpha_out = 0.1);

// Upper-tail probability of F(df1, df2); NaN where undefined.
double f_test_p_value(double f, double df1, double df2);
// Student t quantile with df degrees of freedom.
double t_quantile(double probability, double df);

// Standardised effects (t values) for a Pareto chart. With residual degrees of freedom they
// are coef / se against the t limit and the Bonferroni limit; for a saturated two-level
// screening design (no residual df) Lenth's pseudo standard error is used instead.
struct StandardisedEffect {
  std::string term;
  double coef_coded = not_available;
  double t = not_available;
};
struct EffectScreening {
  std::vector<StandardisedEffect> effects;  // sorted by |t|, largest first
  double t_limit = not_available;
  double bonferroni_limit = not_available;
  double df = not_available;
  std::string method;  // "t = coefficient / standard error" or "Lenth's PSE"
};
EffectScreening standardised_effects(const ModelFit& fit, double alpha = 0.05);

// (simulated - measured) / |measured| * 100, signed: positive where the simulation lies above
// (Eq. 1 of the seed paper, whose measured values are positive).
double relative_error_percent(double simulated, double measured);

// A simulated mean against a measured one, in units of the standard error of their
// difference: sqrt(sd_m^2 / n_m + s^2 / n_s), each sd that of one test (one run). With one run
// (or no simulated sd) its scatter is unknown and taken as one physical test's, sd_m.
// NaN when measured_sd is not finite or the standard error is 0.
struct Agreement {
  double z = 0.0;                        // (simulated_mean - measured_mean) / standard error
  double standard_error = 0.0;
  bool simulated_sd_assumed = false;     // one run: its scatter taken as sd_m
};
Agreement agreement(double simulated_mean, double simulated_sd, int simulated_runs, double measured_mean, double measured_sd,
                    int measured_tests);

}  // namespace tilth::calibration
