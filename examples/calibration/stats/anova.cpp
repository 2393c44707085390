// SPDX-License-Identifier: MIT
#include "tilth_calibrate/anova.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <map>

#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/quantiles.hpp"

namespace tilth::calibration {
namespace {

// A column counts as aliased when less than this fraction of its norm lies outside the span
// of the earlier columns. The coded columns are O(1), so this is far above rounding noise
// and far below any real design's independent direction.
constexpr double alias_tolerance = 1e-9;

std::string fmt_coef(double c) { return fmt::format("{:.6g}", c); }

// Checks the columns in model order; the first dependent column names the alias.
void check_estimable(const Eigen::MatrixXd& x, const std::vector<std::string>& names) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd basis(n, 0);
  std::vector<Eigen::Index> kept;
  std::vector<std::string> aliased;
  std::string details;
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    // A column of coded entries no larger than rounding noise is zero: a centre coded as
    // -5.6e-16 makes ABC of a Box-Behnken design tiny, not an independent direction.
    const double norm = x.col(j).norm();
    const bool zero = norm <= alias_tolerance * std::sqrt(static_cast<double>(n));
    Eigen::VectorXd v = x.col(j);
    for (int pass = 0; pass < 2; ++pass) v -= basis * (basis.transpose() * v);  // re-orthogonalise
    if (zero || v.norm() <= alias_tolerance * norm) {
      const std::string& name = names[static_cast<std::size_t>(j)];
      aliased.push_back(name);
      std::string combination;
      if (zero) {
        combination = "0 (the column is zero in every run)";
      } else {
        Eigen::MatrixXd earlier(n, static_cast<Eigen::Index>(kept.size()));
        for (std::size_t i = 0; i < kept.size(); ++i) earlier.col(static_cast<Eigen::Index>(i)) = x.col(kept[i]);
        const Eigen::VectorXd c = earlier.colPivHouseholderQr().solve(Eigen::VectorXd(x.col(j)));
        const double scale = c.cwiseAbs().maxCoeff();
        for (Eigen::Index i = 0; i < c.size(); ++i) {
          if (std::abs(c(i)) <= 1e-8 * scale) continue;
          if (!combination.empty()) combination += c(i) < 0 ? " - " : " + ";
          else if (c(i) < 0) combination += "-";
          combination += fmt::format("{}*{}", fmt_coef(std::abs(c(i))), names[static_cast<std::size_t>(kept[static_cast<std::size_t>(i)])]);
        }
      }
      details += fmt::format("\n  {} = {}", name, combination);
      continue;
    }
    basis.conservativeResize(Eigen::NoChange, basis.cols() + 1);
    basis.col(basis.cols() - 1) = v / v.norm();
    kept.push_back(j);
  }
  if (!aliased.empty()) {
    std::string list;
    for (const auto& a : aliased) list += (list.empty() ? "" : ", ") + a;
    throw AliasError(fmt::format("the model cannot be estimated from these {} runs: term{} {} {} aliased with "
                                 "earlier terms (in coded units):{}\nremove {} from the model or add runs",
                                 n, aliased.size() == 1 ? "" : "s", list, aliased.size() == 1 ? "is" : "are",
                                 details, aliased.size() == 1 ? "it" : "them"),
                     aliased);
  }
}

struct LeastSquares {
  Eigen::VectorXd coef;
  Eigen::MatrixXd unscaled_covariance;  // (X'X)^-1
  Eigen::VectorXd leverage;
};

// Column-pivoted QR of X with the columns scaled to unit norm first (the actual-unit columns
// can differ by many orders of magnitude); the scaling is undone in the results.
LeastSquares solve_least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  const Eigen::Index p = x.cols();
  Eigen::VectorXd scale(p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const double norm = x.col(j).norm();
    scale(j) = norm > 0.0 ? norm : 1.0;
  }
  const Eigen::MatrixXd xs = x * scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(xs);
  LeastSquares out;
  out.coef = qr.solve(y).cwiseQuotient(scale);
  const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd r_inverse =
      r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd permuted = r_inverse * r_inverse.transpose();
  const auto& perm = qr.colsPermutation();
  const Eigen::MatrixXd scaled_cov = perm * permuted * perm.transpose();
  out.unscaled_covariance = scale.cwiseInverse().asDiagonal() * scaled_cov * scale.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(x.rows(), p);
  out.leverage = q.rowwise().squaredNorm();
  return out;
}

