// SPDX-License-Identifier: MIT
#include "tilth_calibrate/optimize.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/errors.hpp"

namespace tilth::calibration {
namespace {

struct SearchData {
  const PolynomialModel* model = nullptr;
  std::vector<double> anchor;  // the point whose nearest surface point is wanted
  double target = 0.0;
  double sense = 1.0;          // +1 minimise the model, -1 maximise it
};

double squared_distance(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  const auto* d = static_cast<const SearchData*>(data);
  double s = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double diff = x[i] - d->anchor[i];
    s += diff * diff;
    if (!grad.empty()) grad[i] = 2.0 * diff;
  }
  return s;
}

double on_target(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  const auto* d = static_cast<const SearchData*>(data);
  if (!grad.empty()) grad = d->model->gradient_coded(x);
  return d->model->predict_coded(x) - d->target;
}

double model_value(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  const auto* d = static_cast<const SearchData*>(data);
  if (!grad.empty()) {
    grad = d->model->gradient_coded(x);
    for (double& g : grad) g *= d->sense;
  }
  return d->sense * d->model->predict_coded(x);
}

void clamp_to_box(std::vector<double>& x) {
  for (double& v : x) v = std::clamp(v, -1.0, 1.0);
}

// NLopt reports "roundoff limited" and similar endings by exceptions although the point it
// leaves in x is often good; the callers check the point themselves.
void run_nlopt(nlopt::opt& opt, std::vector<double>& x) {
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
  }
  clamp_to_box(x);
}

nlopt::opt make_optimizer(std::size_t k) {
  nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(k));
  opt.set_lower_bounds(std::vector<double>(k, -1.0));
  opt.set_upper_bounds(std::vector<double>(k, 1.0));
  opt.set_xtol_abs(1e-12);
  opt.set_ftol_abs(1e-15);
  opt.set_maxeval(2000);
  return opt;
}

std::vector<std::vector<double>> start_points(std::size_t k, int count, std::uint64_t seed) {
  std::vector<std::vector<double>> starts;
  if (count <= 0) return starts;
  if (count == 1) return {std::vector<double>(k, 0.0)};
  const Design lhs = latin_hypercube(static_cast<int>(k), count, seed, 8);
  for (Eigen::Index r = 0; r < lhs.runs(); ++r) {
    std::vector<double> s(k);
    for (std::size_t f = 0; f < k; ++f) s[f] = lhs.coded(r, static_cast<Eigen::Index>(f));
    starts.push_back(std::move(s));
  }
  return starts;
}

double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

}  // namespace

double TargetDesirability::operator()(double y) const {
  if (!std::isfinite(y) || y < lower || y > upper) return 0.0;
  if (y <= target) return target > lower ? std::pow((y - lower) / (target - lower), weight_below) : (y == target ? 1.0 : 0.0);
  return upper > target ? std::pow((upper - y) / (upper - target), weight_above) : 0.0;
}

