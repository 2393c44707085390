// SPDX-License-Identifier: MIT
// Odd input to the measurement operator: clear tilth::Error messages naming what is wrong
// (and the file, for photos), never undefined behaviour.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "experiments/pile_fixtures.hpp"
#include "tilth/error.hpp"
#include "tilth/experiments/photo.hpp"
#include "tilth/experiments/pile_measurement.hpp"

using namespace tilth::experiments;
using tilth::Vec3;

namespace {

// The message of the tilth::Error that `f` throws; "" when it throws none.
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const tilth::Error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(TILTH_TEST_BINARY_DIR) / "experiments";
  std::filesystem::create_directories(dir);
  return dir / name;
}

PhotoOptions scaled() {
  PhotoOptions o;
  o.metres_per_pixel = 1e-4;
  return o;
}

}  // namespace

TEST_SUITE("measurement") {
  TEST_CASE("simulated piles: empty, mismatched, non-finite, too coarse, too small") {
    const SimulatedPileOptions options;
    const std::vector<Vec3> none;
    const std::vector<double> no_radii;
    std::string e = error_of([&] { (void)measure_simulated_pile(none, no_radii, options); });
    CHECK(contains(e, "no particles"));
    CAPTURE(e);

    const std::vector<Vec3> two = {Vec3(0, 0, 1e-3), Vec3(1e-3, 0, 1e-3)};
    const std::vector<double> one = {1e-3};
    e = error_of([&] { (void)measure_simulated_pile(two, one, options); });
    CHECK(contains(e, "2 centres but 1 radii"));

    const std::vector<Vec3> bad = {Vec3(0, 0, std::numeric_limits<double>::quiet_NaN())};
    e = error_of([&] { (void)measure_simulated_pile(bad, one, options); });
    CHECK(contains(e, "particle 0"));
    const std::vector<double> negative = {-1e-3};
    e = error_of([&] { (void)render_pile_silhouette(std::vector<Vec3>{Vec3(0, 0, 0)}, negative, options.view); });
    CHECK(contains(e, "positive radius"));

    SilhouetteView coarse;
    coarse.pixel_size = 0.5e-3;  // R / 2
    e = error_of([&] { (void)render_pile_silhouette(two, std::vector<double>{1e-3, 1e-3}, coarse); });
    CHECK(contains(e, "coarser than a quarter"));

    const std::vector<Vec3> buried = {Vec3(0, 0, -5e-3)};
    e = error_of([&] { (void)render_pile_silhouette(buried, one, options.view); });
    CHECK(contains(e, "below the base"));

    // A particle that escaped ten kilometres away would need a gigantic image.
    const std::vector<Vec3> far = {Vec3(0, 0, 1e-3), Vec3(1.0e4, 0, 1e-3)};
    e = error_of([&] { (void)render_pile_silhouette(far, std::vector<double>{1e-3, 1e-3}, options.view); });
    CHECK(contains(e, "far from the pile"));

    // Three grains are no pile: the toe exclusion (two diameters) is above 90 % of their height.
    const std::vector<Vec3> three = {Vec3(0, 0, 1e-3), Vec3(2e-3, 0, 1e-3), Vec3(1e-3, 0, 2.7e-3)};
    e = error_of([&] { (void)measure_simulated_pile(three, std::vector<double>{1e-3, 1e-3, 1e-3}, options); });
    CHECK(contains(e, "fit window"));
    CHECK(contains(e, "empty"));

    SimulatedPileOptions window;
    window.profile.window_low = 0.9;
    window.profile.window_high = 0.5;
    e = error_of([&] { (void)measure_simulated_pile(two, std::vector<double>{1e-3, 1e-3}, window); });
    CHECK(contains(e, "0 <= low < high <= 1"));
  }

  TEST_CASE("silhouettes: malformed, nothing on the base, too few rows in the window") {
    Silhouette s;
    std::string e = error_of([&] { (void)measure_profile(s, ProfileOptions{}); });
    CHECK(contains(e, "malformed"));

    s.width = 10;
    s.height = 10;
    s.mask.assign(100, 0);
    s.metres_per_pixel = 1e-3;
    s.base_row = 10;
    s.axis_column = 5.0;
    e = error_of([&] { (void)measure_profile(s, ProfileOptions{}); });
    CHECK(contains(e, "no pile pixel"));

    s.mask[2 * 10 + 5] = 1;  // a speck floating above the base
    e = error_of([&] { (void)measure_profile(s, ProfileOptions{}); });
    CHECK(contains(e, "nothing stands on the base"));

    s.mask[9 * 10 + 5] = 1;  // a single pixel on the base: two rows of height, no flank
    e = error_of([&] { (void)measure_profile(s, ProfileOptions{}); });
    CHECK(contains(e, "flank has"));

    s.metres_per_pixel = 0.0;
    e = error_of([&] { (void)measure_profile(s, ProfileOptions{}); });
    CHECK(contains(e, "metres per pixel"));
  }

  TEST_CASE("photos: missing, not an image, all black, all white, cut off, no scale") {
    const auto missing = scratch("no_such_photo.png");
    std::filesystem::remove(missing);
    std::string e = error_of([&] { (void)measure_photo(missing, scaled()); });
    CHECK(contains(e, "no_such_photo.png"));
    CHECK(contains(e, "does not exist"));

    const auto text = scratch("not_a_photo.png");
    std::ofstream(text) << "this is not a PNG\n";
    e = error_of([&] { (void)measure_photo(text, scaled()); });
    CHECK(contains(e, "not_a_photo.png"));
    CHECK(contains(e, "cannot be read"));

    const auto black = scratch("all_black.png");
    write_png(Image(64, 48, 1, 0), black);
    e = error_of([&] { (void)measure_photo(black, scaled()); });
    CAPTURE(e);
    CHECK(contains(e, "all_black.png"));
    CHECK(contains(e, "every pixel has grey level 0"));
    // With a threshold given, the whole black picture is "pile": it reaches the top edge.
    PhotoOptions fixed = scaled();
    fixed.threshold = 128;
    e = error_of([&] { (void)measure_photo(black, fixed); });
    CHECK(contains(e, "all_black.png"));
    CHECK(contains(e, "top edge"));
    // A white picture with a threshold: nothing is pile.
    const auto white = scratch("all_white.png");
    write_png(Image(64, 48, 3, 255), white);
    e = error_of([&] { (void)measure_photo(white, fixed); });
    CHECK(contains(e, "all_white.png"));
    CHECK(contains(e, "no pixel"));

    // A dark blob on a light background, but the scale missing, or given twice.
    Image blob(64, 48, 1, 230);
    for (int row = 20; row < 40; ++row) {
      for (int col = 32 - (row - 20); col <= 32 + (row - 20); ++col) {
        blob.at(col, row) = 30;
      }
    }
    e = error_of([&] { (void)measure_photo(blob, PhotoOptions{}, "blob"); });
    CHECK(contains(e, "blob"));
    CHECK(contains(e, "neither"));
    PhotoOptions twice = scaled();
    twice.reference = ReferenceLength{{0, 0}, {10, 0}, 0.01};
    e = error_of([&] { (void)measure_photo(blob, twice, "blob"); });
    CHECK(contains(e, "not both"));
    PhotoOptions degenerate;
    degenerate.reference = ReferenceLength{{3, 3}, {3, 3}, 0.01};
    e = error_of([&] { (void)measure_photo(blob, degenerate, "blob"); });
    CHECK(contains(e, "two distinct points"));
    PhotoOptions base = scaled();
    base.base_row = 100;
    e = error_of([&] { (void)measure_photo(blob, base, "blob"); });
    CHECK(contains(e, "base row 100"));
    // The blob itself measures: a 45 deg triangle (one pixel wider per row each side).
    const PileMeasurement m = measure_photo(blob, scaled(), "blob");
    CHECK(m.repose_angle.value == doctest::Approx(45.0).epsilon(0.02));
  }
}