double binomial(int n, int k) {
  double b = 1.0;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b;
}

// Matrix T with beta_actual = T beta_coded, from expanding each coded monomial
// prod ((X_f - centre_f) / half_f)^e_f. Needs a hierarchical term set.
Eigen::MatrixXd coded_to_actual_transform(const std::vector<Term>& terms, const std::vector<FactorRange>& factors) {
  const auto p = static_cast<Eigen::Index>(terms.size());
  std::map<std::vector<int>, Eigen::Index> index;
  for (Eigen::Index j = 0; j < p; ++j) index[terms[static_cast<std::size_t>(j)].powers] = j;
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(p, p);
  const std::size_t k = factors.size();
  for (Eigen::Index j = 0; j < p; ++j) {
    const Term& term = terms[static_cast<std::size_t>(j)];
    std::vector<int> sub(k, 0);  // exponents of the actual monomial being produced
    for (;;) {
      double c = 1.0;
      for (std::size_t f = 0; f < k; ++f) {
        const int e = term.powers[f];
        const int s = sub[f];
        c *= binomial(e, s) * std::pow(-factors[f].centre(), e - s) / std::pow(factors[f].half_range(), e);
      }
      t(index.at(sub), j) += c;
      std::size_t f = 0;
      while (f < k && sub[f] == term.powers[f]) sub[f++] = 0;
      if (f == k) break;
      ++sub[f];
    }
  }
  return t;
}

AnovaLine make_line(double ss, double df, double error_ms, double error_df) {
  AnovaLine line;
  line.ss = ss;
  line.df = df;
  if (df > 0) line.ms = ss / df;
  if (df > 0 && error_df > 0 && error_ms > 0) {
    line.f = line.ms / error_ms;
    line.p = f_test_p_value(line.f, df, error_df);
  }
  return line;
}

std::string run_list(const std::vector<std::size_t>& runs) {
  std::string out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (i == 8) {
      out += fmt::format(" and {} more", runs.size() - 8);
      break;
    }
    out += (i ? ", " : "") + std::to_string(runs[i]);
  }
  return out;
}

}  // namespace

double f_test_p_value(double f, double df1, double df2) {
  if (!(df1 > 0) || !(df2 > 0) || !std::isfinite(f) || f < 0) return not_available;
  const boost::math::fisher_f_distribution<double> dist(df1, df2);
  return boost::math::cdf(boost::math::complement(dist, f));
}

double t_quantile(double probability, double df) {
  if (!(df > 0) || !(probability > 0) || !(probability < 1)) return not_available;
  const boost::math::students_t_distribution<double> dist(df);
  return boost::math::quantile(dist, probability);
}

double relative_error_percent(double simulated, double measured) {
  if (measured == 0.0) throw InputError("the measured value is 0: a relative error is undefined");
  // Over |measured|: the sign says whether the simulation lies above, for a negative value too.
  return (simulated - measured) / std::abs(measured) * 100.0;
}

Agreement agreement(double simulated_mean, double simulated_sd, int simulated_runs, double measured_mean, double measured_sd,
                    int measured_tests) {
  Agreement a;
  a.simulated_sd_assumed = simulated_runs < 2 || !std::isfinite(simulated_sd);
  const double run_sd = a.simulated_sd_assumed ? measured_sd : simulated_sd;
  const double runs = a.simulated_sd_assumed ? 1.0 : static_cast<double>(simulated_runs);
  a.standard_error = std::sqrt(measured_sd * measured_sd / static_cast<double>(std::max(measured_tests, 1)) + run_sd * run_sd / runs);
  a.z = std::isfinite(a.standard_error) && a.standard_error > 0.0 ? (simulated_mean - measured_mean) / a.standard_error : std::nan("");
  return a;
}

