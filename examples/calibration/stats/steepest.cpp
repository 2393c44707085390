// SPDX-License-Identifier: MIT
#include "tilth_calibrate/steepest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "tilth_calibrate/errors.hpp"

namespace tilth::calibration {

SteepestPath steepest_path(const PolynomialModel& model, const SteepestOptions& options) {
  const std::size_t k = model.factor_count();
  if (!(options.step > 0) || !std::isfinite(options.step))
    throw InputError(fmt::format("the step must be a positive number of coded units, not {}", options.step));
  if (options.runs < 2 || options.runs > 1000)
    throw InputError(fmt::format("a path needs 2 to 1000 runs, not {}", options.runs));
  std::vector<double> start = options.start_coded.empty() ? std::vector<double>(k, 0.0) : options.start_coded;
  if (start.size() != k) throw InputError("the start point does not have one value per factor");
  std::vector<bool> moves(k, options.moving.empty());
  for (std::size_t f : options.moving) {
    if (f >= k) throw InputError("a moving factor index is out of range");
    moves[f] = true;
  }

  SteepestPath path;
  path.first_order = model.is_first_order();
  path.gradient_coded = model.gradient_coded(start);
  const double sense = options.ascent ? 1.0 : -1.0;
  // A component at the rounding noise of the coefficients (-2.2e-16 of a fit whose effects are
  // exactly 0) is no direction: it is zero.
  double coefficient_scale = 0.0;
  for (const double c : model.coef_coded) coefficient_scale = std::max(coefficient_scale, std::abs(c));
  for (double& g : path.gradient_coded)
    if (std::abs(g) <= 1e-12 * coefficient_scale) g = 0.0;

  double key_size = 0.0;
  for (std::size_t f = 0; f < k; ++f)
    if (moves[f] && std::abs(path.gradient_coded[f]) > key_size) {
      key_size = std::abs(path.gradient_coded[f]);
      path.key_factor = f;
    }
  if (!(key_size > 0))
    throw InputError("the model's gradient is zero for every moving factor: there is no direction to follow");

  path.step_coded.assign(k, 0.0);
  for (std::size_t f = 0; f < k; ++f) {
    if (!moves[f]) continue;
    const double g = path.gradient_coded[f];
    if (options.rule == StepRule::proportional)
      path.step_coded[f] = sense * options.step * (g / key_size);  // |g / key_size| <= 1: no overflow before the division
    else
      path.step_coded[f] = g == 0.0 ? 0.0 : sense * options.step * (g > 0 ? 1.0 : -1.0);
  }
  path.rule = options.rule == StepRule::proportional
                  ? fmt::format("steepest {}: {} moves {} coded units per run, the others in proportion to their "
                                "coefficients",
                                options.ascent ? "ascent" : "descent", model.factors[path.key_factor].name, options.step)
                  : fmt::format("steepest {} by signs: each moving factor moves {} coded units per run in the "
                                "direction of its coefficient",
                                options.ascent ? "ascent" : "descent", options.step);

  for (int r = 0; r < options.runs; ++r) {
    PathPoint point;
    point.run = r + 1;
    point.coded.resize(k);
    for (std::size_t f = 0; f < k; ++f) {
      point.coded[f] = start[f] + r * path.step_coded[f];
      if (std::abs(point.coded[f]) > 1.0 + 1e-12) point.outside_box = true;
    }
    point.actual = model.to_actual(point.coded);
    point.predicted = model.predict_coded(point.coded);
    const auto finite = [](const std::vector<double>& v) { return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }); };
    if (!finite(point.coded) || !finite(point.actual) || !std::isfinite(point.predicted))
      throw InputError(fmt::format("the step {} is too large: run {} of the path is not a finite point (its factors or the model's "
                                   "prediction overflow)",
                                   options.step, point.run));
    path.points.push_back(std::move(point));
  }
  return path;
}

}  // namespace tilth::calibration
