// SPDX-License-Identifier: MIT
#pragma once
// Plain-text reports for the terminal, laid out like Design-Expert's ANOVA tables.

#include <string>

#include "tilth_calibrate/anova.hpp"
#include "tilth_calibrate/optimize.hpp"
#include "tilth_calibrate/steepest.hpp"

namespace tilth::calibration {

// p-values as Design-Expert prints them: 4 decimals, "< 0.0001" below that.
std::string format_p_value(double p);
std::string format_anova(const ModelFit& fit);
std::string format_coefficients(const ModelFit& fit);
std::string format_steepest_path(const PolynomialModel& model, const SteepestPath& path);
std::string format_optimum(const PolynomialModel& model, const OptimizeResult& result, std::size_t shown_samples = 10);

}  // namespace tilth::calibration
