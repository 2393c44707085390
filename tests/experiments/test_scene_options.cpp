// SPDX-License-Identifier: MIT
// The scene options of the gap diagnosis' candidate effects (soil_model.hpp, base_roughness.hpp):
// their keys resolve and refuse bad values, at their defaults nothing changes (observables and
// scene hashes), each contact-model option reaches its plugin, and a rough base is laid as asked,
// stays on its surface (the tilting plate included) and is left out of every measurement.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string_view>

#include "support/contact_probe.hpp"
#include "tilth/experiments/base_roughness.hpp"
#include "tilth/experiments/experiments.hpp"
#include "tilth/experiments/soil_model.hpp"

namespace ex = tilth::experiments;
using tilth::Vec3;

namespace {

constexpr double pi = std::numbers::pi;
const char* const experiments[] = {"repose-funnel", "rod-drop", "slope-friction"};

ex::ResolvedParameters resolve(const std::string& experiment, const ex::ParameterSet& set = {}) {
  return ex::resolve_parameters(experiment, set);
}

ex::RunOptions quiet() {
  ex::RunOptions options;
  options.plugins = tilth::testing::build_tree_plugins();
  return options;
}

std::string file_text(const ex::ExperimentResult& result) {
  ex::ObservableFile file;
  file.records.push_back(result.record);
  return ex::format_observable_file(file);
}

// The value a Parameters object hands a plugin under `name`, as text ("" when absent).
std::string passed(const tilth::Parameters& parameters, std::string_view name) {
  const tilth::abi::ParameterList list = parameters.view();
  for (std::size_t k = 0; k < list.number_count; ++k)
    if (name == list.numbers[k].name) return ex::format_value(list.numbers[k].value);
  for (std::size_t k = 0; k < list.text_count; ++k)
    if (name == list.texts[k].name) return list.texts[k].value;
  return "";
}

std::size_t passed_count(const tilth::Parameters& parameters) {
  const tilth::abi::ParameterList list = parameters.view();
  return list.number_count + list.text_count;
}

const ex::Value* option(const std::vector<ex::ModelOption>& options, const std::string& name) {
  for (const auto& [key, value] : options)
    if (key == name) return &value;
  return nullptr;
}

std::string note_with(const ex::ExperimentResult& result, std::string_view text) {
  for (const auto& note : result.notes)
    if (note.find(text) != std::string::npos) return note;
  return "";
}

// Watches the glued spheres of every world it is attached to, in the frame of the geometry body
// `surface` (the one they are glued to): how far any moves relative to it from the first step
// on, how far any sits off the surface, the closest two, and how far the surface turned.
class GluedWatch : public tilth::Observer {
 public:
  explicit GluedWatch(std::string surface) : surface_(std::move(surface)) {}
  void on_start(const tilth::Simulation&) override {
    first_.clear();
    ++worlds;
  }
  void on_step(const tilth::Simulation& simulation) override {
    const tilth::GeometryBody& body = simulation.geometry()[simulation.geometry_id(surface_)];
    const auto& p = simulation.particles();
    const bool first_step = first_.empty();
    std::vector<Vec3> layer;
    free_spheres = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (!ex::is_glued(p, k)) {
        ++free_spheres;
        continue;
      }
      const Vec3 local = body.to_local(p.position[k]);
      const auto [entry, fresh] = first_.emplace(p.id[k], local);
      if (!fresh) drift = std::max(drift, (local - entry->second).norm());
      off_surface = std::max(off_surface, std::fabs(local.z() - p.radius[k]));
      spin = std::max(spin, (p.angular_velocity[k] - body.angular_velocity).norm());
      if (first_step) layer.push_back(local), radius = p.radius[k];
    }
    if (first_step) {
      glued = layer.size();
      for (std::size_t a = 0; a < layer.size(); ++a)
        for (std::size_t b = a + 1; b < layer.size(); ++b) closest = std::min(closest, (layer[a] - layer[b]).norm());
    }
    tilt = std::max(tilt, std::acos(std::clamp(body.direction_to_world(Vec3::UnitZ()).z(), -1.0, 1.0)) * 180.0 / pi);
    ++steps;
  }

