// SPDX-License-Identifier: MIT
#pragma once
// The model file written by `tilth-calibrate anova --json` and read by `optimize` and
// `steepest`: the ANOVA results plus everything needed to evaluate the model again (factor
// names, low/high levels, term exponents and coded coefficients).

#include <string_view>

#include "tilth_calibrate/anova.hpp"
#include "tilth_calibrate/json.hpp"

namespace tilth::calibration {

json::Value anova_line_to_json(const AnovaLine& line);
json::Value model_fit_to_json(const ModelFit& fit);
json::Value reduced_fit_to_json(const ReducedFit& reduced);
// Reads the evaluation part back. `source` names the file in error messages.
PolynomialModel polynomial_from_json(const json::Value& document, std::string_view source);

}  // namespace tilth::calibration
