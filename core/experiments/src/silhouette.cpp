// SPDX-License-Identifier: MIT
// Rendering a simulated pile to a binary silhouette, and choosing the pile among the filled
// pixels of any silhouette (rendered or thresholded from a photo).
#include "tilth/experiments/silhouette.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "components.hpp"
#include "tilth/error.hpp"

namespace tilth::experiments {

namespace detail {

Components label_components(const std::vector<std::uint8_t>& mask, int width, int rows) {
  Components out;
  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(rows);
  out.label.assign(n, -1);
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < n; ++start) {
    if (mask[start] == 0 || out.label[start] >= 0) {
      continue;
    }
    const auto id = static_cast<std::int32_t>(out.stats.size());
    ComponentStats s;
    s.row_min = s.row_max = static_cast<int>(start / static_cast<std::size_t>(width));
    s.col_min = s.col_max = static_cast<int>(start % static_cast<std::size_t>(width));
    out.label[start] = id;
    stack.assign(1, start);
    // Depth-first flood fill with an explicit stack: a recursive fill would overflow the call
    // stack on a large pile.
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      const int row = static_cast<int>(p / static_cast<std::size_t>(width));
      const int col = static_cast<int>(p % static_cast<std::size_t>(width));
      ++s.pixels;
      s.row_min = std::min(s.row_min, row);
      s.row_max = std::max(s.row_max, row);
      s.col_min = std::min(s.col_min, col);
      s.col_max = std::max(s.col_max, col);
      for (int dr = -1; dr <= 1; ++dr) {
        const int r = row + dr;
        if (r < 0 || r >= rows) {
          continue;
        }
        for (int dc = -1; dc <= 1; ++dc) {
          const int c = col + dc;
          if (c < 0 || c >= width || (dr == 0 && dc == 0)) {
            continue;
          }
          const std::size_t q = static_cast<std::size_t>(r) * static_cast<std::size_t>(width) + static_cast<std::size_t>(c);
          if (mask[q] != 0 && out.label[q] < 0) {
            out.label[q] = id;
            stack.push_back(q);
          }
        }
      }
    }
    out.stats.push_back(s);
  }
  return out;
}

}  // namespace detail

std::size_t Silhouette::filled_count() const {
  return static_cast<std::size_t>(std::count_if(mask.begin(), mask.end(), [](std::uint8_t m) { return m != 0; }));
}

Silhouette render_pile_silhouette(std::span<const Vec3> centres, std::span<const double> radii,
                                  const SilhouetteView& view) {
  if (centres.empty()) {
    throw Error("pile silhouette: there are no particles to render (empty pile)");
  }
  if (centres.size() != radii.size()) {
    throw Error(fmt::format("pile silhouette: {} centres but {} radii", centres.size(), radii.size()));
  }
  if (!view.axis.allFinite() || !std::isfinite(view.base_height) || !std::isfinite(view.view_azimuth_deg) ||
      !std::isfinite(view.pixel_size) || view.pixel_size < 0.0) {
    throw Error(fmt::format("pile silhouette: the view is not finite (axis ({}, {}) m, base {} m, azimuth {} deg, "
                            "pixel {} m)",
                            view.axis.x(), view.axis.y(), view.base_height, view.view_azimuth_deg, view.pixel_size));
  }
  double r_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < centres.size(); ++i) {
    if (!centres[i].allFinite() || !std::isfinite(radii[i]) || radii[i] <= 0.0) {
      throw Error(fmt::format("pile silhouette: particle {} has centre ({}, {}, {}) m and radius {} m; need finite "
                              "values and a positive radius",
                              i, centres[i].x(), centres[i].y(), centres[i].z(), radii[i]));
    }
    r_min = std::min(r_min, radii[i]);
  }
  const double pixel = view.pixel_size > 0.0 ? view.pixel_size : r_min / 4.0;
  if (pixel > r_min / 4.0 * (1.0 + 1e-9)) {
    throw Error(fmt::format("pile silhouette: pixel size {} m is coarser than a quarter of the smallest radius "
                            "({} m / 4 = {} m)",
                            pixel, r_min, r_min / 4.0));
  }

  // Orthographic projection onto the image plane: u to the right of the image, v up.
  const double phi = view.view_azimuth_deg * std::numbers::pi / 180.0;
  const double ux = std::cos(phi);
  const double uy = std::sin(phi);
  std::vector<double> u(centres.size());
  double u_lo = std::numeric_limits<double>::infinity();
  double u_hi = -u_lo;
  double v_hi = 0.0;
  std::size_t above = 0;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    u[i] = (centres[i].x() - view.axis.x()) * ux + (centres[i].y() - view.axis.y()) * uy;
    const double v = centres[i].z() - view.base_height;
    if (v + radii[i] <= 0.0) {
      continue;  // wholly below the base: not part of what a camera above the plate sees
    }
    ++above;
    u_lo = std::min(u_lo, u[i] - radii[i]);
    u_hi = std::max(u_hi, u[i] + radii[i]);
    v_hi = std::max(v_hi, v + radii[i]);
  }
  if (above == 0) {
    throw Error(fmt::format("pile silhouette: all {} particles lie below the base height z = {} m",
                            centres.size(), view.base_height));
  }

  constexpr int margin = 2;  // empty pixels around the pile, so that its outline never touches the image edge
  const double width_d = std::ceil((u_hi - u_lo) / pixel) + 2.0 * margin;
  const double height_d = std::ceil(v_hi / pixel) + margin;
  constexpr double max_pixels = 1.0e8;  // 100 MB of mask
  if (width_d * height_d > max_pixels || width_d > std::numeric_limits<int>::max() / 4 ||
      height_d > std::numeric_limits<int>::max() / 4) {
    throw Error(fmt::format("pile silhouette: the particles span {:.4g} m x {:.4g} m, {:.0f} x {:.0f} pixels of "
                            "{:.3g} m (over {:.0f} million); is a particle far from the pile?",
                            u_hi - u_lo, v_hi, width_d, height_d, pixel, max_pixels / 1e6));
  }
  Silhouette s;
  s.width = static_cast<int>(width_d);
  s.height = static_cast<int>(height_d);
  s.metres_per_pixel = pixel;
  s.base_row = s.height;
  const double u_origin = u_lo - margin * pixel;  // u of the left edge of column 0
  s.axis_column = -u_origin / pixel;
  s.mask.assign(static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height), 0);

  for (std::size_t i = 0; i < centres.size(); ++i) {
    const double v = centres[i].z() - view.base_height;
    const double r = radii[i];
    if (v + r <= 0.0) {
      continue;
    }
    // Rows whose centre height (height - row - 0.5) * pixel lies within [v - r, v + r].
    const double row_top = s.height - 0.5 - (v + r) / pixel;
    const double row_bottom = s.height - 0.5 - (v - r) / pixel;
    const int first_row = std::max(0, static_cast<int>(std::ceil(row_top)));
    const int last_row = std::min(s.height - 1, static_cast<int>(std::floor(row_bottom)));
    const double uc = (u[i] - u_origin) / pixel;  // disc centre, in pixel-edge units
    const double rp = r / pixel;
    for (int row = first_row; row <= last_row; ++row) {
      const double dv = (s.height - 0.5 - row) - v / pixel;
      const double w2 = rp * rp - dv * dv;
      if (w2 < 0.0) {
        continue;
      }
      const double w = std::sqrt(w2);
      // Columns whose centre col + 0.5 lies within [uc - w, uc + w].
      const int c0 = std::max(0, static_cast<int>(std::ceil(uc - w - 0.5)));
      const int c1 = std::min(s.width - 1, static_cast<int>(std::floor(uc + w - 0.5)));
      if (c1 >= c0) {
        std::memset(s.mask.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(s.width) +
                        static_cast<std::size_t>(c0),
                    1, static_cast<std::size_t>(c1 - c0 + 1));
      }
    }
  }
  return s;
}

