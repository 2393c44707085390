// SPDX-License-Identifier: MIT
#pragma once
// Settings that make the model hit a target response inside the coded box [-1, 1]^k.
//
// Design-Expert maximises a desirability d(y) that is 1 at the target. When the target is
// reachable the whole level set {x : y(x) = target} has d = 1: a (k-1)-dimensional surface
// (3-D for the seed paper's four factors), and any single "optimum" is arbitrary. So this
// reports a sample spread over that set and one deterministic choice with its rule: the
// point of the set nearest (in coded units) to a reference point, by default the centre.
// The searches use NLopt (SLSQP with the target as an equality constraint).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tilth_calibrate/model.hpp"

namespace tilth::calibration {

// Design-Expert's two-sided desirability for a target: ((y - lower) / (target - lower))^s
// below the target, ((upper - y) / (upper - target))^t above it, 0 outside [lower, upper].
struct TargetDesirability {
  double target = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  double weight_below = 1.0;
  double weight_above = 1.0;
  double operator()(double y) const;
};

struct OptimizeOptions {
  double target = 0.0;
  std::vector<double> reference_coded;  // empty = the design centre
  int samples = 20;                     // points of the solution set to report
  std::uint64_t seed = 1;               // where the sample's starting points come from
  std::optional<double> lower;          // desirability limits; default the observed response range,
  std::optional<double> upper;          // widened to include the target
  double tolerance = 1e-8;              // |y - target| accepted as on the surface
};

struct SolutionPoint {
  std::vector<double> coded;
  std::vector<double> actual;
  double predicted = 0.0;
  double desirability = 0.0;
  double distance_to_reference = 0.0;  // Euclidean, coded units
};

struct OptimizeResult {
  double target = 0.0;
  bool attainable = false;     // the box contains points on the target surface
  double box_min = 0.0;        // the model's range over the box
  double box_max = 0.0;
  SolutionPoint box_min_point;
  SolutionPoint box_max_point;
  SolutionPoint reference;     // the reference point itself, with the model's value there
  SolutionPoint choice;        // the deterministic choice
  std::string rule;            // how the choice was made, in words
  std::vector<SolutionPoint> samples;  // spread over the solution set, sorted by distance to the reference
  std::string samples_note;            // why there are fewer samples than asked for; empty when not
  // Of {x in box : y(x) = target}: k - 1 when the target is strictly inside the model's range
  // over the box, k for a model without a factor term, and at an end of the range (the target
  // is the model's extreme) the rank of a sample's spread (0 for a single point); 0 when the
  // target is not attainable.
  int solution_set_dimension = 0;
  bool target_at_range_end = false;  // the target is the model's minimum or maximum over the box
  bool extreme_on_boundary = false;  // with target_at_range_end: reached on the box's boundary, not only inside
  TargetDesirability desirability;
};

OptimizeResult optimize_to_target(const PolynomialModel& model, const OptimizeOptions& options);

}  // namespace tilth::calibration
