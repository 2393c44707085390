// SPDX-License-Identifier: MIT
// The operator on photos: a synthetic photo of a pile (drawn here, written as PNG and JPEG
// with the image library) with noise, blur, a sloped background and a scale bar; the photo
// round trip of a rendered simulated pile; photo options.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "experiments/pile_fixtures.hpp"
#include "tilth/experiments/photo.hpp"
#include "tilth/experiments/pile_measurement.hpp"

using namespace tilth::experiments;
using tilth::testing::deg;

namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(TILTH_TEST_BINARY_DIR) / "experiments";
  std::filesystem::create_directories(dir);
  return dir / name;
}

// A side photo of a pile: flanks of known angles meeting at an apex, on a light plate, in front
// of a background whose brightness slopes across the picture, with a scale bar in a corner.
// Drawn antialiased (4 x 4 samples per pixel), then blurred (Gaussian, sigma 1.5 px) and
// overlaid with sensor noise (Gaussian, sd 5 grey levels); the pile has a grainy texture.
struct SyntheticPhoto {
  Image image;
  double left_deg = 33.0;
  double right_deg = 38.0;
  int base_row = 500;            // base line: the top edge of this row
  double apex_x = 470.3;         // px
  double height_px = 260.0;      // px, apex above the base line
  ReferenceLength bar{{40.0, 44.0}, {240.0, 44.0}, 0.05};  // 200 px = 50 mm
  [[nodiscard]] double metres_per_pixel() const { return bar.length / 200.0; }
};

SyntheticPhoto draw_photo(bool colour, std::uint32_t seed) {
  SyntheticPhoto p;
  const int w = 960;
  const int h = 600;
  const int channels = colour ? 3 : 1;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> grain(-15.0, 15.0);
  std::normal_distribution<double> noise(0.0, 5.0);
  const double tl = std::tan(deg(p.left_deg));
  const double tr = std::tan(deg(p.right_deg));
  const double apex_y = p.base_row - p.height_px;
  const auto pile_coverage = [&](int col, int row) {
    int inside = 0;
    for (int sy = 0; sy < 4; ++sy) {
      for (int sx = 0; sx < 4; ++sx) {
        const double x = col + (sx + 0.5) / 4.0;
        const double y = row + (sy + 0.5) / 4.0;
        const double drop = y - apex_y;
        const double need = x < p.apex_x ? (p.apex_x - x) * tl : (x - p.apex_x) * tr;
        inside += (y < p.base_row && drop >= need) ? 1 : 0;
      }
    }
    return inside / 16.0;
  };
  // Per channel: pile colour (a brown soil), background and plate.
  const std::array<double, 3> pile_rgb = colour ? std::array<double, 3>{95.0, 70.0, 50.0} : std::array<double, 3>{70.0, 70.0, 70.0};
  std::vector<double> plane(static_cast<std::size_t>(w) * h * channels);
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const double c = pile_coverage(col, row);
      const double texture = grain(rng);
      const bool bar = col >= 40 && col < 240 && row >= 40 && row < 48;
      for (int ch = 0; ch < channels; ++ch) {
        double background = 150.0 + 60.0 * col / w + 20.0 * row / h - (colour ? 8.0 * ch : 0.0);
        if (row >= p.base_row) {
          background = 228.0 - 10.0 * col / w;  // the plate
        }
        if (bar) {
          background = 20.0;
        }
        plane[(static_cast<std::size_t>(row) * w + col) * channels + ch] =
            c * (pile_rgb[static_cast<std::size_t>(ch)] + texture) + (1.0 - c) * background;
      }
    }
  }
  // Separable Gaussian blur, sigma 1.5 px (the camera's optics).
  const double sigma = 1.5;
  const int radius = 5;
  std::vector<double> kernel;
  double sum = 0.0;
  for (int k = -radius; k <= radius; ++k) {
    kernel.push_back(std::exp(-0.5 * k * k / (sigma * sigma)));
    sum += kernel.back();
  }
  for (auto& k : kernel) {
    k /= sum;
  }
  std::vector<double> tmp(plane.size());
  for (int pass = 0; pass < 2; ++pass) {
    for (int row = 0; row < h; ++row) {
      for (int col = 0; col < w; ++col) {
        for (int ch = 0; ch < channels; ++ch) {
          double acc = 0.0;
          for (int k = -radius; k <= radius; ++k) {
            const int cc = pass == 0 ? std::clamp(col + k, 0, w - 1) : col;
            const int rr = pass == 1 ? std::clamp(row + k, 0, h - 1) : row;
            acc += kernel[static_cast<std::size_t>(k + radius)] * plane[(static_cast<std::size_t>(rr) * w + cc) * channels + ch];
          }
          tmp[(static_cast<std::size_t>(row) * w + col) * channels + ch] = acc;
        }
      }
    }
    std::swap(plane, tmp);
  }
  p.image = Image(w, h, channels);
  for (std::size_t i = 0; i < plane.size(); ++i) {
    p.image.pixels[i] = static_cast<std::uint8_t>(std::clamp(std::lround(plane[i] + noise(rng)), 0L, 255L));
  }
  return p;
}

