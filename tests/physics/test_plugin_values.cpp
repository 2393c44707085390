// SPDX-License-Identifier: MIT
// What a particle source declares or emits is checked before the engine relies on it.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "support/engine_fixtures.hpp"
#include "tilth/error.hpp"

namespace {
// A source that declares the radii it is given and emits `batch` (once), reporting `made`.
class ScriptedSource final : public tilth::abi::ParticleSource {
 public:
  ScriptedSource(double min_radius, double max_radius, std::vector<tilth::abi::NewParticle> batch, std::size_t made)
      : min_(min_radius), max_(max_radius), batch_(std::move(batch)), made_(made) {}
  double min_radius() const noexcept override { return min_; }
  double max_radius() const noexcept override { return max_; }
  bool finished() const noexcept override { return done_; }
  std::size_t emit(double, tilth::abi::ParticleView, tilth::abi::NewParticle* out, std::size_t capacity) noexcept override {
    done_ = true;
    for (std::size_t k = 0; k < std::min(capacity, batch_.size()); ++k) out[k] = batch_[k];
    return made_;
  }

 private:
  double min_, max_;
  std::vector<tilth::abi::NewParticle> batch_;
  std::size_t made_;
  bool done_ = false;
};

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();
const tilth::abi::NewParticle sound{{0, 0, 0.01}, {0, 0, 0}, 1e-3};

// Runs a short while with the source in a soil world; returns the error's message, or "".
std::string run_with(double min_radius, double max_radius, std::vector<tilth::abi::NewParticle> batch, std::size_t made) {
  tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
  auto& sim = *world.simulation;
  sim.add_source(std::make_shared<ScriptedSource>(min_radius, max_radius, std::move(batch), made), world.soil);
  tilth::StopConditions stop;
  stop.max_steps = 10;
  try {
    (void)sim.run(stop);
  } catch (const tilth::Error& error) {
    return error.what();
  }
  return "";
}
bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
}  // namespace

TEST_SUITE("engine") {
  TEST_CASE("a particle source's declared radii are checked") {
    CHECK(run_with(1e-3, 1e-3, {sound}, 1).empty());
    for (const auto& [lo, hi] : {std::pair{0.0, 1e-3}, std::pair{-1e-3, 1e-3}, std::pair{2e-3, 1e-3}, std::pair{not_a_number, 1e-3},
                                 std::pair{1e-3, std::numeric_limits<double>::infinity()}}) {
      CAPTURE(lo);
      CAPTURE(hi);
      const auto message = run_with(lo, hi, {sound}, 1);
      CHECK(contains(message, "particle source 0 (material 'soil') declares radii"));
    }
  }

  TEST_CASE("particles a source emits are checked: count, radius, position, velocity") {
    auto with = [](auto change) {
      tilth::abi::NewParticle particle = sound;
      change(particle);
      return particle;
    };
    CHECK(contains(run_with(1e-3, 1e-3, {sound}, 100000), "more than the"));
    for (const auto& bad : {with([](auto& f) { f.radius = 2e-3; }), with([](auto& f) { f.radius = not_a_number; }),
                            with([](auto& f) { f.position[1] = not_a_number; }), with([](auto& f) { f.velocity[2] = -HUGE_VAL; })}) {
      const auto message = run_with(1e-3, 1e-3, {bad}, 1);
      CHECK(contains(message, "particle source 0 (material 'soil') made particle 0 of 1"));
    }
  }
}
