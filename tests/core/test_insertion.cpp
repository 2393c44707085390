// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>

#include "support/engine_fixtures.hpp"
#include "tilth/insertion.hpp"

using tilth::Vec3;

namespace {
// `count` spheres of 1 mm radius in a 10 cm box.
tilth::InsertionSettings box_of_spheres(std::size_t count, double rate) {
  tilth::InsertionSettings settings;
  settings.region.lower = Vec3::Zero();
  settings.region.upper = Vec3::Constant(0.1);
  settings.sizes = tilth::SizeDistribution::fixed(1e-3);
  settings.count = count;
  settings.rate = rate;
  return settings;
}

std::vector<tilth::abi::NewParticle> emit_all(tilth::abi::ParticleSource& source, double time, std::size_t capacity = 100000) {
  std::vector<tilth::abi::NewParticle> made(capacity);
  const std::size_t n = source.emit(time, tilth::abi::ParticleView{0, nullptr, nullptr}, made.data(), made.size());
  made.resize(n);
  return made;
}
}  // namespace

TEST_SUITE("insertion") {
  TEST_CASE("spheres are inside the region and never overlap") {
    tilth::InsertionSettings settings;
    settings.region.shape = tilth::InsertionRegion::Shape::cylinder;
    settings.region.radius = 0.02;
    settings.region.z_min = 0.0;
    settings.region.z_max = 0.04;
    settings.sizes = tilth::SizeDistribution::sieve({{1e-3, 2e-3, 0.5}, {2e-3, 4e-3, 0.5}});
    settings.count = 500;
    auto source = tilth::make_insertion(settings, 7);
    const auto made = emit_all(*source, 0.0);
    CHECK(made.size() == 500);
    CHECK(source->finished());
    for (std::size_t i = 0; i < made.size(); ++i) {
      const Vec3 p(made[i].position[0], made[i].position[1], made[i].position[2]);
      CHECK(std::hypot(p.x(), p.y()) + made[i].radius <= 0.02 + 1e-12);
      CHECK(p.z() - made[i].radius >= -1e-12);
      for (std::size_t j = 0; j < i; ++j) {
        const Vec3 q(made[j].position[0], made[j].position[1], made[j].position[2]);
        CHECK((p - q).norm() >= made[i].radius + made[j].radius);
      }
    }
  }

  TEST_CASE("the rate decides how many exist at a time") {
    auto source = tilth::make_insertion(box_of_spheres(1000, 2000.0), 1);
    std::size_t total = 0;
    std::vector<tilth::abi::NewParticle> buffer(4096);
    for (double t : {0.0, 0.1, 0.25}) {
      total += source->emit(t, {0, nullptr, nullptr}, buffer.data(), buffer.size());  // a fresh box each call
      CHECK(total == static_cast<std::size_t>(std::floor(t * 2000.0)) + 1);
    }
    total += source->emit(1.0, {0, nullptr, nullptr}, buffer.data(), buffer.size());
    CHECK(total == 1000);
    CHECK(source->finished());
  }

  TEST_CASE("a rate beyond any integer still creates every particle due") {
    for (const double rate : {1e25, 1.7e308}) {
      CAPTURE(rate);
      auto source = tilth::make_insertion(box_of_spheres(200, rate), 1);
      std::vector<tilth::abi::NewParticle> buffer(4096);
      CHECK(source->emit(0.0, {0, nullptr, nullptr}, buffer.data(), buffer.size()) == 1);  // one at the start, as any rate
      CHECK(source->emit(1e-5, {0, nullptr, nullptr}, buffer.data(), buffer.size()) == 199);  // 1e20 due: all the rest
      CHECK(source->finished());
    }
  }

  TEST_CASE("a sieve table gives each class its share of the mass") {
    // The seed's Table 1 classes from 0.5 mm upwards (mass %), renormalised.
    const std::vector<tilth::SieveClass> table = {{0.5e-3, 1e-3, 18.81}, {1e-3, 2e-3, 20.62}, {2e-3, 5e-3, 20.34}};
    const auto sizes = tilth::SizeDistribution::sieve(table);
    tilth::Random random(99);
    std::vector<double> mass(3, 0.0);
    for (int k = 0; k < 400000; ++k) {
      const double d = 2.0 * sizes.radius(random.uniform(), random.uniform());
      const std::size_t c = d < 1e-3 ? 0 : d < 2e-3 ? 1 : 2;
      mass[c] += d * d * d;
    }
    const double total = mass[0] + mass[1] + mass[2];
    const double expected_total = 18.81 + 20.62 + 20.34;
    for (std::size_t c = 0; c < 3; ++c) CHECK(mass[c] / total == doctest::Approx(table[c].mass_fraction / expected_total).epsilon(0.02));
  }

  TEST_CASE("the same seed gives the same particles, another seed others") {
    tilth::InsertionSettings settings;
    settings.region.lower = Vec3::Zero();
    settings.region.upper = Vec3::Constant(0.05);
    settings.sizes = tilth::SizeDistribution::sieve({{1e-3, 3e-3, 1.0}});
    settings.count = 50;
    auto a = emit_all(*tilth::make_insertion(settings, 5), 0.0);
    auto b = emit_all(*tilth::make_insertion(settings, 5), 0.0);
    auto c = emit_all(*tilth::make_insertion(settings, 6), 0.0);
    REQUIRE(a.size() == b.size());
    bool all_same = true, any_different = false;
    for (std::size_t k = 0; k < a.size(); ++k) {
      all_same = all_same && a[k].position[0] == b[k].position[0] && a[k].radius == b[k].radius;
      any_different = any_different || a[k].position[0] != c[k].position[0];
    }
    CHECK(all_same);
    CHECK(any_different);
  }

  TEST_CASE("spheres a source creates inside a wall are counted, naming the first") {
    // The sources see the particles, not the bodies: a region reaching below a floor fills it too.
    auto pour_over_floor = [](double region_bottom, double region_top) {
      auto world = std::make_unique<tilth::testing::SoilWorld>(tilth::testing::ModelUnderTest{"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
      world->add_plane(Vec3::Zero(), Vec3::UnitZ());
      tilth::InsertionSettings pour;
      pour.region.lower = Vec3(-0.01, -0.01, region_bottom);
      pour.region.upper = Vec3(0.01, 0.01, region_top);
      pour.sizes = tilth::SizeDistribution::fixed(1e-3);
      pour.count = 40;
      world->simulation->add_source(tilth::make_insertion(pour, 3), world->soil);
      world->simulation->step();
      return world;
    };
    const auto clear = pour_over_floor(0.0, 0.01);
    CHECK(clear->simulation->particles().size() == 40);
    CHECK(clear->simulation->insertion_overlaps().particles == 0);
    CHECK(clear->simulation->insertion_overlaps().first.empty());
    // A layer whose spheres' centres lie 0 to 1 mm above the floor: nine in ten overlap it by more
    // than 0.1 mm. (The plane is one-sided: a sphere wholly below it is lost to it, not inside.)
    const auto into_floor = pour_over_floor(-1e-3, 2e-3);
    const auto& inside = into_floor->simulation->insertion_overlaps();
    CHECK(into_floor->simulation->particles().size() == 40);
    CHECK(inside.particles >= 28);
    CHECK(inside.particles <= 40);
    CHECK(inside.first.find("into 'plane0'") != std::string::npos);
    CHECK(inside.summary().starts_with(fmt::format("{} particles were created overlapping geometry", inside.particles)));
    CHECK(inside.summary().find(inside.first) != std::string::npos);
    CHECK(clear->simulation->insertion_overlaps().summary().empty());
  }
}
