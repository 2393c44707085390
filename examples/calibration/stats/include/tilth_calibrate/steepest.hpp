// SPDX-License-Identifier: MIT
#pragma once
// Path of steepest ascent (or descent) from a first-order fit, in coded steps.

#include <cstddef>
#include <string>
#include <vector>

#include "tilth_calibrate/model.hpp"

namespace tilth::calibration {

enum class StepRule {
  // The classical rule (Box & Wilson): the factor with the largest |coefficient| moves `step`
  // coded units per run, the others in proportion to their coefficients.
  proportional,
  // Every moving factor moves `step` coded units per run in the direction of its coefficient's
  // sign (the seed paper's Table 7 moves its four factors so).
  sign,
};

struct SteepestOptions {
  double step = 1.0;                  // coded units per run for the key factor
  int runs = 5;                       // path points including the start
  bool ascent = true;                 // false: descent
  StepRule rule = StepRule::proportional;
  std::vector<std::size_t> moving;    // factor indices that move; empty = all
  std::vector<double> start_coded;    // empty = the design centre
};

struct PathPoint {
  int run = 0;  // 1-based
  std::vector<double> coded;
  std::vector<double> actual;
  double predicted = 0.0;  // the model's value (an extrapolation outside the box)
  bool outside_box = false;
};

struct SteepestPath {
  std::vector<double> gradient_coded;   // at the start
  std::vector<double> step_coded;       // the move per run, per factor
  std::size_t key_factor = 0;
  std::string rule;                     // in words
  bool first_order = true;              // false: the model has higher terms; the path follows its gradient at the start
  std::vector<PathPoint> points;
};

// Throws InputError for a zero gradient, a bad step or mismatched sizes.
SteepestPath steepest_path(const PolynomialModel& model, const SteepestOptions& options);

}  // namespace tilth::calibration