Eigen::MatrixXd model_matrix(const std::vector<Term>& terms, const Eigen::MatrixXd& points) {
  Eigen::MatrixXd x(points.rows(), static_cast<Eigen::Index>(terms.size()));
  std::vector<double> row(static_cast<std::size_t>(points.cols()));
  for (Eigen::Index r = 0; r < points.rows(); ++r) {
    for (Eigen::Index f = 0; f < points.cols(); ++f) row[static_cast<std::size_t>(f)] = points(r, f);
    for (std::size_t t = 0; t < terms.size(); ++t) x(r, static_cast<Eigen::Index>(t)) = evaluate(terms[t], row);
  }
  return x;
}

std::vector<FactorRange> ranges_from_data(const std::vector<std::string>& names, const Eigen::MatrixXd& actual) {
  std::vector<FactorRange> ranges;
  for (std::size_t f = 0; f < names.size(); ++f) {
    const auto col = actual.col(static_cast<Eigen::Index>(f));
    const double lo = col.minCoeff();
    const double hi = col.maxCoeff();
    if (!(lo < hi))
      throw InputError(fmt::format("factor '{}' has the same value ({}) in every run: it cannot be coded or "
                                   "estimated; leave it out of --factors or give --low/--high",
                                   names[f], lo));
    ranges.push_back(FactorRange{names[f], lo, hi});
  }
  return ranges;
}

PolynomialModel ModelFit::polynomial() const {
  PolynomialModel m;
  m.factors = factors;
  for (const auto& t : terms) {
    m.terms.push_back(t.term);
    m.coef_coded.push_back(t.coef_coded);
  }
  m.response = response;
  if (observed.size() > 0) {
    m.response_min = observed.minCoeff();
    m.response_max = observed.maxCoeff();
  }
  return m;
}

const TermEstimate& ModelFit::term(std::string_view name) const {
  for (const auto& t : terms)
    if (t.name == name) return t;
  std::string list;
  for (const auto& t : terms) list += (list.empty() ? "" : ", ") + t.name;
  throw InputError(fmt::format("the model has no term '{}' (terms: {})", name, list));
}

