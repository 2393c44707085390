// SPDX-License-Identifier: MIT
#pragma once
// The binary silhouette of a pile: what a side photo of a pile becomes after thresholding, and
// what an orthographic side view of a simulated pile renders to. Everything after the
// silhouette (component choice, boundary contour, fits) is one code path for both
// (pile_measurement.hpp), so a simulated and a physical pile are measured the same way.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "tilth/experiments/image.hpp"
#include "tilth/types.hpp"

namespace tilth::experiments {

// A binary image of a pile seen from the side, with the geometry that turns pixels into
// metres. Image conventions as in a photo: row 0 is the top, rows grow downwards; column 0 is
// the left. Continuous image coordinates put the edges of pixel (col, row) at col, col + 1 and
// row, row + 1, so its centre is at (col + 0.5, row + 0.5).
struct Silhouette {
  int width = 0;                    // pixels
  int height = 0;                   // pixels
  std::vector<std::uint8_t> mask;   // width * height, row-major; 1 = pile, 0 = not pile
  double metres_per_pixel = 0.0;    // m; square pixels
  int base_row = 0;                 // the base line is the top edge of this row: rows < base_row lie above
                                    // the base (the plate); rows >= base_row are ignored. 1 <= base_row <= height.
  double axis_column = 0.0;         // continuous x coordinate of the pile axis (pixel-edge units)

  [[nodiscard]] bool filled(int col, int row) const {
    return mask[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)] != 0;
  }
  // Height above the base (m) of the centre of an image row.
  [[nodiscard]] double row_centre_height(int row) const { return (base_row - row - 0.5) * metres_per_pixel; }
  // Signed horizontal distance (m) from the axis of a continuous x coordinate; negative = left.
  [[nodiscard]] double offset_of(double x) const { return (x - axis_column) * metres_per_pixel; }
  [[nodiscard]] std::size_t filled_count() const;
};

// The camera of a simulated pile: orthographic, horizontal, looking at the pile axis.
struct SilhouetteView {
  Eigen::Vector2d axis{0.0, 0.0};  // (x, y) of the vertical pile axis, m
  double base_height = 0.0;        // z of the base plate, m
  // Rotation of the camera about the vertical, degrees. 0 looks along +y, with +x to the
  // right of the image (a view onto the x-z plane); 90 looks along -x with +y to the right.
  double view_azimuth_deg = 0.0;
  // Side of a square pixel, m; 0 = a quarter of the smallest radius. Must be <= R_min / 4:
  // coarser pixels quantise the flank by more than the grain roughness the fit averages out.
  double pixel_size = 0.0;
};

// Renders the spheres (centres in m, radii in m) to a binary silhouette. A sphere projects to a
// disc; a pixel is filled when its centre lies in some disc (exact point sampling, so the
// outermost filled pixel's outer edge is an unbiased estimate of the true outline). Each disc is
// filled as horizontal spans, O(pixels covered), so 24,000 spheres render in milliseconds.
// The image spans the discs plus a 2-pixel margin at the sides and top; the base line lies
// along the bottom edge (base_row == height); parts of spheres below the base are cut off.
// Throws tilth::Error for empty or mismatched input, non-finite or non-positive values, a
// pixel coarser than R_min / 4, or a silhouette larger than 100 million pixels (a particle far
// from the pile: remove escaped particles first).
[[nodiscard]] Silhouette render_pile_silhouette(std::span<const Vec3> centres, std::span<const double> radii,
                                                const SilhouetteView& view);

// The pile proper: the largest 8-connected set of filled pixels that reaches down to within
// `base_contact_rows` rows of the base line. Loose grains, a scale bar or a label in a photo
// are dropped; a pile stands on the base. Throws tilth::Error when no filled pixel comes that
// close to the base.
[[nodiscard]] Silhouette select_pile_component(const Silhouette& silhouette, int base_contact_rows = 2);

// The silhouette as a grey image: pile black (0) on white (255), base line rows left white;
// and written to a PNG (lossless, so reading it back as a photo gives the same pixels).
[[nodiscard]] Image silhouette_image(const Silhouette& silhouette);
void save_silhouette_png(const Silhouette& silhouette, const std::filesystem::path& file);

}  // namespace tilth::experiments