OptimizeResult optimize_to_target(const PolynomialModel& model, const OptimizeOptions& options) {
  const std::size_t k = model.factor_count();
  if (k == 0 || model.terms.size() != model.coef_coded.size()) throw InputError("the model is empty or inconsistent");
  if (!std::isfinite(options.target)) throw InputError("the target must be a finite number");
  if (options.samples < 0 || options.samples > 10000) throw InputError("the number of samples must be 0 to 10000");
  const std::vector<double> reference =
      options.reference_coded.empty() ? std::vector<double>(k, 0.0) : options.reference_coded;
  if (reference.size() != k) throw InputError("the reference point needs one value per factor");

  OptimizeResult result;
  result.target = options.target;
  const double tol = options.tolerance * std::max(1.0, std::abs(options.target));
  result.desirability.target = options.target;
  result.desirability.lower = options.lower.value_or(std::min(model.response_min, options.target));
  result.desirability.upper = options.upper.value_or(std::max(model.response_max, options.target));
  if (result.desirability.lower > options.target || result.desirability.upper < options.target)
    throw InputError(fmt::format("the desirability limits [{}, {}] do not contain the target {}",
                                 result.desirability.lower, result.desirability.upper, options.target));

  auto make_point = [&](std::vector<double> coded) {
    SolutionPoint p;
    p.predicted = model.predict_coded(coded);
    // On the target to the solver's tolerance is on the target: a limit set at the target
    // would otherwise score a point a hair beyond it 0.
    p.desirability = result.desirability(std::abs(p.predicted - options.target) <= tol ? options.target : p.predicted);
    p.distance_to_reference = distance(coded, reference);
    p.actual = model.to_actual(coded);
    p.coded = std::move(coded);
    return p;
  };
  result.reference = make_point(reference);

  // The box in coded units: a reference outside it (given so) is still the anchor, but no
  // search starts there, and no point outside the box is a solution.
  auto into_box = [](std::vector<double> x) {
    for (double& v : x) v = std::clamp(v, -1.0, 1.0);
    return x;
  };
  auto in_box = [](const std::vector<double>& x) { return std::all_of(x.begin(), x.end(), [](double v) { return std::abs(v) <= 1.0 + 1e-9; }); };

  // The model's range over the box, by local searches from the centre, the corners (few
  // factors) and a seeded Latin hypercube.
  std::vector<std::vector<double>> range_starts{std::vector<double>(k, 0.0), into_box(reference)};
  if (k <= 6) {
    const Design corners = full_factorial(static_cast<int>(k), 2, 0);
    for (Eigen::Index r = 0; r < corners.runs(); ++r) {
      std::vector<double> c(k);
      for (std::size_t f = 0; f < k; ++f) c[f] = corners.coded(r, static_cast<Eigen::Index>(f));
      range_starts.push_back(std::move(c));
    }
  }
  for (auto& s : start_points(k, 16, options.seed ^ 0x5eedULL)) range_starts.push_back(std::move(s));
  // Factors no term holds do not move the prediction: a search leaves them wherever its start
  // was, so every point found is given the reference's values for them (in the box).
  std::vector<bool> in_model(k, false);
  for (const Term& t : model.terms)
    for (std::size_t f = 0; f < k; ++f) in_model[f] = in_model[f] || t.powers[f] != 0;
  const std::vector<double> reference_in_box = into_box(reference);
  auto free_factors_at_reference = [&](std::vector<double> x) {
    for (std::size_t f = 0; f < k; ++f)
      if (!in_model[f]) x[f] = reference_in_box[f];
    return x;
  };
  for (double sense : {1.0, -1.0}) {
    SearchData data{&model, {}, 0.0, sense};
    double best = std::numeric_limits<double>::infinity();
    std::vector<double> best_x;
    for (const auto& s : range_starts) {
      nlopt::opt opt = make_optimizer(k);
      opt.set_min_objective(model_value, &data);
      std::vector<double> x = s;
      run_nlopt(opt, x);
      const double v = sense * model.predict_coded(x);
      if (v < best) {
        best = v;
        best_x = free_factors_at_reference(x);
      }
    }
    if (sense > 0) {
      result.box_min_point = make_point(best_x);
      result.box_min = result.box_min_point.predicted;
    } else {
      result.box_max_point = make_point(best_x);
      result.box_max = result.box_max_point.predicted;
    }
  }

  // A model reduced to its intercept predicts one value everywhere: no point is calibrated.
  const bool no_factor_term = std::all_of(model.terms.begin(), model.terms.end(), [](const Term& t) { return t.is_intercept(); });
  const std::string flat = no_factor_term ? fmt::format("the model has no factor term (the intercept alone), so every point predicts "
                                                        "{:.6g} and none is a calibration; ",
                                                        model.coef_coded.front())
                                          : "";
  result.attainable = result.box_min <= options.target + tol && result.box_max >= options.target - tol;
  if (!result.attainable) {
    result.choice = options.target < result.box_min ? result.box_min_point : result.box_max_point;
    result.rule = flat + fmt::format(
        "the target {} is outside the model's range over the box [{:.6g}, {:.6g}]; the choice is the point of the "
        "box where the model comes closest to it",
        options.target, result.box_min, result.box_max);
    return result;
  }

  // A point on the surface near `from` (in the box): bisection along the segment to whichever
  // extreme lies on the other side of the target (the surface crosses it there), so every search
  // starts feasible.
  auto crossing_from = [&](const std::vector<double>& from) {
    const double g0 = model.predict_coded(from) - options.target;
    if (std::abs(g0) <= tol) return from;
    const std::vector<double>& other = g0 > 0 ? result.box_min_point.coded : result.box_max_point.coded;
    double lo = 0.0, hi = 1.0;
    std::vector<double> x(k);
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      for (std::size_t f = 0; f < k; ++f) x[f] = from[f] + mid * (other[f] - from[f]);
      const double g = model.predict_coded(x) - options.target;
      if (std::abs(g) <= 0.01 * tol) break;
      ((g > 0) == (g0 > 0) ? lo : hi) = mid;
    }
    return x;
  };
  // Nearest point of the surface to `anchor` from one starting point; nullopt if the search
  // does not end on the surface.
  auto project = [&](const std::vector<double>& anchor, const std::vector<double>& start) -> std::optional<std::vector<double>> {
    SearchData data{&model, anchor, options.target, 1.0};
    nlopt::opt opt = make_optimizer(k);
    opt.set_min_objective(squared_distance, &data);
    opt.add_equality_constraint(on_target, &data, 0.1 * tol);
    std::vector<double> x = start;
    run_nlopt(opt, x);
    if (in_box(x) && std::abs(model.predict_coded(x) - options.target) <= tol) return x;
    const std::vector<double> fallback = crossing_from(start);  // still on the surface, if not nearest
    if (in_box(fallback) && std::abs(model.predict_coded(fallback) - options.target) <= tol) return fallback;
    return std::nullopt;
  };

  // The choice: the nearest surface point to the reference, best of several deterministic starts.
  std::vector<std::vector<double>> starts{into_box(reference), crossing_from(into_box(reference))};
  for (auto& s : start_points(k, 24, options.seed ^ 0xc401ceULL)) starts.push_back(crossing_from(s));
  std::optional<SolutionPoint> choice;
  for (const auto& s : starts) {
    if (auto x = project(reference, s)) {
      SolutionPoint p = make_point(*x);
      if (!choice || p.distance_to_reference < choice->distance_to_reference - 1e-12) choice = std::move(p);
    }
  }
  if (!choice) throw InputError("the optimiser found no point on the target surface although the box spans the target");
  result.choice = std::move(*choice);
  result.rule = flat + fmt::format(
      "nearest point (Euclidean distance in coded units) of the solution set {{x in box : {}(x) = {}}} to the "
      "reference point",
      model.response, options.target);

  // A sample: seeded, spread starting points, each moved to its nearest surface point; the
  // starts that reach no point and those that reach one already held are counted.
  struct Sample {
    std::vector<SolutionPoint> points;
    int unreached = 0, repeated = 0;
  };
  auto sample = [&](int wanted) {
    Sample drawn;
    const auto seeds = start_points(k, std::max(wanted, 2), options.seed);
    for (std::size_t i = 0; i < seeds.size() && static_cast<int>(drawn.points.size()) < wanted; ++i) {
      const auto x = project(seeds[i], crossing_from(seeds[i]));
      if (!x) {
        ++drawn.unreached;
        continue;
      }
      const bool duplicate = std::any_of(drawn.points.begin(), drawn.points.end(),
                                         [&](const SolutionPoint& s) { return distance(s.coded, *x) < 1e-6; });
      if (duplicate) ++drawn.repeated;
      else drawn.points.push_back(make_point(*x));
    }
    return drawn;
  };
  if (options.samples > 0) {
    const Sample drawn = sample(options.samples);
    result.samples = drawn.points;
    std::sort(result.samples.begin(), result.samples.end(), [](const SolutionPoint& a, const SolutionPoint& b) {
      return a.distance_to_reference < b.distance_to_reference;
    });
    if (static_cast<int>(result.samples.size()) < options.samples)
      result.samples_note = fmt::format("{} of the {} points asked for: of the other starts {} reached a point already in the sample "
                                        "(within 1e-6 coded units) and {} no point of the set, so the set is small or parts of it "
                                        "are hard to reach",
                                        result.samples.size(), options.samples, drawn.repeated, drawn.unreached);
  }

  // The set's dimension: k - 1 where the target lies strictly inside the model's range (a level
  // set crossing the box); at the range's end the target is the model's extreme over the box,
  // reached at a point, on an edge or on a face: there it is the rank of a sample's spread (one
  // of at least 4k points drawn for it, whatever --samples asked for).
  const auto k_dims = static_cast<int>(k);
  if (no_factor_term) {
    result.solution_set_dimension = k_dims;  // the whole box predicts the target
  } else if (result.box_min < options.target - tol && result.box_max > options.target + tol) {
    result.solution_set_dimension = k_dims - 1;
  } else {
    result.target_at_range_end = true;
    // The sample drawn above serves when it asked for enough points (the draw is deterministic).
    std::vector<SolutionPoint> probe = options.samples >= 4 * k_dims ? result.samples : sample(4 * k_dims).points;
    probe.push_back(result.choice);
    Eigen::MatrixXd spread(static_cast<Eigen::Index>(probe.size()), static_cast<Eigen::Index>(k));
    for (std::size_t i = 0; i < probe.size(); ++i)
      for (std::size_t f = 0; f < k; ++f)
        spread(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(f)) = probe[i].coded[f] - result.choice.coded[f];
    // Directions the points spread along by more than 1e-4 coded units (they sit on the set to
    // the solver's tolerance, so a corner's "spread" is far smaller).
    const Eigen::VectorXd extent = spread.jacobiSvd().singularValues();
    result.solution_set_dimension = std::min(static_cast<int>((extent.array() > 1e-4).count()), k_dims - 1);
    // A quadratic's extreme may be a stationary point inside the box rather than on its boundary.
    result.extreme_on_boundary = std::any_of(probe.begin(), probe.end(), [](const SolutionPoint& point) {
      return std::any_of(point.coded.begin(), point.coded.end(), [](double x) { return std::abs(x) >= 1.0 - 1e-6; });
    });
  }
  return result;
}

}  // namespace tilth::calibration