Silhouette select_pile_component(const Silhouette& silhouette, int base_contact_rows) {
  const auto& s = silhouette;
  if (s.width <= 0 || s.height <= 0 ||
      s.mask.size() != static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height)) {
    throw Error(fmt::format("pile silhouette: malformed, {} x {} pixels with {} mask bytes", s.width, s.height,
                            s.mask.size()));
  }
  if (s.base_row < 1 || s.base_row > s.height) {
    throw Error(fmt::format("pile silhouette: base row {} is outside 1..{} (the image height)", s.base_row, s.height));
  }
  if (base_contact_rows < 1) {
    throw Error(fmt::format("pile silhouette: base contact rows must be at least 1, not {}", base_contact_rows));
  }
  const auto comps = detail::label_components(s.mask, s.width, s.base_row);
  if (comps.stats.empty()) {
    throw Error(fmt::format("pile silhouette: no pile pixel above the base line (row {} of a {} x {} image)",
                            s.base_row, s.width, s.height));
  }
  const int contact_row = s.base_row - base_contact_rows;
  std::int32_t best = -1;
  for (std::size_t k = 0; k < comps.stats.size(); ++k) {
    if (comps.stats[k].row_max >= contact_row &&
        (best < 0 || comps.stats[k].pixels > comps.stats[static_cast<std::size_t>(best)].pixels)) {
      best = static_cast<std::int32_t>(k);
    }
  }
  if (best < 0) {
    int lowest = 0;
    for (const auto& st : comps.stats) {
      lowest = std::max(lowest, st.row_max);
    }
    throw Error(fmt::format("pile silhouette: nothing stands on the base: the lowest pile pixel is in row {}, {} "
                            "rows above the base line (row {}); contact within {} rows is required",
                            lowest, s.base_row - 1 - lowest, s.base_row, base_contact_rows));
  }
  Silhouette out = s;
  std::fill(out.mask.begin(), out.mask.end(), std::uint8_t{0});
  const auto n = comps.label.size();
  for (std::size_t p = 0; p < n; ++p) {
    if (comps.label[p] == best) {
      out.mask[p] = 1;
    }
  }
  return out;
}

Image silhouette_image(const Silhouette& silhouette) {
  const auto& s = silhouette;
  if (s.width <= 0 || s.height <= 0 ||
      s.mask.size() != static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height)) {
    throw Error(fmt::format("pile silhouette: malformed, {} x {} pixels with {} mask bytes", s.width, s.height,
                            s.mask.size()));
  }
  Image image(s.width, s.height, 1, 255);
  for (std::size_t p = 0; p < s.mask.size(); ++p) {
    if (s.mask[p] != 0) {
      image.pixels[p] = 0;
    }
  }
  return image;
}

void save_silhouette_png(const Silhouette& silhouette, const std::filesystem::path& file) {
  write_png(silhouette_image(silhouette), file);
}

}  // namespace tilth::experiments