ModelFit fit_model(std::vector<FactorRange> factors, std::vector<Term> terms, const Eigen::MatrixXd& actual,
                   const Eigen::VectorXd& y, std::string response_name, Coding coding) {
  validate_factors(factors);
  const std::size_t k = factors.size();
  if (static_cast<std::size_t>(actual.cols()) != k)
    throw InputError(fmt::format("the data have {} factor columns but {} factors were named", actual.cols(), k));
  if (actual.rows() != y.size())
    throw InputError(fmt::format("{} runs of factor levels but {} responses", actual.rows(), y.size()));
  if (!actual.allFinite() || !y.allFinite()) throw InputError("the data contain non-finite values");
  if (terms.empty() || !terms.front().is_intercept())
    throw InputError("the model must start with the intercept");
  for (const auto& t : terms)
    if (t.powers.size() != k) throw InputError("a model term does not match the number of factors");

  const auto n = static_cast<Eigen::Index>(y.size());
  const auto p = static_cast<Eigen::Index>(terms.size());
  const std::vector<std::string> names = factor_names(factors);

  ModelFit fit;
  fit.factors = factors;
  fit.response = std::move(response_name);
  fit.coding = coding;
  fit.actual_points = actual;
  fit.coded_points = Eigen::MatrixXd(n, static_cast<Eigen::Index>(k));
  for (std::size_t f = 0; f < k; ++f)
    for (Eigen::Index r = 0; r < n; ++r)
      fit.coded_points(r, static_cast<Eigen::Index>(f)) = factors[f].to_coded(actual(r, static_cast<Eigen::Index>(f)));
  fit.observed = y;

  std::vector<std::string> term_names;
  for (const auto& t : terms) term_names.push_back(term_name(t, names));
  const Eigen::MatrixXd x_coded = model_matrix(terms, fit.coded_points);
  check_estimable(x_coded, term_names);  // also catches more terms than runs

  const LeastSquares coded = solve_least_squares(x_coded, y);
  fit.fitted = x_coded * coded.coef;
  fit.residuals = y - fit.fitted;
  fit.leverage = coded.leverage;

  const double mean = y.mean();
  const double ss_total = (y.array() - mean).square().sum();
  const double ss_residual = fit.residuals.squaredNorm();
  if (!std::isfinite(ss_total) || !std::isfinite(ss_residual))
    throw InputError(fmt::format("the sums of squares of {} overflow (largest |value| {}): rescale the response", fit.response,
                                 y.cwiseAbs().maxCoeff()));
  // A constant response (to rounding) has every sum of squares 0: each F would be 0/0 of noise.
  const double largest = y.cwiseAbs().maxCoeff();
  const double rounding = 64.0 * std::numeric_limits<double>::epsilon() * largest;
  if (ss_total <= static_cast<double>(n) * rounding * rounding)
    throw InputError(fmt::format("{} is the same in every run ({}): there is no variation for a model to explain", fit.response,
                                 format_number(mean)));
  const double df_residual = static_cast<double>(n - p);
  const double ms_residual = df_residual > 0 ? ss_residual / df_residual : not_available;
  fit.mean = mean;
  fit.cor_total = AnovaLine{ss_total, static_cast<double>(n - 1), not_available, not_available, not_available};
  fit.residual = make_line(ss_residual, df_residual, not_available, 0);
  fit.model = make_line(std::max(ss_total - ss_residual, 0.0), static_cast<double>(p - 1), ms_residual, df_residual);

  // Type III: each term's extra sum of squares given all the others, beta_j^2 / [(X'X)^-1]_jj.
  // A hierarchical model's actual coefficients and covariance come from the coded fit by an
  // exact linear map; a least-squares fit in actual units would lose digits where a factor's
  // offset is large against its range (1e6 +- 5).
  fit.hierarchical = is_hierarchical(terms);
  LeastSquares actual_fit;
  if (!fit.hierarchical) actual_fit = solve_least_squares(model_matrix(terms, actual), y);
  fit.actual_equation_exact = fit.hierarchical;
  Eigen::VectorXd coef_actual;
  Eigen::MatrixXd cov_actual;
  if (fit.hierarchical) {
    const Eigen::MatrixXd t = coded_to_actual_transform(terms, factors);
    coef_actual = t * coded.coef;
    cov_actual = t * coded.unscaled_covariance * t.transpose();
  } else {
    coef_actual = actual_fit.coef;
    cov_actual = actual_fit.unscaled_covariance;
    fit.notes.push_back(
        "the term set is not hierarchical, so the coded and actual equations are different models; the actual "
        "coefficients come from a separate fit in actual units");
  }

  for (Eigen::Index j = 0; j < p; ++j) {
    TermEstimate e;
    e.term = terms[static_cast<std::size_t>(j)];
    e.name = term_names[static_cast<std::size_t>(j)];
    e.coef_coded = coded.coef(j);
    e.coef_actual = coef_actual(j);
    if (df_residual > 0) {
      e.se_coded = std::sqrt(ms_residual * coded.unscaled_covariance(j, j));
      e.se_actual = std::sqrt(ms_residual * cov_actual(j, j));
    }
    if (j > 0) {
      const bool in_actual = coding == Coding::actual;
      const double b = in_actual ? coef_actual(j) : coded.coef(j);
      const double variance = in_actual ? cov_actual(j, j) : coded.unscaled_covariance(j, j);
      e.anova = make_line(b * b / variance, 1.0, ms_residual, df_residual);
      const double centred = (x_coded.col(j).array() - x_coded.col(j).mean()).square().sum();
      e.vif = coded.unscaled_covariance(j, j) * centred;
    }
    fit.terms.push_back(std::move(e));
  }

  // Pure error from runs at identical settings (compared in coded units to 1e-9).
  std::map<std::vector<long long>, std::vector<Eigen::Index>> groups;
  for (Eigen::Index r = 0; r < n; ++r) {
    std::vector<long long> key;
    for (Eigen::Index f = 0; f < fit.coded_points.cols(); ++f) key.push_back(std::llround(fit.coded_points(r, f) * 1e9));
    groups[key].push_back(r);
  }
  fit.distinct_points = groups.size();
  double ss_pure = 0.0;
  double df_pure = 0.0;
  for (const auto& [key, rows] : groups) {
    if (rows.size() < 2) continue;
    double m = 0.0;
    for (Eigen::Index r : rows) m += y(r);
    m /= static_cast<double>(rows.size());
    for (Eigen::Index r : rows) ss_pure += (y(r) - m) * (y(r) - m);
    df_pure += static_cast<double>(rows.size() - 1);
  }
  const double df_lack = static_cast<double>(groups.size()) - static_cast<double>(p);
  fit.saturated = df_lack <= 0;
  if (df_pure > 0) {
    fit.pure_error = make_line(ss_pure, df_pure, not_available, 0);
    // From the point means, not as residual - pure error: no cancellation of two near sums.
    double ss_lack = 0.0;
    for (const auto& [key, rows] : groups) {
      double observed = 0.0, fitted = 0.0;
      for (Eigen::Index r : rows) observed += y(r), fitted += fit.fitted(r);
      const double count = static_cast<double>(rows.size());
      ss_lack += count * (observed / count - fitted / count) * (observed / count - fitted / count);
    }
    fit.lack_of_fit = make_line(ss_lack, df_lack, fit.pure_error->ms, df_pure);
    if (df_lack <= 0) fit.lack_of_fit->ms = not_available;
  }

  // With the intercept in every model, R^2 >= 0, and the intercept alone explains nothing: a
  // +-2e-16 there is rounding.
  fit.r2 = ss_total > 0 ? (p == 1 ? 0.0 : std::max(0.0, 1.0 - ss_residual / ss_total)) : not_available;
  if (df_residual > 0 && ss_total > 0) fit.adj_r2 = 1.0 - ms_residual / (ss_total / static_cast<double>(n - 1));

  std::vector<std::size_t> full_leverage;
  for (Eigen::Index r = 0; r < n; ++r)
    if (fit.leverage(r) > 1.0 - 1e-9) full_leverage.push_back(static_cast<std::size_t>(r + 1));
  if (full_leverage.empty()) {
    fit.press = (fit.residuals.array() / (1.0 - fit.leverage.array())).square().sum();
    if (ss_total > 0) fit.pred_r2 = 1.0 - fit.press / ss_total;
  } else {
    fit.notes.push_back(fmt::format("predicted R^2 is undefined: run{} {} {} leverage 1 (the model passes through "
                                    "{} whatever its response), so PRESS cannot be formed",
                                    full_leverage.size() == 1 ? "" : "s", run_list(full_leverage),
                                    full_leverage.size() == 1 ? "has" : "have",
                                    full_leverage.size() == 1 ? "it" : "them"));
  }

  fit.studentized_residuals = Eigen::VectorXd::Constant(n, not_available);
  if (df_residual > 0) {
    fit.std_dev = std::sqrt(ms_residual);
    fit.cv_percent = mean != 0.0 ? 100.0 * fit.std_dev / std::abs(mean) : not_available;
    // Signal to noise: range of predictions over their average standard error, sqrt(p s^2 / n).
    const double mean_prediction_se = std::sqrt(static_cast<double>(p) * ms_residual / static_cast<double>(n));
    if (mean_prediction_se > 0) fit.adeq_precision = (fit.fitted.maxCoeff() - fit.fitted.minCoeff()) / mean_prediction_se;
    for (Eigen::Index r = 0; r < n; ++r)
      if (fit.leverage(r) < 1.0 - 1e-9 && ms_residual > 0)
        fit.studentized_residuals(r) = fit.residuals(r) / std::sqrt(ms_residual * (1.0 - fit.leverage(r)));
  } else {
    fit.notes.push_back("no residual degrees of freedom: no F tests, standard errors or adjusted R^2");
  }
  if (fit.saturated) {
    fit.notes.push_back(fmt::format(
        "the model is saturated: {} terms for {} distinct design points leave no degrees of freedom for lack of fit, "
        "so the model reproduces every distinct point and R^2 = {:.6g} {}; it is no evidence that the model fits or "
        "predicts",
        p, groups.size(), fit.r2,
        df_pure > 0 ? "only measures the replicate (pure error) scatter" : "holds by construction (the fit passes through every run)"));
  }
  if (!fit.pure_error)
    fit.notes.push_back("no replicated points: pure error and lack of fit cannot be separated");
  return fit;
}

