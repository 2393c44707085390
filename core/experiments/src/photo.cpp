// SPDX-License-Identifier: MIT
// Photo of a real pile -> binary silhouette with scale, base line and axis -> the shared
// silhouette path of pile_measurement.cpp.
#include "tilth/experiments/photo.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "components.hpp"
#include "tilth/error.hpp"
#include "util.hpp"

namespace tilth::experiments {

namespace {

// Box mean of radius r (a (2r+1)^2 window, clamped at the edges), separable.
Image box_mean(const Image& grey, int r) {
  const int w = grey.width;
  const int h = grey.height;
  std::vector<double> tmp(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  const auto at = [w](int col, int row) {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(col);
  };
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      double sum = 0.0;
      for (int k = -r; k <= r; ++k) {
        sum += grey.pixels[at(std::clamp(col + k, 0, w - 1), row)];
      }
      tmp[at(col, row)] = sum / (2 * r + 1);
    }
  }
  Image out(w, h, 1);
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      double sum = 0.0;
      for (int k = -r; k <= r; ++k) {
        sum += tmp[at(col, std::clamp(row + k, 0, h - 1))];
      }
      out.pixels[at(col, row)] = static_cast<std::uint8_t>(std::lround(sum / (2 * r + 1)));
    }
  }
  return out;
}

}  // namespace

int otsu_threshold(const Image& grey) {
  if (grey.channels != 1 || grey.empty()) {
    throw Error(fmt::format("Otsu threshold: need a non-empty grey image, not {} x {} with {} channels", grey.width,
                            grey.height, grey.channels));
  }
  std::array<double, 256> hist{};
  for (const std::uint8_t v : grey.pixels) {
    hist[v] += 1.0;
  }
  const auto levels = std::count_if(hist.begin(), hist.end(), [](double n) { return n > 0.0; });
  if (levels < 2) {
    const auto level = std::distance(hist.begin(), std::find_if(hist.begin(), hist.end(), [](double n) { return n > 0.0; }));
    throw Error(fmt::format("every pixel has grey level {}: there is no pile to tell from the background", level));
  }
  const double total = static_cast<double>(grey.pixels.size());
  double sum_all = 0.0;
  for (std::size_t t = 0; t < hist.size(); ++t) {
    sum_all += static_cast<double>(t) * hist[t];
  }
  double w0 = 0.0;
  double sum0 = 0.0;
  double best = -1.0;
  int first_best = 0;
  int last_best = 0;
  for (int t = 0; t < 255; ++t) {
    w0 += hist[static_cast<std::size_t>(t)];
    sum0 += t * hist[static_cast<std::size_t>(t)];
    const double w1 = total - w0;
    if (w0 <= 0.0 || w1 <= 0.0) {
      continue;
    }
    const double d = sum0 / w0 - (sum_all - sum0) / w1;
    const double between = w0 * w1 * d * d;
    if (between > best * (1.0 + 1e-12)) {
      best = between;
      first_best = last_best = t;
    } else if (between >= best * (1.0 - 1e-12)) {
      last_best = t;
    }
  }
  // Over an empty gap of the histogram the criterion is flat: take the middle of the gap, so that
  // a two-level image (a saved silhouette) splits half-way between its levels.
  return (first_best + last_best) / 2;
}