// Options that give the photo's scale, threshold, base row and axis instead of estimating them.
PhotoOptions known_geometry(const SyntheticPhoto& photo) {
  PhotoOptions options;
  options.metres_per_pixel = photo.metres_per_pixel();
  options.threshold = 120;
  options.base_row = photo.base_row;
  options.axis_column = photo.apex_x;
  return options;
}

}  // namespace

TEST_SUITE("measurement") {
  TEST_CASE("a synthetic photo as PNG and as JPEG: both flank angles within 0.5 deg, the scale from the bar") {
    for (const bool jpeg : {false, true}) {
      for (const bool colour : {false, true}) {
        CAPTURE(jpeg);
        CAPTURE(colour);
        const SyntheticPhoto photo = draw_photo(colour, colour ? 5U : 6U);
        const auto file = scratch(fmt::format("synthetic_pile_{}.{}", colour ? "colour" : "grey", jpeg ? "jpg" : "png"));
        if (jpeg) {
          write_jpeg(photo.image, file, 85);
        } else {
          write_png(photo.image, file);
        }
        PhotoOptions options;
        options.reference = photo.bar;  // Otsu, base line detected, axis at the apex: all defaults
        const PileMeasurement m = measure_photo(file, options);
        MESSAGE(fmt::format("photo {} {}: left {:+.3f}, right {:+.3f} deg off; height {:.2f} mm (drawn {:.2f})",
                            colour ? "colour" : "grey", jpeg ? "JPEG" : "PNG", m.repose_angle_left.value - photo.left_deg,
                            m.repose_angle_right.value - photo.right_deg, m.pile_height.value * 1e3,
                            photo.height_px * photo.metres_per_pixel() * 1e3));
        CHECK(std::abs(m.repose_angle_left.value - photo.left_deg) < 0.5);
        CHECK(std::abs(m.repose_angle_right.value - photo.right_deg) < 0.5);
        CHECK(std::abs(m.asymmetry.value - (photo.left_deg - photo.right_deg)) < 0.7);
        // The scale: 50 mm over 200 px.
        CHECK(m.profile.metres_per_pixel == doctest::Approx(0.25e-3));
        CHECK(m.profile.silhouette.base_row == photo.base_row);
        CHECK(std::abs(m.pile_height.value - photo.height_px * photo.metres_per_pixel()) < 3.0 * photo.metres_per_pixel());
        // Where the flanks meet the base, in metres from the apex's vertical.
        REQUIRE(m.profile.left);
        REQUIRE(m.profile.right);
        const double mpp = photo.metres_per_pixel();
        CHECK(std::abs(m.profile.left->base_radius - photo.height_px / std::tan(deg(photo.left_deg)) * mpp) < 4.0 * mpp);
        CHECK(std::abs(m.profile.right->base_radius - photo.height_px / std::tan(deg(photo.right_deg)) * mpp) < 4.0 * mpp);
        CHECK(std::abs(m.profile.silhouette.axis_column - photo.apex_x) < 3.0);
        // A sharp apex and straight flanks.
        CHECK(std::abs(m.apex_rounding.value) < 4.0 * mpp);
        CHECK(std::abs(m.flank_sagitta.value) < 1.0 * mpp);
      }
    }
  }

  TEST_CASE("photo options: a given threshold, base row and axis, one side, a lighter pile") {
    const SyntheticPhoto photo = draw_photo(false, 8U);
    PhotoOptions options = known_geometry(photo);
    options.smoothing_radius = 1;
    const PileMeasurement both = measure_photo(photo.image, options);
    CHECK(std::abs(both.repose_angle_left.value - photo.left_deg) < 0.5);
    CHECK(std::abs(both.repose_angle_right.value - photo.right_deg) < 0.5);
    CHECK(both.profile.silhouette.axis_column == photo.apex_x);

    options.profile.sides = PileSides::left;
    const PileMeasurement left = measure_photo(photo.image, options);
    CHECK(left.profile.left);
    CHECK_FALSE(left.profile.right);
    CHECK(left.repose_angle.value == doctest::Approx(both.repose_angle_left.value));
    CHECK(left.repose_angle.n == 1);
    CHECK(std::isnan(left.asymmetry.value));

    // The negative of the photo: a light pile on a dark background.
    Image negative = photo.image;
    for (auto& v : negative.pixels) {
      v = static_cast<std::uint8_t>(255 - v);
    }
    PhotoOptions light;
    light.metres_per_pixel = photo.metres_per_pixel();
    light.polarity = PilePolarity::lighter;
    light.axis_estimate = AxisEstimate::centroid;
    const PileMeasurement m = measure_photo(negative, light);
    CHECK(std::abs(m.repose_angle_left.value - photo.left_deg) < 0.5);
    CHECK(std::abs(m.repose_angle_right.value - photo.right_deg) < 0.5);
  }

  TEST_CASE("a pile that runs out of the photo: its toe radius is only a lower bound") {
    const SyntheticPhoto photo = draw_photo(false, 9U);
    const PhotoOptions options = known_geometry(photo);
    const PileMeasurement whole = measure_photo(photo.image, options);
    CHECK_FALSE(whole.pile_toe_radius.lower_bound);
    CHECK_FALSE(whole.toe_runout.lower_bound);
    // The right flank (38 deg, 260 px high) reaches x = 803 px: cut the photo at 700 px.
    const int width = 700;
    Image cut(width, photo.image.height, photo.image.channels);
    for (int row = 0; row < photo.image.height; ++row)
      for (int col = 0; col < width; ++col)
        cut.pixels[static_cast<std::size_t>(row) * width + col] = photo.image.pixels[static_cast<std::size_t>(row) * photo.image.width + col];
    const PileMeasurement cropped = measure_photo(cut, options);
    CHECK(cropped.pile_toe_radius.lower_bound);
    CHECK(cropped.toe_runout.lower_bound);
    CHECK(cropped.pile_toe_radius.value < whole.pile_toe_radius.value);
    CHECK(std::abs(cropped.repose_angle_left.value - photo.left_deg) < 0.5);  // the flanks are still measured
  }

  TEST_CASE("photo round trip: a rendered simulated pile written as PNG and read as a photo gives the same angle") {
    const double r = 0.5e-3;
    const auto pile = tilth::testing::cone_pile(37.0, 150.0 * r, r, 12U);
    SilhouetteView view;
    const Silhouette silhouette = render_pile_silhouette(pile.centres, pile.radii, view);
    ProfileOptions profile;
    profile.toe_exclusion_height = 4.0 * r;
    const ProfileMeasurement direct = measure_profile(silhouette, profile);
    const auto file = scratch("rendered_pile.png");
    save_silhouette_png(silhouette, file);

    PhotoOptions options;
    options.metres_per_pixel = silhouette.metres_per_pixel;
    options.profile = profile;
    // Base line and axis estimated from the picture, as for a real photo ...
    const PileMeasurement estimated = measure_photo(file, options);
    // ... and given, as the renderer knows them.
    options.base_row = silhouette.base_row;
    options.axis_column = silhouette.axis_column;
    const PileMeasurement given = measure_photo(file, options);
    REQUIRE(direct.left);
    REQUIRE(direct.right);
    const double mean = 0.5 * (direct.left->angle_deg + direct.right->angle_deg);
    MESSAGE(fmt::format("round trip: direct {:.4f} deg, photo (estimated base and axis) {:+.2e} deg, photo (given) "
                        "{:+.2e} deg",
                        mean, estimated.repose_angle.value - mean, given.repose_angle.value - mean));
    CHECK(std::abs(estimated.repose_angle.value - mean) < 0.05);
    CHECK(std::abs(given.repose_angle.value - mean) < 0.05);
    CHECK(std::abs(given.repose_angle_left.value - direct.left->angle_deg) < 0.05);
    CHECK(std::abs(given.repose_angle_right.value - direct.right->angle_deg) < 0.05);
    CHECK(estimated.profile.silhouette.base_row == silhouette.base_row);
    CHECK(given.pile_height.value == doctest::Approx(direct.pile_height));
    // The overlay for reports has the silhouette's size (plus the base line row) times the scale.
    const Image overlay = profile_overlay_image(direct, 2);
    CHECK(overlay.width == 2 * silhouette.width);
    CHECK(overlay.height == 2 * (silhouette.height + 1));
    CHECK(overlay.channels == 3);
    const auto overlay_file = scratch("rendered_pile_overlay.png");
    save_profile_overlay_png(direct, overlay_file, 2);
    const Image back = read_image(overlay_file);
    CHECK(back.width == overlay.width);
    CHECK(back.pixels == overlay.pixels);
  }
}