ReducedFit reduce_backward(std::vector<FactorRange> factors, std::vector<Term> terms, const Eigen::MatrixXd& actual,
                           const Eigen::VectorXd& response, std::string response_name, Coding coding,
                           double alpha_out) {
  if (!(alpha_out > 0 && alpha_out < 1)) throw InputError(fmt::format("alpha out must be in (0, 1), not {}", alpha_out));
  ReducedFit out;
  out.alpha_out = alpha_out;
  for (;;) {
    ModelFit fit = fit_model(factors, terms, actual, response, response_name, coding);
    if (!(fit.residual.df > 0)) {
      fit.notes.push_back("backward reduction stopped: no residual degrees of freedom to test terms");
      out.fit = std::move(fit);
      return out;
    }
    // Candidates: terms that no other remaining term contains.
    std::size_t worst = 0;
    double worst_p = -1.0;
    for (std::size_t j = 1; j < terms.size(); ++j) {
      const bool contained = std::any_of(terms.begin(), terms.end(), [&](const Term& other) { return divides(terms[j], other); });
      if (contained) continue;
      const double pj = fit.terms[j].anova.p;
      if (std::isfinite(pj) && pj > worst_p) {
        worst_p = pj;
        worst = j;
      }
    }
    if (worst == 0 || !(worst_p > alpha_out)) {
      if (!out.removed.empty()) {
        std::string list;
        for (const auto& s : out.removed) list += (list.empty() ? "" : ", ") + s.term;
        fit.notes.push_back(fmt::format("backward reduction (alpha out {}) removed: {}", alpha_out, list));
      }
      out.fit = std::move(fit);
      return out;
    }
    out.removed.push_back(ReductionStep{fit.terms[worst].name, worst_p});
    terms.erase(terms.begin() + static_cast<std::ptrdiff_t>(worst));
  }
}

