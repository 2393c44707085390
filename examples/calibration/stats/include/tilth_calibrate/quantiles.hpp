// SPDX-License-Identifier: MIT
// Sample quantiles, for the statistics that summarise runs, bootstrap replicates and suites.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tilth::calibration {

// The q-quantile (0 <= q <= 1) of the finite values, interpolated linearly between order
// statistics (R's type 7); NaN when none is finite.
[[nodiscard]] inline double percentile(std::vector<double> values, double q) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }), values.end());
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(position));
  const auto hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (position - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

// The median of the finite values (the mean of the middle two for an even count).
[[nodiscard]] inline double median(std::vector<double> values) { return percentile(std::move(values), 0.5); }

}  // namespace tilth::calibration
