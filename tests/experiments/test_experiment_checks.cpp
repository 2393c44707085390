// SPDX-License-Identifier: MIT
// Inputs that used to give a silently wrong measurement are refused with the keys to change:
// before the run where the parameters alone decide it (a funnel run shorter than its pour, a
// rough base with no room on the plate, a fit window no pile below the outlet can open, a core
// cylinder whose rim leaves the cone, a surface circle too small or reaching the container
// wall), after the pour where the settled bed decides it (a rod tip that would start inside a
// grain). A lump poured taller than the slope's world keeps every sphere. And every
// configuration the repository runs resolves as before.
#include <doctest/doctest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "support/contact_probe.hpp"
#include "tilth/experiments/experiments.hpp"
#include "tilth/experiments/pile_measurement.hpp"

namespace ex = tilth::experiments;
using tilth::Vec3;

namespace {

ex::ResolvedParameters resolve(const std::string& experiment, const ex::ParameterSet& set = {}) {
  return ex::resolve_parameters(experiment, set);
}

// The ParameterError message resolving `set` gives; "" when it resolves.
std::string refusal(const std::string& experiment, const ex::ParameterSet& set) {
  try {
    (void)resolve(experiment, set);
  } catch (const ex::ParameterError& error) {
    return error.what();
  }
  return "";
}

// The settings of a campaign file, as the campaign runner hands them over ("key=value").
ex::ParameterSet settings(std::initializer_list<const char*> assignments) {
  ex::ParameterSet set;
  for (const char* a : assignments) set.assign(a);
  return set;
}

ex::RunOptions quiet() {
  ex::RunOptions options;
  options.plugins = tilth::testing::build_tree_plugins();
  return options;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Stops a run after `limit` steps (by throwing Stopped), noting how many spheres it held and
// whether every centre lay inside the world box at every step.
struct Stopped {};
class StopAfter : public tilth::Observer {
 public:
  explicit StopAfter(std::uint64_t limit) : limit_(limit) {}
  void on_step(const tilth::Simulation& simulation) override {
    const auto& particles = simulation.particles();
    held = particles.size();
    if (const auto& box = simulation.settings().domain)
      for (std::size_t k = 0; k < particles.size(); ++k)
        inside = inside && (particles.position[k].array() >= box->first.array()).all() &&
                 (particles.position[k].array() <= box->second.array()).all();
    if (++steps_ == limit_) throw Stopped{};
  }
  std::size_t held = 0;  // spheres at the latest step
  bool inside = true;

 private:
  std::uint64_t limit_;
  std::uint64_t steps_ = 0;
};

}  // namespace

TEST_SUITE("experiments") {
  TEST_CASE("checks: every configuration the repository runs still resolves") {
    // Sizes: the defaults, and the scales of the campaigns and tests (a slope lump below scale
    // 0.2 is too narrow for its 3 mm spheres, as before).
    const std::vector<std::pair<const char*, std::vector<double>>> scales = {
        {"repose-funnel", {1.0, 0.5, 0.25, 0.2, 0.125, 0.1}},
        {"rod-drop", {1.0, 0.5, 0.25, 0.2, 0.125, 0.1}},
        {"slope-friction", {1.0, 0.5, 0.25, 0.2}}};
    for (const auto& [name, list] : scales)
      for (double scale : list) {
        CAPTURE(name);
        CAPTURE(scale);
        CHECK(refusal(name, ex::ParameterSet().set("scale", scale)) == "");
      }
    // The psd effect of the diagnosis at its widest (size_spread 0.5 on 3 mm spheres).
    const char* psd = "sieve_classes=0.0015:0.0025:0.25;0.0025:0.0035:0.5;0.0035:0.0045:0.25";
    const std::vector<std::pair<const char*, ex::ParameterSet>> used = {
        // examples/calibration/campaigns/diagnosis_dem_small.yaml, with the effects at their widest
        {"repose-funnel", settings({"funnel_top_diameter=0.05", "funnel_outlet_diameter=0.022", "plate_size=0.15", "max_time=3",
                                    "particles=500", "outlet_height=0.03"})},
        {"repose-funnel", settings({"funnel_top_diameter=0.05", "funnel_outlet_diameter=0.022", "plate_size=0.15", "max_time=3",
                                    "particles=1000", "outlet_height=0.04", "base_roughness=0.6"})},
        {"repose-funnel", settings({"funnel_top_diameter=0.05", "funnel_outlet_diameter=0.022", "plate_size=0.15", "max_time=3",
                                    "particles=1000", "outlet_height=0.04", "size_distribution=sieve", psd})},
        {"rod-drop", settings({"container_diameter=0.035", "bed_depth=0.025", "drop_height=0.05"})},
        {"rod-drop", settings({"container_diameter=0.035", "bed_depth=0.025", "drop_height=0.15", "base_roughness=0.6"})},
        {"rod-drop", settings({"container_diameter=0.035", "bed_depth=0.025", "drop_height=0.15", "size_distribution=sieve", psd})},
        {"slope-friction", settings({"scale=0.5", "tilt_rate=10", "initial_angle=8", "base_roughness=0.6"})},
        {"slope-friction", settings({"scale=0.5", "tilt_rate=10", "initial_angle=8", "size_distribution=sieve", psd})},
        // diagnosis_paper.yaml, paper_full.yaml
        {"repose-funnel", settings({"particles=1500"})},
        {"rod-drop", settings({"scale=0.25", "drop_height=0.15"})},
        {"slope-friction", settings({"tilt_rate=4", "initial_angle=6"})},
        // paper_small.yaml
        {"repose-funnel", settings({"particles=800", "particle_radius=0.0025", "funnel_outlet_diameter=0.035", "generation_rate=8000",
                                    "rest_speed=0.03", "max_time=3", "toe_exclusion_height=0.0025"})},
        // tests/calibration/data: diagnosis_dem_tiny.yaml, tiny_campaign.yaml
        {"repose-funnel", settings({"particles=500", "toe_exclusion_height=0.002"})},
        {"slope-friction", settings({"lump_particles=40", "tilt_rate=6", "initial_angle=8", "surface_energy=0"})},
        {"repose-funnel", settings({"particles=300", "particle_radius=0.003", "funnel_outlet_diameter=0.04", "generation_rate=30000",
                                    "rest_speed=0.05", "max_time=1.0", "outlet_height=0.06", "toe_exclusion_height=0.002"})},
        {"rod-drop", settings({"scale=0.1", "particle_radius=0.0025"})},
        // tests/experiments
        {"repose-funnel", settings({"particles=800", "outlet_height=0.03", "generation_rate=20000"})},
        {"repose-funnel", settings({"particles=10", "outlet_height=0.03", "generation_rate=20000", "base_roughness=0.5", "max_time=1"})},
        {"rod-drop", settings({"scale=0.05", "container_diameter=0.025", "base_roughness=0.5"})},
        {"slope-friction", settings({"lump_particles=30", "initial_angle=20", "max_angle=22", "tilt_rate=20"})},
    };
    for (const auto& [name, set] : used) {
      CAPTURE(name);
      CHECK(refusal(name, set) == "");
    }
  }

  TEST_CASE("checks, repose-funnel: max_time must leave the source time to create every sphere and the last one to fall out") {
    // 24,000 spheres at 2,000 per second take 12 s; the last needs sqrt(h / g) more to leave the
    // funnel's creation zone (h = 52 mm: 0.073 s).
    const std::string short_run = refusal("repose-funnel", ex::ParameterSet().set("max_time", 10.0));
    CAPTURE(short_run);
    for (const char* part : {"max_time (10 s)", "particles (24000)", "generation_rate (2000 1/s)", "12.07"}) CHECK(contains(short_run, part));
    CHECK(refusal("repose-funnel", ex::ParameterSet().set("max_time", 12.0)) != "");
    CHECK(refusal("repose-funnel", ex::ParameterSet().set("max_time", 12.1)) == "");
    // The paper's 18 s at twice the paper's pile: refused, with the remedy.
    const std::string twice = refusal("repose-funnel", ex::ParameterSet().set("scale", 2.0));
    CHECK(contains(twice, "particles (48000)"));
    CHECK(contains(twice, "raise max_time"));
    CHECK(refusal("repose-funnel", ex::ParameterSet().set("scale", 2.0).set("generation_rate", 4000.0)) == "");
  }

  TEST_CASE("checks, repose-funnel: a rough base needs room for its glued disc on the plate") {
    // A small funnel over a 30 mm plate: the glued disc's centres would lie within
    // 15 mm - 20 mm < 0 of the axis.
    const auto small = ex::ParameterSet().set("plate_size", 0.03).set("funnel_top_diameter", 0.025).set("funnel_half_angle", 5.0);
    CHECK(refusal("repose-funnel", small) == "");  // smooth: no disc
    auto rough = small;
    rough.set("base_roughness", 0.5).set("base_roughness_radius", 0.02);
    const std::string e = refusal("repose-funnel", rough);
    CAPTURE(e);
    for (const char* part : {"plate_size (0.03 m)", "base_roughness_radius (0.02 m)", "plate_size / 2 (0.015 m)"}) CHECK(contains(e, part));
    rough.set("base_roughness_radius", 0.014);  // a disc 1 mm in radius: no sphere of 14 mm is laid on it
    CHECK(contains(refusal("repose-funnel", rough), "reaches 0.001 m from the axis"));
    rough.set("base_roughness_radius", 0.004);
    CHECK(refusal("repose-funnel", rough) == "");
  }

  TEST_CASE("checks, repose-funnel: a toe exclusion above any fit window is refused before the run, by key") {
    // No pile below a 100 mm outlet is taller than 100 mm plus a sphere radius.
    const std::string e = refusal("repose-funnel", ex::ParameterSet().set("toe_exclusion_height", 0.1));
    CAPTURE(e);
    for (const char* part : {"toe_exclusion_height (0.1 m)", "fit_window_high (0.9)", "outlet_height (0.1 m)"}) CHECK(contains(e, part));
    CHECK(refusal("repose-funnel", ex::ParameterSet().set("toe_exclusion_height", 0.08)) == "");
    CHECK(refusal("repose-funnel", ex::ParameterSet().set("toe_exclusion_height", 0.08).set("fit_window_high", 0.7)) != "");
  }

  TEST_CASE("checks, repose-funnel: a pile lower than the toe exclusion allows is reported by key") {
    // 300 spheres from a 30 mm outlet make a pile about 9 mm high: 20 mm of toe exclusion leave
    // no fit window. (The derivation cannot know the pile's height; the run can.)
    const auto set =
        ex::ParameterSet().set("particles", 300.0).set("outlet_height", 0.03).set("generation_rate", 20000.0).set("toe_exclusion_height", 0.02);
    CHECK_THROWS_WITH_AS(ex::run_experiment("repose-funnel", set, 2, quiet()),
                         doctest::Contains("is empty: lower toe_exclusion_height (0.02 m) below"), tilth::Error);
  }

  TEST_CASE("checks, repose-funnel: the bulk-density core must stay inside the cone") {
    // On a cone of base radius R and height H the core cylinder's rim (radius fR R) meets the
    // flank at (1 - fR) H: a top fraction fT above 1 - fR counts air as pile.
    const std::string e = refusal("repose-funnel", ex::ParameterSet().set("core_radius_fraction", 0.6).set("core_top_fraction", 0.5));
    CAPTURE(e);
    for (const char* part : {"core_radius_fraction (0.6)", "core_top_fraction (0.5)"}) CHECK(contains(e, part));
    CHECK(refusal("repose-funnel", ex::ParameterSet().set("core_radius_fraction", 0.3).set("core_top_fraction", 0.7)) == "");
    CHECK(refusal("repose-funnel", ex::ParameterSet().set("core_radius_fraction", 0.7).set("core_top_fraction", 0.3)) == "");
    // The operator itself refuses it too.
    ex::SimulatedPileOptions options;
    options.core_radius_fraction = 0.8;
    options.core_top_fraction = 0.5;
    CHECK_THROWS_WITH_AS((void)ex::measure_simulated_pile(std::vector<Vec3>{Vec3(0.0, 0.0, 1e-3)}, std::vector<double>{1e-3}, options),
                         doctest::Contains("core_radius_fraction + core_top_fraction"), tilth::Error);
  }

  TEST_CASE("checks, rod-drop: surface_radius must hold the columns around the axis and stay off the wall") {
    // 1.5 mm spheres: the columns are 3 mm wide; below about one diameter there are none or few.
    const std::string small = refusal("rod-drop", ex::ParameterSet().set("surface_radius", 0.003));
    CAPTURE(small);
    CHECK(contains(small, "surface_radius (0.003 m)"));
    CHECK(contains(small, "0.00315"));
    CHECK(refusal("rod-drop", ex::ParameterSet().set("surface_radius", 0.004)) == "");
    // The surface circle is fixed (10 mm) while the container shrinks with scale^(1/3): at
    // scale 0.05 the container's radius is 11.05 mm, less a sphere radius 9.55 mm.
    const std::string wall = refusal("rod-drop", ex::ParameterSet().set("scale", 0.05));
    CAPTURE(wall);
    for (const char* part : {"surface_radius (0.01 m)", "container_diameter (0.0221", "0.00955"}) CHECK(contains(wall, part));
    CHECK(refusal("rod-drop", ex::ParameterSet().set("scale", 0.05).set("surface_radius", 0.009)) == "");
    CHECK(refusal("rod-drop", ex::ParameterSet().set("surface_radius", 0.029)) != "");
  }

  TEST_CASE("checks, rod-drop: a drop height that would start the rod's tip inside a grain is refused") {
    // A small bed (about 140 spheres): 0.1 mm above the mean surface is below the top of the
    // highest grain under the rod.
    const auto set = ex::ParameterSet()
                         .set("container_diameter", 0.02)
                         .set("bed_depth", 0.01)
                         .set("surface_radius", 0.006)
                         .set("drop_height", 1e-4);
    CHECK_THROWS_WITH_AS(ex::run_experiment("rod-drop", set, 1, quiet()), doctest::Contains("drop_height (0.0001 m)"), tilth::Error);
  }

  TEST_CASE("checks, slope-friction: a lump poured taller than the plate's world keeps every sphere") {
    // 1000 spheres of 1.5 mm in the default 18 mm mould: a cloud 0.33 m high, above the world
    // box the tilting plate needs (0.27 m); the box is raised over it.
    auto watch = std::make_shared<StopAfter>(400);
    ex::RunOptions options = quiet();
    options.observers.push_back(watch);
    CHECK_THROWS_AS(ex::run_experiment("slope-friction", ex::ParameterSet().set("lump_particles", 1000.0), 1, options), Stopped);
    CHECK(watch->held == 1000);
    CHECK(watch->inside);
  }
}
