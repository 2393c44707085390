// SPDX-License-Identifier: MIT
#include "tilth_calibrate/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tilth::calibration {
namespace {

std::string num(double v, int significant = 6) {
  if (!std::isfinite(v)) return "";
  return fmt::format("{:.{}g}", v, significant);
}

std::string line(std::string_view source, const AnovaLine& a, bool test = true) {
  std::string verdict;
  if (test && std::isfinite(a.p)) verdict = a.p < 0.01 ? "**" : a.p < 0.05 ? "*" : "";
  return fmt::format("{:<14}{:>14}{:>5}{:>14}{:>12}{:>10} {}\n", source, num(a.ss), std::isfinite(a.df) ? num(a.df) : "",
                     num(a.ms), num(a.f, 5), test ? format_p_value(a.p) : "", verdict);
}

std::string point_text(const PolynomialModel& model, const std::vector<double>& actual) {
  std::string out;
  for (std::size_t f = 0; f < model.factor_count(); ++f)
    out += fmt::format("{}{}={:.4g}", f ? ", " : "", model.factors[f].name, actual[f]);
  return out;
}

}  // namespace

std::string format_p_value(double p) {
  if (!std::isfinite(p)) return "";
  if (p < 0.0001) return "< 0.0001";
  return fmt::format("{:.4f}", p);
}

std::string format_anova(const ModelFit& fit) {
  std::string out = fmt::format("ANOVA for {} ({} runs, {} term{}, Type III sums of squares on {} factors)\n",
                                fit.response, fit.runs(), fit.parameters(), fit.parameters() == 1 ? "" : "s",
                                fit.coding == Coding::coded ? "coded" : "actual-unit");
  out += fmt::format("{:<14}{:>14}{:>5}{:>14}{:>12}{:>10}\n", "Source", "Sum of sq.", "df", "Mean square", "F value", "p-value");
  out += line("Model", fit.model);
  for (std::size_t j = 1; j < fit.terms.size(); ++j) out += line("  " + fit.terms[j].name, fit.terms[j].anova);
  out += line("Residual", fit.residual, false);
  if (fit.lack_of_fit) out += line("  Lack of fit", *fit.lack_of_fit);
  if (fit.pure_error) out += line("  Pure error", *fit.pure_error, false);
  out += line("Cor total", fit.cor_total, false);
  out += "(* p < 0.05, ** p < 0.01)\n\n";
  out += fmt::format("Std. dev. {}   Mean {}   C.V. % {}\n", num(fit.std_dev, 4), num(fit.mean, 6), num(fit.cv_percent, 4));
  out += fmt::format("R^2 {}   Adjusted R^2 {}   Predicted R^2 {}   Adeq precision {}\n", num(fit.r2, 6),
                     std::isfinite(fit.adj_r2) ? num(fit.adj_r2, 6) : "n/a",
                     std::isfinite(fit.pred_r2) ? num(fit.pred_r2, 6) : "n/a",
                     std::isfinite(fit.adeq_precision) ? num(fit.adeq_precision, 5) : "n/a");
  if (fit.saturated) out += "SATURATED: no degrees of freedom for lack of fit; read R^2 with that in mind.\n";
  for (const auto& n : fit.notes) out += "note: " + n + "\n";
  return out;
}

std::string format_coefficients(const ModelFit& fit) {
  std::string out = "Coefficients\n";
  out += fmt::format("{:<12}{:>16}{:>14}{:>18}{:>14}{:>9}\n", "Term", "coded", "std. error", "actual", "std. error", "VIF");
  for (const auto& t : fit.terms)
    out += fmt::format("{:<12}{:>16}{:>14}{:>18}{:>14}{:>9}\n", t.name, num(t.coef_coded, 8), num(t.se_coded, 4),
                       num(t.coef_actual, 8), num(t.se_actual, 4), num(t.vif, 4));
  if (!fit.actual_equation_exact) out += "(the actual-unit equation is a separate fit: the term set is not hierarchical)\n";
  return out;
}

std::string format_steepest_path(const PolynomialModel& model, const SteepestPath& path) {
  std::string out = path.rule + "\n";
  if (!path.first_order)
    out += "note: the model is not first order; the path follows its gradient at the start point\n";
  out += fmt::format("{:>4}", "run");
  for (const auto& f : model.factors) out += fmt::format("{:>12}", f.name);
  out += fmt::format("{:>14}\n", "predicted");
  for (const auto& p : path.points) {
    out += fmt::format("{:>4}", p.run);
    for (double a : p.actual) out += fmt::format("{:>12}", num(a, 6));
    out += fmt::format("{:>14}{}\n", num(p.predicted, 6), p.outside_box ? "  (outside the fitted box: extrapolated)" : "");
  }
  return out;
}

std::string format_optimum(const PolynomialModel& model, const OptimizeResult& r, std::size_t shown) {
  std::string out = fmt::format("target {} = {}; over the box the model spans [{:.6g}, {:.6g}]\n", model.response, r.target,
                                r.box_min, r.box_max);
  const double off = r.reference.predicted - r.target;
  out += fmt::format("at the reference ({}): {} = {:.4f}, {} the target by {:.4f}{}\n", point_text(model, r.reference.actual),
                     model.response, r.reference.predicted, off < 0 ? "below" : "above", std::abs(off),
                     std::abs(off) <= 1e-6 * std::max(1.0, std::abs(r.target)) ? " (on the target surface)"
                                                                                  : " (not on the target surface)");
  if (!r.attainable) {
    out += "the target cannot be reached inside the box\n";
  } else {
    const int dimension = r.solution_set_dimension;
    if (!r.target_at_range_end)
      out += fmt::format("the target is reached on a {}-dimensional {} inside the box; any point of it is an equally good optimum "
                         "(desirability 1)\n",
                         dimension, dimension == static_cast<int>(model.factor_count()) ? "region (the whole box)" : "surface");
    else
      out += fmt::format("the target is the model's {} over the box, reached on a set of dimension {}{} {}\n",
                         r.target >= 0.5 * (r.box_min + r.box_max) ? "maximum" : "minimum", dimension,
                         dimension == 0 ? " (a point)" : " (the rank of the sampled points' spread)",
                         r.extreme_on_boundary ? "on the box's boundary: settings beyond the box may reach it too, so widen the levels to know"
                                               : "inside the box (a stationary point of the model)");
  }
  if (!r.samples_note.empty()) {
    out += "note: " + r.samples_note + "\n";
  }
  out += fmt::format("choice: {}: {} = {:.6g}, desirability {:.4f}, {:.4f} coded units from the reference\n",
                     point_text(model, r.choice.actual), model.response, r.choice.predicted, r.choice.desirability,
                     r.choice.distance_to_reference);
  out += "rule: " + r.rule + "\n";
  if (!r.samples.empty()) {
    out += fmt::format("{} points of the solution set (nearest to the reference first):\n", r.samples.size());
    for (std::size_t i = 0; i < std::min(shown, r.samples.size()); ++i)
      out += fmt::format("  {}  -> {:.6g}\n", point_text(model, r.samples[i].actual), r.samples[i].predicted);
    if (r.samples.size() > shown) out += fmt::format("  ... {} more in the JSON file\n", r.samples.size() - shown);
  }
  return out;
}

}  // namespace tilth::calibration
