// SPDX-License-Identifier: MIT
#pragma once
// The repose-angle operator on a photo of a real pile (the seed paper's Figure 7): grey, a
// threshold (Otsu's or given), the pile as the largest connected dark (or light) region on
// the base line, a scale from a reference length, then exactly the silhouette path of a
// simulated pile (measure_profile in pile_measurement.hpp). A rendered silhouette written as a
// PNG and read back here measures the same.
//
// The photo should be a side view taken level with the base from far away (a long focal
// length), so that it is close to the orthographic view a simulated pile is rendered with,
// and cropped or masked so that the pile is the largest region of its shade on the base line.
// The pixels are taken as stored: an EXIF orientation tag is not applied (stb ignores it), so
// a camera's portrait photo must be rotated upright before it is measured.
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string_view>

#include "tilth/experiments/image.hpp"
#include "tilth/experiments/pile_measurement.hpp"
#include "tilth/experiments/silhouette.hpp"

namespace tilth::experiments {

enum class PilePolarity { darker, lighter };  // the pile against its background
enum class AxisEstimate { apex, centroid };

// A length visible in the photo: two points in pixel coordinates (x = column, y = row, from the
// top-left corner, continuous: pixel (c, r) spans [c, c+1) x [r, r+1)) and the distance between
// them in metres, e.g. the ends of a scale bar or of a ruler's marks.
struct ReferenceLength {
  Eigen::Vector2d a{0.0, 0.0};
  Eigen::Vector2d b{0.0, 0.0};
  double length = 0.0;  // m
};

struct PhotoOptions {
  // Grey level 0..255 separating pile from background; nullopt = Otsu's threshold. A pixel
  // belongs to a darker pile when grey <= threshold, to a lighter one when grey > threshold.
  std::optional<int> threshold;
  PilePolarity polarity = PilePolarity::darker;
  // Radius (pixels) of a box mean applied before thresholding against sensor noise; 0 = none
  // (as the paper binarises directly). A symmetric blur does not move a straight edge.
  int smoothing_radius = 0;
  // The scale: metres per pixel, or a reference length (exactly one of the two).
  std::optional<double> metres_per_pixel;
  std::optional<ReferenceLength> reference;
  // The image row whose top edge is the base line (rows at and below it are the plate and are
  // ignored); nullopt = the row below the lowest pixel of the largest pile-coloured region,
  // which is right when the plate is not of the pile's shade (else give the row).
  std::optional<int> base_row;
  // The axis as a continuous column coordinate; nullopt = estimated from the pile silhouette.
  std::optional<double> axis_column;
  // apex: the mean midpoint of the silhouette in its top 5 % of height (right for asymmetric
  // piles, whose centroid leans to the gentler side); centroid: the area centroid.
  AxisEstimate axis_estimate = AxisEstimate::apex;
  // Fit window, sides, base contact; the toe exclusion height defaults to 0 m for a photo.
  ProfileOptions profile;
};

struct PhotoSilhouette {
  Silhouette silhouette;        // the pile component, with scale, base row and axis set
  int threshold = 0;            // grey level used
  bool otsu = false;            // whether it was Otsu's
  bool base_detected = false;   // whether the base row was detected
  bool touches_side = false;    // the pile reaches the left or right edge: its toe may be cut off
};

// Otsu's threshold of a grey (1-channel) image: the level t maximising the between-class
// variance of {<= t} and {> t}. Throws tilth::Error when the image has a single grey level.
[[nodiscard]] int otsu_threshold(const Image& grey);

// Photo -> pile silhouette. `source` names the photo in error messages. Throws tilth::Error
// when the options are inconsistent, nothing is classed as pile, the pile does not stand on the
// base, or it touches the top of the image (the apex is cut off, or the threshold or polarity
// classes the background as pile).
[[nodiscard]] PhotoSilhouette photo_silhouette(const Image& photo, const PhotoOptions& options,
                                               std::string_view source = "photo");

// Reads the photo (PNG or JPEG) and measures it with the shared silhouette path; every error
// message names the file.
[[nodiscard]] PileMeasurement measure_photo(const std::filesystem::path& file, const PhotoOptions& options);
[[nodiscard]] PileMeasurement measure_photo(const Image& photo, const PhotoOptions& options,
                                            std::string_view source = "photo");

}  // namespace tilth::experiments