PhotoSilhouette photo_silhouette(const Image& photo, const PhotoOptions& options, std::string_view source) {
  const std::string name(source);
  if (photo.empty()) {
    throw Error(fmt::format("{}: the image is empty", name));
  }
  Image grey = to_grey(photo);
  if (options.smoothing_radius < 0 || options.smoothing_radius > 100) {
    throw Error(fmt::format("{}: the smoothing radius must be 0..100 pixels, not {}", name, options.smoothing_radius));
  }
  if (options.smoothing_radius > 0) {
    grey = box_mean(grey, options.smoothing_radius);
  }

  PhotoSilhouette out;
  if (options.threshold) {
    if (*options.threshold < 0 || *options.threshold > 255) {
      throw Error(fmt::format("{}: the threshold must be a grey level 0..255, not {}", name, *options.threshold));
    }
    out.threshold = *options.threshold;
  } else {
    try {
      out.threshold = otsu_threshold(grey);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {}", name, e.what()));
    }
    out.otsu = true;
  }
  const bool darker = options.polarity == PilePolarity::darker;
  const auto t = static_cast<std::uint8_t>(out.threshold);

  Silhouette& s = out.silhouette;
  s.width = grey.width;
  s.height = grey.height;
  s.mask.resize(grey.pixels.size());
  std::size_t pile_pixels = 0;
  for (std::size_t p = 0; p < grey.pixels.size(); ++p) {
    const bool pile = darker ? grey.pixels[p] <= t : grey.pixels[p] > t;
    s.mask[p] = pile ? 1 : 0;
    pile_pixels += pile ? 1U : 0U;
  }
  if (pile_pixels == 0) {
    throw Error(fmt::format("{}: no pixel is {} the threshold {} (grey levels {}..{}); is the polarity right?", name,
                            darker ? "at or below" : "above", out.threshold,
                            *std::min_element(grey.pixels.begin(), grey.pixels.end()),
                            *std::max_element(grey.pixels.begin(), grey.pixels.end())));
  }

  // The scale.
  if (options.metres_per_pixel.has_value() == options.reference.has_value()) {
    throw Error(fmt::format("{}: give the scale either as metres per pixel or as a reference length, {}", name,
                            options.metres_per_pixel ? "not both" : "neither was given"));
  }
  if (options.metres_per_pixel) {
    if (!(std::isfinite(*options.metres_per_pixel) && *options.metres_per_pixel > 0.0)) {
      throw Error(fmt::format("{}: metres per pixel must be positive, not {}", name, *options.metres_per_pixel));
    }
    s.metres_per_pixel = *options.metres_per_pixel;
  } else {
    const auto& ref = *options.reference;
    const double pixels = (ref.b - ref.a).norm();
    if (!ref.a.allFinite() || !ref.b.allFinite() || !(std::isfinite(ref.length) && ref.length > 0.0) ||
        !(pixels > 0.0)) {
      throw Error(fmt::format("{}: the reference length must join two distinct points and be positive; got "
                              "({}, {})-({}, {}) px and {} m",
                              name, ref.a.x(), ref.a.y(), ref.b.x(), ref.b.y(), ref.length));
    }
    s.metres_per_pixel = ref.length / pixels;
  }

  // The base line.
  if (options.base_row) {
    if (*options.base_row < 1 || *options.base_row > s.height) {
      throw Error(fmt::format("{}: the base row {} is outside 1..{} (the image height)", name, *options.base_row,
                              s.height));
    }
    s.base_row = *options.base_row;
  } else {
    const auto comps = detail::label_components(s.mask, s.width, s.height);
    const auto largest = std::max_element(comps.stats.begin(), comps.stats.end(),
                                          [](const auto& x, const auto& y) { return x.pixels < y.pixels; });
    s.base_row = largest->row_max + 1;
    out.base_detected = true;
  }

  try {
    s = select_pile_component(s, options.profile.base_contact_rows);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", name, e.what()));
  }
  int top_row = -1;
  int first_col = s.width;
  int last_col = -1;
  double col_sum = 0.0;
  double count = 0.0;
  for (int row = 0; row < s.base_row; ++row) {
    for (int col = 0; col < s.width; ++col) {
      if (s.filled(col, row)) {
        if (top_row < 0) {
          top_row = row;
        }
        first_col = std::min(first_col, col);
        last_col = std::max(last_col, col);
        col_sum += col + 0.5;
        count += 1.0;
      }
    }
  }
  if (top_row == 0) {
    throw Error(fmt::format("{}: the pile silhouette reaches the top edge of the image, so its apex is cut off (or "
                            "the threshold {} and the {} polarity class the background as pile)",
                            name, out.threshold, darker ? "darker" : "lighter"));
  }
  out.touches_side = first_col == 0 || last_col == s.width - 1;

  // The axis.
  if (options.axis_column) {
    if (!(std::isfinite(*options.axis_column) && *options.axis_column >= 0.0 && *options.axis_column <= s.width)) {
      throw Error(fmt::format("{}: the axis column {} is outside the image (0..{})", name, *options.axis_column,
                              s.width));
    }
    s.axis_column = *options.axis_column;
  } else if (options.axis_estimate == AxisEstimate::centroid) {
    s.axis_column = col_sum / count;
  } else {
    // Mean midpoint of the rows in the top 5 % of the silhouette's height (at least one row).
    const int band = std::max(1, static_cast<int>(std::lround(0.05 * (s.base_row - top_row))));
    double mid_sum = 0.0;
    int rows = 0;
    for (int row = top_row; row < std::min(s.base_row, top_row + band); ++row) {
      int first = -1;
      int last = -1;
      for (int col = 0; col < s.width; ++col) {
        if (s.filled(col, row)) {
          first = first < 0 ? col : first;
          last = col;
        }
      }
      if (first >= 0) {
        mid_sum += 0.5 * (first + last + 1);
        ++rows;
      }
    }
    s.axis_column = mid_sum / rows;
  }
  return out;
}

PileMeasurement measure_photo(const Image& photo, const PhotoOptions& options, std::string_view source) {
  const PhotoSilhouette ps = photo_silhouette(photo, options, source);
  ProfileOptions profile_options = options.profile;
  if (!profile_options.toe_exclusion_height) {
    profile_options.toe_exclusion_height = 0.0;  // grain size unknown from a photo
  }
  PileMeasurement m;
  try {
    m = summarise_pile(measure_profile(ps.silhouette, profile_options), std::nullopt, std::nullopt);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", source, e.what()));
  }
  // A pile that runs out of the frame has its toe cut off: what is measured of the footprint
  // is then only a lower bound (the flank fit, above the toe, is unaffected).
  if (ps.touches_side) {
    m.pile_toe_radius.lower_bound = true;
    m.toe_runout.lower_bound = true;
  }
  return m;
}

PileMeasurement measure_photo(const std::filesystem::path& file, const PhotoOptions& options) {
  const Image photo = read_image(file);  // its errors name the file
  return measure_photo(photo, options, fmt::format("photo {}", quoted(file)));
}

}  // namespace tilth::experiments