EffectScreening standardised_effects(const ModelFit& fit, double alpha) {
  EffectScreening s;
  for (std::size_t j = 1; j < fit.terms.size(); ++j)
    s.effects.push_back(StandardisedEffect{fit.terms[j].name, fit.terms[j].coef_coded, not_available});
  const auto m = static_cast<double>(s.effects.size());
  if (s.effects.empty()) return s;
  if (fit.residual.df > 0 && fit.residual.ss > 0) {
    s.method = "t = coefficient / standard error";
    s.df = fit.residual.df;
    for (std::size_t j = 0; j < s.effects.size(); ++j) s.effects[j].t = fit.terms[j + 1].t_value();
  } else {
    // Lenth (1989): a robust error estimate from the small effects of a saturated design.
    s.method = "Lenth's pseudo standard error";
    std::vector<double> a;
    for (const auto& e : s.effects) a.push_back(std::abs(e.coef_coded));
    const double s0 = 1.5 * median(a);
    std::vector<double> small;
    for (double v : a)
      if (v < 2.5 * s0) small.push_back(v);
    const double pse = small.empty() ? not_available : 1.5 * median(small);
    s.df = m / 3.0;
    for (auto& e : s.effects) e.t = pse > 0 ? e.coef_coded / pse : not_available;
  }
  s.t_limit = t_quantile(1.0 - alpha / 2.0, s.df);
  s.bonferroni_limit = t_quantile(1.0 - alpha / (2.0 * m), s.df);
  std::stable_sort(s.effects.begin(), s.effects.end(), [](const StandardisedEffect& x, const StandardisedEffect& y) {
    const double ax = std::isfinite(x.t) ? std::abs(x.t) : -1.0;
    const double ay = std::isfinite(y.t) ? std::abs(y.t) : -1.0;
    return ax > ay;
  });
  return s;
}

}  // namespace tilth::calibration
