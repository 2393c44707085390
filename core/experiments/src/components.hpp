// SPDX-License-Identifier: MIT
#pragma once
// 8-connected component labelling of a binary mask (private to the experiments library).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tilth::experiments::detail {

struct ComponentStats {
  std::size_t pixels = 0;
  int row_min = 0;
  int row_max = 0;
  int col_min = 0;
  int col_max = 0;
};

struct Components {
  std::vector<std::int32_t> label;  // per pixel: -1 = background, else index into stats
  std::vector<ComponentStats> stats;
};

// Labels the filled pixels of rows [0, rows) of a width-wide row-major mask. 8-connectivity,
// because two touching grains render as discs that may meet only at a pixel corner.
[[nodiscard]] Components label_components(const std::vector<std::uint8_t>& mask, int width, int rows);

}  // namespace tilth::experiments::detail
