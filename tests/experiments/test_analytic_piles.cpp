// SPDX-License-Identifier: MIT
// Analytic piles of known shape, built from spheres and measured through the rendered
// silhouette (the paper's Figure 7 process) and the 3-D sector fit: cones and ridges of
// 20..45 deg, an asymmetric pile, a toe monolayer, the core packing, the profile signatures.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "experiments/pile_fixtures.hpp"
#include "tilth/experiments/pile_measurement.hpp"

using namespace tilth::experiments;
using tilth::Vec3;
using tilth::testing::deg;
using tilth::testing::Spheres;

namespace {

constexpr double radius = 0.5e-3;  // m, the grains of the analytic piles
// Base radius of the analytic cones, in radii: the flank then spans about 40..150 grains, so
// that the grain roughness of the outline averages out to well under 0.1 deg.
constexpr double cone_base = 150.0 * radius;

}  // namespace

TEST_SUITE("measurement") {
  TEST_CASE("lattice-filled cones of 20 to 45 deg: silhouette and sector angles within 0.2 deg") {
    for (const double theta : {20.0, 25.0, 30.0, 35.0, 40.0, 45.0}) {
      CAPTURE(theta);
      const Spheres pile = tilth::testing::cone_pile(theta, cone_base, radius, static_cast<std::uint32_t>(theta));
      SimulatedPileOptions options;
      const PileMeasurement m = measure_simulated_pile(pile.centres, pile.radii, options);
      MESSAGE(fmt::format("cone {} deg, {} spheres: left {:+.3f}, right {:+.3f}, mean {:+.3f}, sectors {:+.3f} "
                          "(sd {:.3f}) deg off",
                          theta, pile.size(), m.repose_angle_left.value - theta, m.repose_angle_right.value - theta,
                          m.repose_angle.value - theta, m.repose_angle_sectors.value - theta,
                          m.repose_angle_sectors.sd));
      CHECK(std::abs(m.repose_angle_left.value - theta) < 0.2);
      CHECK(std::abs(m.repose_angle_right.value - theta) < 0.2);
      CHECK(std::abs(m.repose_angle.value - theta) < 0.2);
      CHECK(m.repose_angle.n == 2);
      CHECK(std::abs(m.asymmetry.value) < 0.3);
      // The sector fit of the 3-D surface: every sector on its own, and their mean.
      REQUIRE(m.sectors);
      REQUIRE(m.sectors->sectors.size() == 8);
      for (const auto& sector : m.sectors->sectors) {
        CAPTURE(sector.azimuth_from_deg);
        CHECK(sector.fitted);
        CHECK(std::abs(sector.angle_deg - theta) < 0.3);
        CHECK(sector.n_fit >= 20);
      }
      CHECK(std::abs(m.repose_angle_sectors.value - theta) < 0.2);
      CHECK(m.repose_angle_sectors.n == 8);
      CHECK(m.repose_angle_sectors.sd < 0.15);
      CHECK(m.repose_angle_sectors_sd.value == doctest::Approx(m.repose_angle_sectors.sd));
      // The outline is the cone inset by about a grain radius.
      const double h_cone = cone_base * std::tan(deg(theta));
      CHECK(m.pile_height.value < h_cone);
      CHECK(m.pile_height.value > h_cone - 4.0 * radius);
      CHECK(std::abs(m.pile_base_radius.value - cone_base) < 4.0 * radius);
      // A straight flank: no curvature to speak of (|sagitta| well under a grain).
      CHECK(std::abs(m.flank_sagitta.value) < 0.5 * radius);
    }
  }

  TEST_CASE("2-D ridges (triangular lattice in the section) of 20 to 45 deg within 0.2 deg") {
    for (const double theta : {20.0, 25.0, 30.0, 35.0, 40.0, 45.0}) {
      CAPTURE(theta);
      const double rb = cone_base;
      const Spheres ridge = tilth::testing::hexagonal_xz_lattice(tilth::testing::under_ridge(theta, rb, 3.0 * radius),
                                                                 radius, rb + 2.0 * radius, 3.0 * radius,
                                                                 rb * std::tan(deg(theta)), 7U + static_cast<std::uint32_t>(theta));
      SilhouetteView view;  // looking along the ridge (+y)
      ProfileOptions options;
      options.toe_exclusion_height = 4.0 * radius;
      const ProfileMeasurement m = measure_profile(render_pile_silhouette(ridge.centres, ridge.radii, view), options);
      REQUIRE(m.left);
      REQUIRE(m.right);
      MESSAGE(fmt::format("ridge {} deg, {} spheres: left {:+.3f}, right {:+.3f} deg off", theta, ridge.size(),
                          m.left->angle_deg - theta, m.right->angle_deg - theta));
      CHECK(std::abs(m.left->angle_deg - theta) < 0.2);
      CHECK(std::abs(m.right->angle_deg - theta) < 0.2);
      // The paper's line h = k u + b: rising on the left, falling on the right.
      CHECK(m.left->slope > 0.0);
      CHECK(m.right->slope < 0.0);
      CHECK(m.left->slope == doctest::Approx(1.0 / m.left->run_per_rise));
    }
  }

  TEST_CASE("the view direction does not change a cone's angle") {
    const double theta = 33.0;
    const Spheres pile = tilth::testing::cone_pile(theta, cone_base, radius, 3U, 0.01, -0.02);
    for (const double azimuth : {0.0, 30.0, 45.0, 90.0, 200.0}) {
      CAPTURE(azimuth);
      SimulatedPileOptions options;
      options.view.axis = {0.01, -0.02};
      options.view.view_azimuth_deg = azimuth;
      const PileMeasurement m = measure_simulated_pile(pile.centres, pile.radii, options);
      CHECK(std::abs(m.repose_angle.value - theta) < 0.2);
      CHECK(std::abs(m.repose_angle_sectors.value - theta) < 0.2);
    }
  }

  TEST_CASE("an asymmetric pile: the left flank at 30 deg and the right at 40 deg are recovered separately") {
    const double height = 100.0 * radius;
    const double reach = height / std::tan(deg(30.0)) + 2.0 * radius;
    const Spheres pile = tilth::testing::cubic_lattice(tilth::testing::under_asymmetric_cone(30.0, 40.0, height),
                                                       radius, reach, reach, height, 11U);
    SimulatedPileOptions options;
    const PileMeasurement m = measure_simulated_pile(pile.centres, pile.radii, options);
    MESSAGE(fmt::format("asymmetric pile, {} spheres: left {:.3f} deg, right {:.3f} deg, asymmetry {:.3f} deg",
                        pile.size(), m.repose_angle_left.value, m.repose_angle_right.value, m.asymmetry.value));
    CHECK(std::abs(m.repose_angle_left.value - 30.0) < 0.2);
    CHECK(std::abs(m.repose_angle_right.value - 40.0) < 0.2);
    CHECK(std::abs(m.asymmetry.value + 10.0) < 0.3);
    CHECK(m.repose_angle.value == doctest::Approx(35.0).epsilon(0.01));
    CHECK(m.repose_angle.sd == doctest::Approx(10.0 / std::sqrt(2.0)).epsilon(0.05));
    // The base radii follow the two angles.
    REQUIRE(m.profile.left);
    REQUIRE(m.profile.right);
    CHECK(std::abs(m.profile.left->base_radius - height / std::tan(deg(30.0))) < 4.0 * radius);
    CHECK(std::abs(m.profile.right->base_radius - height / std::tan(deg(40.0))) < 4.0 * radius);
    // Sectors see the two halves: sector 0 (azimuth 0..45 deg, +x) is the steep one, sector 4 the gentle one.
    REQUIRE(m.sectors);
    CHECK(std::abs(m.sectors->sectors[0].angle_deg - 40.0) < 0.5);
    CHECK(std::abs(m.sectors->sectors[4].angle_deg - 30.0) < 0.5);
    CHECK(m.repose_angle_sectors.sd > 4.0);
  }

  TEST_CASE("a toe monolayer spreading far beyond the flank does not pull the angle down") {
    const double theta = 35.0;
    Spheres pile = tilth::testing::cone_pile(theta, cone_base, radius, 5U);
    // A random monolayer ring on the base from the foot of the cone out to 60 radii beyond it,
    // dense enough that its grains overlap in the side view (as a real toe does).
    const double ring = 60.0 * radius;
    std::mt19937 rng(17U);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double r_in = cone_base;
    const double r_out = cone_base + ring;
    const auto grains = static_cast<int>(0.4 * (r_out * r_out - r_in * r_in) / (radius * radius));
    for (int k = 0; k < grains; ++k) {
      const double rho = std::sqrt(r_in * r_in + unit(rng) * (r_out * r_out - r_in * r_in));
      const double psi = 2.0 * std::numbers::pi * unit(rng);
      pile.add(Vec3(rho * std::cos(psi), rho * std::sin(psi), radius), radius);
    }
    SimulatedPileOptions options;
    options.profile.window_low = 0.0;  // the paper's whole contour: only the toe exclusion protects the fit
    const PileMeasurement m = measure_simulated_pile(pile.centres, pile.radii, options);
    MESSAGE(fmt::format("cone {} deg + toe ring: {:.3f} deg, toe runout {:.2f} radii", theta, m.repose_angle.value,
                        m.toe_runout.value / radius));
    CHECK(std::abs(m.repose_angle.value - theta) < 0.2);
    // The toe shows up where it belongs: as run-out beyond the straight flank.
    CHECK(std::abs(m.pile_toe_radius.value - r_out) < 3.0 * radius);
    CHECK(m.toe_runout.value == doctest::Approx(m.pile_toe_radius.value - m.pile_base_radius.value));
    CHECK(m.toe_runout.value > ring - 5.0 * radius);
    // Without the exclusion the same contour gives a much flatter angle: the test can fail.
    options.profile.toe_exclusion_height = 0.0;
    const PileMeasurement unprotected = measure_simulated_pile(pile.centres, pile.radii, options);
    MESSAGE(fmt::format("  the same without the toe exclusion: {:.3f} deg", unprotected.repose_angle.value));
    CHECK(unprotected.repose_angle.value < theta - 1.0);
  }

  TEST_CASE("core packing: the solid fraction of a simple cubic lattice is pi/6") {
    const double theta = 35.0;
    const Spheres pile = tilth::testing::cone_pile(theta, cone_base, radius, 9U);
    SimulatedPileOptions options;
    options.particle_density = 2650.0;
    const PileMeasurement m = measure_simulated_pile(pile.centres, pile.radii, options);
    REQUIRE(m.core);
    const double phi = std::numbers::pi / 6.0;
    MESSAGE(fmt::format("core of a cubic lattice cone: solid fraction {:.5f} (pi/6 = {:.5f}), sd over sectors {:.5f}",
                        m.core_solid_fraction.value, phi, m.core_solid_fraction.sd));
    CHECK(m.core_solid_fraction.value == doctest::Approx(phi).epsilon(0.01));
    CHECK(m.bulk_density.value == doctest::Approx(phi * 2650.0).epsilon(0.01));
    CHECK(m.bulk_density.n == 8);
    CHECK(m.bulk_density.sd < 0.01 * m.bulk_density.value);
    CHECK(m.core->radius == doctest::Approx(0.5 * m.pile_base_radius.value));
    CHECK(m.core->height_low == doctest::Approx(4.0 * radius));
    CHECK(m.core->height_high == doctest::Approx(0.5 * m.pile_height.value));
    // The volume integration is exact for one sphere however the cylinder cuts it.
    const std::vector<Vec3> one = {Vec3(0.3e-3, 0.0, 1.0e-3)};
    const std::vector<double> r_one = {0.5e-3};
    const double v_sphere = 4.0 / 3.0 * std::numbers::pi * std::pow(0.5e-3, 3);
    const auto inside = measure_core_packing(one, r_one, {0.0, 0.0}, 0.0, 2.0e-3, 0.0, 2.0e-3, 1000.0, 1);
    CHECK(inside.solid_fraction.value * std::numbers::pi * 4.0e-6 * 2.0e-3 == doctest::Approx(v_sphere).epsilon(1e-9));
    // Cut by the wall through its centre's vertical: half the sphere (cylinder radius 0.3 mm,
    // centre 0.3 mm out, so the wall is a curved surface, not a plane: check against a
    // fine numerical reference instead, a Riemann sum over 1 um cells).
    const auto cut = measure_core_packing(one, r_one, {0.0, 0.0}, 0.0, 0.3e-3, 0.0, 2.0e-3, 1000.0, 1);
    double reference = 0.0;
    const double cell = 0.01e-3;
    for (double x = -0.3e-3 + cell / 2; x < 0.3e-3; x += cell) {
      for (double y = -0.3e-3 + cell / 2; y < 0.3e-3; y += cell) {
        if (x * x + y * y > 0.09e-6) {
          continue;
        }
        const double d2 = (x - 0.3e-3) * (x - 0.3e-3) + y * y;
        if (d2 < 0.25e-6) {
          reference += 2.0 * std::sqrt(0.25e-6 - d2) * cell * cell;
        }
      }
    }
    const double v_cut = cut.solid_fraction.value * std::numbers::pi * 0.09e-6 * 2.0e-3;
    CHECK(v_cut == doctest::Approx(reference).epsilon(2e-3));
  }

  TEST_CASE("profile signatures: apex rounding, flank curvature and their signs") {
    const double theta = 35.0;
    const double h_cone = cone_base * std::tan(deg(theta));
    SimulatedPileOptions options;
    const Spheres full = tilth::testing::cone_pile(theta, cone_base, radius, 21U);
    // The same cone with its top 20 % cut off flat.
    Spheres truncated;
    for (std::size_t i = 0; i < full.size(); ++i) {
      if (full.centres[i].z() + radius <= 0.8 * h_cone) {
        truncated.add(full.centres[i], radius);
      }
    }
    const PileMeasurement sharp = measure_simulated_pile(full.centres, full.radii, options);
    const PileMeasurement flat = measure_simulated_pile(truncated.centres, truncated.radii, options);
    MESSAGE(fmt::format("apex rounding: sharp cone {:.2f} radii, truncated {:.2f} radii (cut {:.2f})",
                        sharp.apex_rounding.value / radius, flat.apex_rounding.value / radius, 0.2 * h_cone / radius));
    CHECK(std::abs(sharp.apex_rounding.value) < 3.0 * radius);
    CHECK(std::abs(flat.apex_rounding.value - sharp.apex_rounding.value - 0.2 * h_cone) < 3.0 * radius);
    CHECK(std::abs(flat.repose_angle.value - theta) < 0.3);

    // Hollow (concave-up) and bulging (convex) flanks: h = H (1 - rho/rb)^2 and h = H (1 - (rho/rb)^2),
    // whose quadratic terms are +H/rb^2 and -H/rb^2.
    const double h = 0.6 * cone_base;
    const auto make = [&](bool hollow) {
      return tilth::testing::cubic_lattice(
          [=](const Vec3& c, double r) {
            const double q = std::hypot(c.x(), c.y()) / cone_base;
            if (q >= 1.0) {
              return false;
            }
            const double surface = hollow ? h * (1.0 - q) * (1.0 - q) : h * (1.0 - q * q);
            const double slope = hollow ? 2.0 * h * (1.0 - q) / cone_base : 2.0 * h * q / cone_base;
            return c.z() + r * std::sqrt(1.0 + slope * slope) <= surface;  // about a radius under the surface
          },
          radius, cone_base + 2.0 * radius, cone_base + 2.0 * radius, h, 4U);
    };
    const Spheres hollow = make(true);
    const Spheres bulging = make(false);
    const PileMeasurement mh = measure_simulated_pile(hollow.centres, hollow.radii, options);
    const PileMeasurement mb = measure_simulated_pile(bulging.centres, bulging.radii, options);
    const double q2 = h / (cone_base * cone_base);
    MESSAGE(fmt::format("flank curvature: hollow {:.2f} 1/m, bulging {:.2f} 1/m (surfaces +-{:.2f} 1/m)",
                        mh.flank_curvature.value, mb.flank_curvature.value, q2));
    CHECK(mh.flank_curvature.value == doctest::Approx(q2).epsilon(0.15));
    CHECK(mb.flank_curvature.value == doctest::Approx(-q2).epsilon(0.15));
    CHECK(mh.flank_sagitta.value > 2.0 * radius);
    CHECK(mb.flank_sagitta.value < -2.0 * radius);
  }

  TEST_CASE("observables carry the names and units of the observable file format") {
    const Spheres pile = tilth::testing::cone_pile(36.0, 60.0 * radius, radius, 2U);
    SimulatedPileOptions options;
    options.particle_density = 2650.0;
    const PileMeasurement m = measure_simulated_pile(pile.centres, pile.radii, options);
    const auto list = m.observables();
    const auto find = [&](const std::string& name) -> const Observable* {
      for (const auto& o : list) {
        if (o.name == name) {
          return &o;
        }
      }
      return nullptr;
    };
    for (const char* name : {"repose_angle", "repose_angle_left", "repose_angle_right", "repose_angle_sectors_sd",
                             "pile_height", "pile_base_radius", "bulk_density", "flank_curvature", "apex_rounding",
                             "toe_runout", "asymmetry"}) {
      CAPTURE(name);
      REQUIRE(find(name) != nullptr);
      CHECK(std::isfinite(find(name)->estimate.value));
    }
    CHECK(find("repose_angle")->unit == "deg");
    CHECK(find("pile_height")->unit == "m");
    CHECK(find("bulk_density")->unit == "kg/m^3");
    CHECK(find("repose_angle")->estimate.n == 2);
    CHECK(std::isnan(find("repose_angle_left")->estimate.sd));  // one measurement: sd null
    // Without a particle density there is a solid fraction but no bulk density.
    options.particle_density = not_measured;
    const auto without = measure_simulated_pile(pile.centres, pile.radii, options).observables();
    CHECK(std::none_of(without.begin(), without.end(), [](const Observable& o) { return o.name == "bulk_density"; }));
  }

  TEST_CASE("a 24,000-sphere pile of the paper's size is measured quickly") {
    // Radius 1.5 mm as in the paper; a base radius of 65 radii gives about 24,000 lattice spheres.
    const double r = 1.5e-3;
    const Spheres pile = tilth::testing::cone_pile(36.0, 65.0 * r, r, 1U);
    CHECK(pile.size() > 22000);
    CHECK(pile.size() < 26000);
    SimulatedPileOptions options;
    options.particle_density = 2650.0;
    const auto start = std::chrono::steady_clock::now();
    const PileMeasurement m = measure_simulated_pile(pile.centres, pile.radii, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    MESSAGE(fmt::format("{} spheres measured in {:.1f} ms (silhouette {} x {} px): {:.2f} deg, sectors {:.2f} +- "
                        "{:.2f} deg",
                        pile.size(), seconds * 1e3, m.profile.silhouette.width, m.profile.silhouette.height,
                        m.repose_angle.value, m.repose_angle_sectors.value, m.repose_angle_sectors.sd));
    CHECK(seconds < 5.0);  // generous: a sanitizer build is many times slower than a release build
    // A pile this small (40 grains high) is rough at the grain scale; the angle is still close.
    CHECK(std::abs(m.repose_angle.value - 36.0) < 1.0);
  }
}