  int worlds = 0;
  std::size_t glued = 0;   // in the latest world, at its first step
  std::size_t free_spheres = 0;  // spheres not glued, at the latest step
  std::uint64_t steps = 0;
  double drift = 0.0;        // m, largest move of a glued sphere relative to the surface
  double off_surface = 0.0;  // m, largest |height of a centre above the surface - its radius|
  double spin = 0.0;         // rad/s, largest spin relative to the surface
  double closest = std::numeric_limits<double>::infinity();  // m, between two glued centres
  double radius = 0.0;       // m, of the glued spheres
  double tilt = 0.0;         // deg, the surface's largest angle from level

 private:
  std::string surface_;
  std::map<tilth::ParticleId, Vec3> first_;
};

}  // namespace

TEST_SUITE("experiments") {
  TEST_CASE("scene options: every experiment lists the keys with their defaults, units and ranges") {
    for (const char* name : experiments) {
      CAPTURE(name);
      const auto p = resolve(name);
      CHECK(p.text("rolling_model") == "constant");
      CHECK(p.number("rolling_stiffness_factor") == 2.25);
      CHECK(p.number("rolling_damping_ratio") == 0.3);
      CHECK(p.number("plasticity_ratio") == 0.0);
      CHECK(p.number("liquid_bridge_volume_ratio") == 0.0);
      CHECK(p.number("liquid_surface_tension") == 0.072);
      CHECK(p.number("liquid_contact_angle") == 0.0);
      CHECK(p.text("liquid_bridges_to_walls") == "no");
      CHECK(p.number("base_roughness") == 0.0);
      CHECK(p.number("base_roughness_radius") == 1.5e-3);  // the mean sphere radius
      const auto help = ex::describe_parameters(ex::experiment_definition(name).parameters());
      for (const char* text : {"0 <= base_roughness <= 0.9", "0 < base_roughness_radius <= 0.025 m", "rolling_model is one of: constant, epsd",
                               "0 < rolling_stiffness_factor <= 100", "0 <= rolling_damping_ratio <= 10", "0 <= plasticity_ratio < 1",
                               "0 <= liquid_bridge_volume_ratio <= 0.1", "0 < liquid_surface_tension <= 1 N/m",
                               "0 <= liquid_contact_angle < 90 deg", "liquid_bridges_to_walls is one of: no, yes",
                               "the mean soil sphere radius"})
        CHECK_MESSAGE(help.find(text) != std::string::npos, text);
    }
    // A sieve table: the glued spheres take the mean radius by number.
    const auto sieve = resolve("rod-drop", ex::ParameterSet().set("size_distribution", "sieve").set("sieve_classes", "0.002:0.002:0.5; 0.004:0.004:0.5"));
    CHECK(sieve.number("base_roughness_radius") == doctest::Approx((8.0 * 1e-3 + 2e-3) / 9.0));
    const auto given = resolve("slope-friction", ex::ParameterSet().set("base_roughness", 0.3).set("base_roughness_radius", 1e-3));
    CHECK(given.number("base_roughness_radius") == 1e-3);
    // The funnel's toe exclusion starts where the pile stands: on the glued layer of a rough
    // base, one glued diameter above the plate.
    CHECK(resolve("repose-funnel", {}).number("toe_exclusion_height") == doctest::Approx(4.0 * 1.5e-3));
    const auto rough = resolve("repose-funnel", ex::ParameterSet().set("base_roughness", 0.3).set("base_roughness_radius", 1e-3));
    CHECK(rough.number("toe_exclusion_height") == doctest::Approx(2.0 * 1e-3 + 4.0 * 1.5e-3));
    const auto set_by_hand = resolve("repose-funnel", ex::ParameterSet().set("base_roughness", 0.3).set("toe_exclusion_height", 0.002));
    CHECK(set_by_hand.number("toe_exclusion_height") == 0.002);
  }

  TEST_CASE("scene options: bad values and options without their option are refused, naming the key") {
    const auto refuses = [](const char* experiment, const ex::ParameterSet& set, const char* message) {
      CAPTURE(message);
      CHECK_THROWS_WITH_AS(resolve(experiment, set), doctest::Contains(message), ex::ParameterError);
    };
    refuses("repose-funnel", ex::ParameterSet().set("rolling_damping_ratio", 0.5),
            "rolling_damping_ratio applies only with rolling_model=epsd (rolling_model is constant)");
    refuses("slope-friction", ex::ParameterSet().set("rolling_model", "constant").set("rolling_stiffness_factor", 2.0),
            "rolling_stiffness_factor applies only with rolling_model=epsd");
    refuses("rod-drop", ex::ParameterSet().set("rolling_model", "spring"), "'spring' is not a valid choice; valid: rolling_model is one of: constant, epsd");
    refuses("rod-drop", ex::ParameterSet().set("rolling_model", "epsd").set("rolling_stiffness_factor", 0.0),
            "rolling_stiffness_factor: 0 is out of range; valid: 0 < rolling_stiffness_factor <= 100");
    refuses("rod-drop", ex::ParameterSet().set("rolling_model", "epsd").set("rolling_damping_ratio", -0.1), "valid: 0 <= rolling_damping_ratio <= 10");
    refuses("repose-funnel", ex::ParameterSet().set("plasticity_ratio", 1.0), "plasticity_ratio: 1 is out of range; valid: 0 <= plasticity_ratio < 1");
    refuses("repose-funnel", ex::ParameterSet().set("liquid_bridge_volume_ratio", 0.2), "valid: 0 <= liquid_bridge_volume_ratio <= 0.1");
    refuses("repose-funnel", ex::ParameterSet().set("liquid_bridge_volume_ratio", 0.01).set("liquid_contact_angle", 90.0),
            "valid: 0 <= liquid_contact_angle < 90 deg");
    refuses("repose-funnel", ex::ParameterSet().set("liquid_bridge_volume_ratio", 0.01).set("liquid_surface_tension", 0.0),
            "valid: 0 < liquid_surface_tension <= 1 N/m");
    refuses("rod-drop", ex::ParameterSet().set("liquid_surface_tension", 0.05),
            "liquid_surface_tension applies only with liquid bridges (liquid_bridge_volume_ratio is 0)");
    refuses("rod-drop", ex::ParameterSet().set("liquid_bridges_to_walls", "yes"), "liquid_bridges_to_walls applies only with liquid bridges");
    refuses("rod-drop", ex::ParameterSet().set("liquid_bridge_volume_ratio", 0.01).set("liquid_bridges_to_walls", "maybe"),
            "valid: liquid_bridges_to_walls is one of: no, yes");
    refuses("repose-funnel", ex::ParameterSet().set("base_roughness", 1.5), "base_roughness: 1.5 is out of range; valid: 0 <= base_roughness <= 0.9");
    refuses("slope-friction", ex::ParameterSet().set("base_roughness", "rough"), "base_roughness: expected a number, got 'rough'");
    refuses("slope-friction", ex::ParameterSet().set("base_roughness_radius", 1e-3),
            "base_roughness_radius applies only to a rough base (base_roughness is 0)");
    refuses("rod-drop", ex::ParameterSet().set("base_roughness", 0.2).set("base_roughness_radius", 0.03),
            "valid: 0 < base_roughness_radius <= 0.025 m");
  }

  TEST_CASE("scene options: the scene hash takes an option only where it has an effect") {
    // Pinned: the hash of this scene before the scene options existed. The options at their
    // defaults leave it alone, so a campaign store's runs stay valid. (A change that is meant to
    // give existing scenes new hashes updates this line.)
    const auto base = resolve("rod-drop", ex::ParameterSet().set("scale", 0.05).set("container_diameter", 0.025));
    CHECK(ex::scene_hash(base) == "fnv1a64:7fc7bcab55ad9d9d");
    const auto spelled_out = resolve("rod-drop", ex::ParameterSet()
                                                     .set("scale", 0.05)
                                                     .set("container_diameter", 0.025)
                                                     .set("rolling_model", "constant")
                                                     .set("plasticity_ratio", 0.0)
                                                     .set("liquid_bridge_volume_ratio", 0.0)
                                                     .set("base_roughness", 0.0));
    CHECK(ex::scene_hash(spelled_out) == ex::scene_hash(base));
    const auto with = [&](ex::ParameterSet set) {
      return ex::scene_hash(resolve("rod-drop", set.set("scale", 0.05).set("container_diameter", 0.025)));
    };
    const std::string hashes[] = {
        with(ex::ParameterSet().set("rolling_model", "epsd")),
        with(ex::ParameterSet().set("rolling_model", "epsd").set("rolling_stiffness_factor", 3.0)),
        with(ex::ParameterSet().set("rolling_model", "epsd").set("rolling_damping_ratio", 0.5)),
        with(ex::ParameterSet().set("plasticity_ratio", 0.2)),
        with(ex::ParameterSet().set("liquid_bridge_volume_ratio", 0.01)),
        with(ex::ParameterSet().set("liquid_bridge_volume_ratio", 0.01).set("liquid_surface_tension", 0.05)),
        with(ex::ParameterSet().set("liquid_bridge_volume_ratio", 0.01).set("liquid_contact_angle", 20.0)),
        with(ex::ParameterSet().set("liquid_bridge_volume_ratio", 0.01).set("liquid_bridges_to_walls", "yes")),
        with(ex::ParameterSet().set("base_roughness", 0.3)),
        with(ex::ParameterSet().set("base_roughness", 0.3).set("base_roughness_radius", 1e-3)),
        ex::scene_hash(base),
    };
    for (std::size_t a = 0; a < std::size(hashes); ++a)
      for (std::size_t b = a + 1; b < std::size(hashes); ++b) CHECK_MESSAGE(hashes[a] != hashes[b], a << " vs " << b);
  }

  TEST_CASE("scene options: each contact-model option is handed to its plugin, only when asked for") {
    const auto soil_soil = [](const ex::ParameterSet& set) { return ex::soil_soil_model_options(resolve("repose-funnel", set)); };
    const auto soil_wall = [](const ex::ParameterSet& set) { return ex::soil_wall_model_options(resolve("repose-funnel", set)); };
    CHECK(soil_soil({}).empty());
    CHECK(soil_wall({}).empty());

    const auto epsd = ex::ParameterSet().set("rolling_model", "epsd").set("rolling_damping_ratio", 0.25);
    for (const auto& options : {soil_soil(epsd), soil_wall(epsd)}) {
      REQUIRE(options.size() == 3);
      CHECK(std::get<std::string>(*option(options, "rolling_model")) == "epsd");
      CHECK(std::get<double>(*option(options, "rolling_stiffness_factor")) == 2.25);  // passed at its default too
      CHECK(std::get<double>(*option(options, "rolling_damping_ratio")) == 0.25);
    }
    const auto plastic = ex::ParameterSet().set("plasticity_ratio", 0.3);
    REQUIRE(soil_soil(plastic).size() == 1);
    CHECK(std::get<double>(*option(soil_soil(plastic), "plasticity_ratio")) == 0.3);
    CHECK(soil_wall(plastic).empty());  // soil-soil only

    const auto wet = ex::ParameterSet().set("liquid_bridge_volume_ratio", 0.02).set("liquid_contact_angle", 30.0);
    const auto liquid = soil_soil(wet);
    REQUIRE(liquid.size() == 3);
    CHECK(std::get<double>(*option(liquid, "liquid_bridge_volume_ratio")) == 0.02);
    CHECK(std::get<double>(*option(liquid, "surface_tension")) == 0.072);
    CHECK(std::get<double>(*option(liquid, "liquid_contact_angle")) == doctest::Approx(pi / 6.0));  // rad
    CHECK(soil_wall(wet).empty());  // walls only when the wall plugin takes bridges
    auto wet_walls = wet;
    wet_walls.set("liquid_bridges_to_walls", "yes");
    CHECK(soil_wall(wet_walls).size() == 3);
    CHECK(std::get<double>(*option(soil_wall(wet_walls), "surface_tension")) == 0.072);

    // Through the core to the plugin: either the plugin takes the option (and the interaction
    // was given it), or it refuses it by name, which it can only do if it received it. The
    // check holds before the plugins support an option and after.
    auto host = tilth::testing::build_tree_plugins();
    const ex::ParameterSet cases[] = {epsd, plastic, wet, wet_walls};
    for (const auto& set : cases) {
      const auto p = resolve("repose-funnel", set);
      std::vector<ex::ModelOption> sent = ex::soil_soil_model_options(p);
      for (const auto& o : ex::soil_wall_model_options(p)) sent.push_back(o);
      try {
        const ex::SoilWorld world = ex::make_soil_world(p, host);
        REQUIRE(world.interactions.size() == 2);
        for (const auto& use : world.interactions) {
          const auto expected = use.model == "jkr" ? ex::soil_soil_model_options(p) : ex::soil_wall_model_options(p);
          for (const auto& [name, value] : expected) CHECK_MESSAGE(passed(use.parameters, name) == ex::format_value(value), use.materials << " " << name);
        }
      } catch (const tilth::Error& error) {
        const std::string what = error.what();
        bool named = false;
        for (const auto& o : sent) named = named || what.find("unknown parameter '" + o.first + "'") != std::string::npos;
        CHECK_MESSAGE(named, what);
      }
    }

    // At the defaults the plugins get exactly the paper's model; a forming tool none of the options.
    ex::SoilWorld plain = ex::make_soil_world(resolve("slope-friction"), host);
    REQUIRE(plain.interactions.size() == 2);
    CHECK(passed_count(plain.interactions[0].parameters) == 4);  // restitution, friction, rolling_friction, surface_energy
    CHECK(passed(plain.interactions[0].parameters, "surface_energy") == "0.4");
    CHECK(passed_count(plain.interactions[1].parameters) == 3);
    plain.wall_options = {{"rolling_model", std::string("epsd")}};  // as if asked for; the mould must not get it
    (void)plain.add_wall_material({"mould", 7865.0, 7.9e10, 0.3}, 0.5, 0.0, 0.0, ex::WallOptions::plain);
    CHECK(passed(plain.interactions.back().parameters, "rolling_model").empty());
  }

  TEST_CASE("base roughness: the layer has the coverage asked for, no overlaps, every sphere on the surface") {
    const double r = 1.5e-3;
    for (const double coverage : {0.02, 0.1, 0.3, 0.5, 0.7, 0.85, 0.9}) {
      for (const auto& patch : {ex::BasePatch::disc(0.05), ex::BasePatch::rectangle(-0.018, 0.018, -0.036, 0.018)}) {
        CAPTURE(coverage);
        CAPTURE(patch.area());
        const auto layout = ex::rough_base_layout(patch, coverage, r, 11);
        REQUIRE(layout.target > 0);
        CHECK(layout.target == static_cast<std::size_t>(std::llround(coverage * patch.area() / (pi * r * r))));
        // Exact below about 0.85; at 0.9 the densest lattice loses a little to the patch's edge.
        CHECK(static_cast<double>(layout.centres.size()) >= (coverage < 0.86 ? 1.0 : 0.95) * static_cast<double>(layout.target));
        CHECK(layout.centres.size() <= layout.target);
        CHECK(layout.coverage() == doctest::Approx(coverage).epsilon(coverage < 0.86 ? 0.03 : 0.06));
        double closest = std::numeric_limits<double>::infinity();
        for (std::size_t a = 0; a < layout.centres.size(); ++a) {
          CHECK(layout.centres[a].z() == r);  // sits on the surface
          CHECK(patch.contains(layout.centres[a].x(), layout.centres[a].y()));
          for (std::size_t b = a + 1; b < layout.centres.size(); ++b) closest = std::min(closest, (layout.centres[a] - layout.centres[b]).norm());
        }
        CHECK(closest >= 2.0 * r);
      }
    }
    // Seeded: the same seed, the same layer; another seed, another.
    const auto a = ex::rough_base_layout(ex::BasePatch::disc(0.03), 0.4, r, 5), b = ex::rough_base_layout(ex::BasePatch::disc(0.03), 0.4, r, 5);
    const auto c = ex::rough_base_layout(ex::BasePatch::disc(0.03), 0.4, r, 6);
    REQUIRE(a.centres.size() == b.centres.size());
    for (std::size_t k = 0; k < a.centres.size(); ++k) CHECK(a.centres[k] == b.centres[k]);
    CHECK(a.centres.front() != c.centres.front());
    CHECK(ex::rough_base_layout(ex::BasePatch::disc(0.03), 0.0, r, 5).centres.empty());
  }

  TEST_CASE("scene options at their defaults change nothing, bit for bit") {
    // The same tiny scenes with and without the keys spelled out at their defaults.
    const auto funnel = ex::ParameterSet().set("particles", 300.0).set("outlet_height", 0.03).set("generation_rate", 20000.0);
    auto funnel_spelled = funnel;
    funnel_spelled.set("rolling_model", "constant").set("plasticity_ratio", 0.0).set("liquid_bridge_volume_ratio", 0.0).set("base_roughness", 0.0);
    const auto a = ex::run_experiment("repose-funnel", funnel, 2, quiet());
    const auto b = ex::run_experiment("repose-funnel", funnel_spelled, 2, quiet());
    CHECK(file_text(a) == file_text(b));
    CHECK(a.record.run->particles == 300);
    CHECK(note_with(a, "base_roughness").empty());

    const auto slope = ex::ParameterSet().set("lump_particles", 40.0).set("initial_angle", 15.0).set("tilt_rate", 10.0).set("steel_rolling_friction", 0.4);
    auto slope_spelled = slope;
    slope_spelled.set("rolling_model", "constant").set("plasticity_ratio", 0.0).set("liquid_bridge_volume_ratio", 0.0).set("base_roughness", 0.0);
    const auto c = ex::run_experiment("slope-friction", slope, 2, quiet());
    const auto d = ex::run_experiment("slope-friction", slope_spelled, 2, quiet());
    CHECK(file_text(c) == file_text(d));
  }

  TEST_CASE("base roughness, repose-funnel: the glued disc stays put and is not pile") {
    // A pile of 300 spheres on a half-covered base, beside the same pile on the smooth plate.
    const auto set = ex::ParameterSet().set("particles", 300.0).set("outlet_height", 0.03).set("generation_rate", 20000.0);
    auto rough_set = set;
    rough_set.set("base_roughness", 0.5);
    auto watch = std::make_shared<GluedWatch>("base_plate");
    ex::RunOptions options = quiet();
    options.observers.push_back(watch);
    const auto rough = ex::run_experiment("repose-funnel", rough_set, 2, options);
    const auto smooth = ex::run_experiment("repose-funnel", set, 2, quiet());
    INFO(file_text(rough));
    MESSAGE("repose-funnel, 300 spheres: wall " << smooth.wall_seconds << " s smooth, " << rough.wall_seconds << " s with base_roughness 0.5 ("
                                                << watch->glued << " glued spheres); repose angle " << smooth.record.find("repose_angle")->estimate.value
                                                << " vs " << rough.record.find("repose_angle")->estimate.value << " deg");
    CHECK(rough.record.run->stop_reason == "at_rest");
    CHECK(rough.record.run->particles == 300);  // the glued spheres are not the experiment's
    CHECK(watch->free_spheres == 300);
    CHECK(watch->glued > 100);
    CHECK(note_with(rough, fmt::format("base_roughness: {} glued spheres", watch->glued)) != "");
    CHECK(watch->drift == 0.0);  // still: not moved at all
    CHECK(watch->spin == 0.0);
    CHECK(watch->off_surface < 1e-15);
    CHECK(watch->closest >= 2.0 * watch->radius);
    // The pile is measured without the layer: its height is that of free spheres (the layer alone
    // is one sphere high), and a rough base holds a small pile taller on a narrower footprint than
    // the smooth plate does. (Its angle is no test: 300 spheres on smooth steel spread a pancake
    // three spheres high whose fitted angle scatters by 15 deg from seed to seed; over seeds 2-7
    // the height is 9.3 +- 0.4 mm smooth against 14.9 +- 0.9 mm rough, the toe radius 31.9 +- 1.6
    // against 26.5 +- 0.9 mm.)
    CHECK(rough.record.find("pile_height")->estimate.value > 4.0 * 1.5e-3);
    CHECK(rough.record.find("pile_height")->estimate.value > 1.2 * smooth.record.find("pile_height")->estimate.value);
    CHECK(rough.record.find("pile_toe_radius")->estimate.value < smooth.record.find("pile_toe_radius")->estimate.value);

    // Ten free spheres on hundreds of glued ones: the measurement sees the ten only (too few to
    // fit, here), never the layer.
    auto few = rough_set;
    few.set("particles", 10.0).set("max_time", 1.0);
    CHECK_THROWS_WITH_AS(ex::run_experiment("repose-funnel", few, 2, quiet()), doctest::Contains("the pile of 10 spheres could not be measured"),
                         tilth::Error);
  }

  TEST_CASE("base roughness, slope-friction: the glued patch tilts with the plate and is never lump") {
    // Dry soil (no cohesion to the glued layer), rolling at the base held, tilting from 15 deg.
    const auto set = ex::ParameterSet()
                         .set("lump_particles", 40.0)
                         .set("initial_angle", 15.0)
                         .set("tilt_rate", 10.0)
                         .set("steel_rolling_friction", 0.4)
                         .set("surface_energy", 0.0);
    auto rough_set = set;
    rough_set.set("base_roughness", 0.5);
    auto watch = std::make_shared<GluedWatch>("plate");
    ex::RunOptions options = quiet();
    options.observers.push_back(watch);
    const auto rough = ex::run_experiment("slope-friction", rough_set, 2, options);
    const auto smooth = ex::run_experiment("slope-friction", set, 2, quiet());
    INFO(file_text(rough));
    const double rough_angle = rough.record.find("sliding_angle")->estimate.value, smooth_angle = smooth.record.find("sliding_angle")->estimate.value;
    MESSAGE("slope-friction, 40 spheres, dry: sliding at " << smooth_angle << " deg smooth, " << rough_angle << " deg on " << watch->glued
                                                           << " glued spheres; wall " << smooth.wall_seconds << " s vs " << rough.wall_seconds
                                                           << " s; largest drift off the plate " << watch->drift << " m");
    CHECK(watch->glued > 50);
    CHECK(note_with(rough, fmt::format("base_roughness: {} glued spheres", watch->glued)) != "");
    CHECK(watch->tilt > 20.0);          // the plate turned while it was watched ...
    CHECK(watch->drift < 1e-9);         // ... and the patch with it
    CHECK(watch->off_surface < 1e-9);
    CHECK(watch->spin < 1e-12);
    CHECK(watch->closest >= 2.0 * watch->radius);
    CHECK(rough.record.run->particles == watch->free_spheres);
    CHECK(rough.record.run->particles <= 40);
    CHECK(note_with(rough, "the sliding lump held only").empty());  // the lump is the 40, not the layer
    CHECK(rough_angle > smooth_angle + 2.0);  // a rough base holds the lump longer
  }

  TEST_CASE("base roughness, rod-drop: the floor layer stays put in both worlds and is left out of the bed") {
    const auto set = ex::ParameterSet().set("scale", 0.05).set("container_diameter", 0.025).set("base_roughness", 0.5);
    auto watch = std::make_shared<GluedWatch>("container");
    ex::RunOptions options = quiet();
    options.observers.push_back(watch);
    const auto result = ex::run_experiment("rod-drop", set, 3, options);
    INFO(file_text(result));
    CHECK(watch->worlds == 2);  // poured, then struck off: the same layer in each
    CHECK(watch->glued > 20);
    CHECK(note_with(result, fmt::format("base_roughness: {} glued spheres", watch->glued)) != "");
    CHECK(watch->drift == 0.0);
    CHECK(watch->off_surface < 1e-15);
    CHECK(watch->closest >= 2.0 * watch->radius);
    const auto parameters = resolve("rod-drop", set);
    const double bed = parameters.number("bed_depth");
    CHECK(result.record.find("bed_surface_height")->estimate.value == doctest::Approx(bed).epsilon(0.1));
    CHECK(result.record.find("insertion_depth")->estimate.value > 0.0);
    CHECK(result.record.run->particles == watch->free_spheres);  // the bed's spheres, not the layer's
    // The packing's slab starts two mean diameters above the glued layer's top, as it starts two
    // above a smooth floor.
    const double mean_radius = parameters.number("base_roughness_radius");  // its default
    const double layer_top = 2.0 * mean_radius;
    CHECK(layer_top == ex::base_top_height(parameters));
    CHECK(note_with(result, fmt::format("bed_packing_fraction: the bed between heights {:.4g} and", layer_top + 4.0 * mean_radius)) != "");
    CHECK(ex::base_top_height(resolve("rod-drop", ex::ParameterSet())) == 0.0);
    // Glued spheres twice the soil's radius: the slab starts two soil diameters above their top,
    // not above the plate (where it would reach into the layer's gaps).
    const auto coarse = ex::ParameterSet(set).set("base_roughness_radius", 3e-3).set("bed_depth", 0.035);
    const auto coarse_result = ex::run_experiment("rod-drop", coarse, 3, quiet());
    INFO(file_text(coarse_result));
    CHECK(ex::base_top_height(resolve("rod-drop", coarse)) == 6e-3);
    CHECK(note_with(coarse_result, fmt::format("bed_packing_fraction: the bed between heights {:.4g} and", 6e-3 + 4.0 * 1.5e-3)) != "");
  }
}
