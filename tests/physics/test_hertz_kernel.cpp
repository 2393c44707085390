// SPDX-License-Identifier: MIT
// physics.md case 1 for Hertz-Mindlin through the batch interface.
#include <doctest/doctest.h>

#include <cmath>

#include "support/contact_probe.hpp"

using tilth::Vec3;

TEST_SUITE("hertz_mindlin") {
  TEST_CASE("Hertz static force equals 4/3 E* sqrt(R*) delta^(3/2) to 1e-12") {
    auto host = tilth::testing::build_tree_plugins();
    const tilth::abi::MaterialProperties soil{2610.0, 1.15e7, 0.41};
    tilth::Parameters parameters;
    parameters.set("restitution", 0.522).set("friction", 0.6).set("rolling_friction", 0.0);
    tilth::testing::ContactProbe probe(*host, "hertz_mindlin", soil, soil, parameters);
    const double e = 2.0 * soil.shear_modulus * (1.0 + soil.poisson_ratio);
    const double e_star = 1.0 / (2.0 * (1.0 - soil.poisson_ratio * soil.poisson_ratio) / e);
    CHECK(e_star == doctest::Approx(1.949e7).epsilon(1e-3));  // physics.md's worked number
    const double radius = 1.5e-3, r_star = 0.5 * radius;
    for (double overlap : {1e-9, 1e-7, 1e-6, 1e-5, 1e-4}) {
      probe.history().assign(probe.history().size(), 0.0);
      const auto out = probe.evaluate(overlap, Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), radius, radius, 1e-4, 1e-4, 1e-6);
      const double expected = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(overlap, 1.5);
      CHECK(std::abs(out.force.z() - expected) <= 1e-12 * expected);
      CHECK(out.force.x() == 0.0);
      CHECK(out.force.y() == 0.0);
    }
    // Across a gap Hertz exerts nothing.
    const auto gap = probe.evaluate(-1e-6, Vec3::UnitZ(), Vec3(0, 0, -0.1), Vec3::Zero(), Vec3::Zero(), radius, radius, 1e-4, 1e-4, 1e-6);
    CHECK(gap.force.norm() == 0.0);
  }
}
