// SPDX-License-Identifier: MIT
// Malformed scenes, each with the message it must give: file, line, column, key, expectation.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "support/contact_probe.hpp"
#include "tilth/error.hpp"
#include "tilth/scene.hpp"

namespace {

const std::string valid_scene = R"(seed: 3
simulation:
  gravity: [0, 0, -9.81]
  rayleigh_fraction: 0.19
stop:
  end_time: 0.01
materials:
  soil: {density: 2610, shear_modulus: 1.15e7, poisson_ratio: 0.41}
  steel: {density: 7865, shear_modulus: 7.9e10, poisson_ratio: 0.3}
interactions:
  - materials: [soil, soil]
    model: hertz_mindlin
    parameters: {restitution: 0.5, friction: 0.5, rolling_friction: 0.1}
  - materials: [soil, steel]
    model: hertz_mindlin
    parameters: {restitution: 0.5, friction: 0.4}
geometry:
  - name: floor
    kind: plane
    material: steel
particles:
  - material: soil
    count: 10
    radius: 1.5e-3
    region: {box: {min: [0, 0, 0.01], max: [0.02, 0.02, 0.03]}}
output:
  progress: false
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE_MESSAGE(at != std::string::npos, "test table is stale: '" << from << "' not in the scene");
  return text.replace(at, from.size(), to);
}

std::string scene_error(const std::string& text, const tilth::SceneOptions& options = {}) {
  tilth::SceneOptions with_plugins = options;
  with_plugins.plugins = tilth::testing::build_tree_plugins();
  try {
    (void)tilth::load_scene_text(text, "bad.yaml", TILTH_TEST_BINARY_DIR, with_plugins);
  } catch (const tilth::SceneError& error) {
    return error.what();
  }
  return "";
}

struct Malformed {
  const char* what;
  const char* from;
  const char* to;
  std::vector<const char*> message_parts;
};

}  // namespace

TEST_SUITE("scene") {
  TEST_CASE("the valid scene loads") {
    auto host = tilth::testing::build_tree_plugins();
    tilth::SceneOptions options;
    options.plugins = host;
    auto scene = tilth::load_scene_text(valid_scene, "good.yaml", TILTH_TEST_BINARY_DIR, options);
    CHECK(scene.seed == 3);
    CHECK(scene.simulation->time_step() == doctest::Approx(0.19 * 7.52e-5).epsilon(2e-3));
    CHECK(scene.simulation->geometry().size() == 1);
  }

  TEST_CASE("malformed scenes name file, line, column and key") {
    const std::vector<Malformed> table = {
        {"Poisson's ratio out of range", "poisson_ratio: 0.41}", "poisson_ratio: 0.7}",
         {"bad.yaml:8:", "materials.soil.poisson_ratio", "(-1, 0.5)", "0.7"}},
        {"negative density", "density: 2610", "density: -5", {"bad.yaml:8:", "materials.soil.density", "> 0"}},
        {"modulus not a number", "shear_modulus: 1.15e7", "shear_modulus: soft", {"materials.soil.shear_modulus", "expected a number", "soft"}},
        {"unknown top-level key", "seed: 3", "seed: 3\ngravity: [0, 0, -9.81]", {"bad.yaml:2:1", "gravity", "unknown key"}},
        {"unknown nested key", "rayleigh_fraction: 0.19", "rayleigh_fraction: 0.19\n  timestep: 1e-5",
         {"bad.yaml:5:", "simulation.timestep", "unknown key", "time_step"}},
        {"restitution out of (0, 1]", "restitution: 0.5, friction: 0.5,", "restitution: 1.5, friction: 0.5,",
         {"bad.yaml:13:", "interactions[0].parameters", "restitution", "1.5"}},
        {"unknown model lists the known", "model: hertz_mindlin\n    parameters: {restitution: 0.5, friction: 0.4}",
         "model: hertz\n    parameters: {restitution: 0.5, friction: 0.4}", {"bad.yaml:15:", "interactions[1].model", "unknown contact model 'hertz'", "hertz_mindlin"}},
        {"unknown model parameter", "friction: 0.4}", "friction: 0.4, cohesion: 2}", {"interactions[1].parameters", "unknown parameter 'cohesion'"}},
        {"unknown material in a pair", "materials: [soil, steel]", "materials: [soil, iron]",
         {"bad.yaml:14:", "interactions[1].materials[1]", "unknown material 'iron'", "soil, steel"}},
        {"a pair with one material", "materials: [soil, steel]", "materials: [soil]", {"interactions[1].materials", "two material names"}},
        // A pair the particles need but no interaction gives: named at the particles' material.
        {"missing pair model", "  - materials: [soil, steel]\n    model: hertz_mindlin\n    parameters: {restitution: 0.5, friction: 0.4}\n", "",
         {"bad.yaml:19:", "particles[0].material", "no interaction is defined between materials 'soil' and 'steel' (geometry 'floor')"}},
        {"missing pair of the particles with themselves", "materials: [soil, soil]", "materials: [steel, steel]",
         {"bad.yaml:22:", "particles[0].material", "'soil' and 'soil' (these particles touch one another)"}},
        {"no particle source", "particles:\n  - material: soil\n    count: 10\n    radius: 1.5e-3\n    region: {box: {min: [0, 0, 0.01], max: [0.02, 0.02, 0.03]}}\n",
         "particles: []\n", {"bad.yaml:21:", "key 'particles'", "no particle source"}},
        {"a second YAML document", "  progress: false\n", "  progress: false\n---\nseed: 4\n", {"bad.yaml:29:", "second YAML document"}},
        {"both region shapes", "region: {box:", "region: {cylinder: {centre: [0, 0, 0], radius: 0.01, z_min: 0, z_max: 0.02}, box:",
         {"particles[0].region", "one of 'box' or 'cylinder', not both"}},
        {"an infinite number", "gravity: [0, 0, -9.81]", "gravity: [0, 0, .inf]", {"bad.yaml:3:", "simulation.gravity[2]", "expected a finite number, got .inf"}},
        {"a count too large", "count: 10", "count: 1e18", {"particles[0].count", "in [0, 1e15]", "1e18"}},
        {"unknown geometry kind", "kind: plane", "kind: sphere", {"bad.yaml:19:", "geometry[0].kind", "unknown geometry kind 'sphere'", "cylinder"}},
        {"geometry parameter missing", "kind: plane", "kind: cylinder", {"geometry[0]", "missing parameter 'radius'"}},
        {"vector of the wrong length", "gravity: [0, 0, -9.81]", "gravity: [0, -9.81]", {"bad.yaml:3:", "simulation.gravity", "three numbers"}},
        {"negative radius", "radius: 1.5e-3", "radius: -1.5e-3", {"bad.yaml:24:", "particles[0].radius", "> 0"}},
        {"both radius and distribution", "radius: 1.5e-3", "radius: 1.5e-3\n    size_distribution: [{d_min: 1e-3, d_max: 2e-3, mass_fraction: 1}]",
         {"particles[0]", "exactly one of 'radius' or 'size_distribution'"}},
        {"inverted insertion box", "max: [0.02, 0.02, 0.03]", "max: [0.02, 0.02, 0.0]", {"particles[0].region.box", "max must exceed min"}},
        {"fractional count", "count: 10", "count: 10.5", {"particles[0].count", "whole number"}},
        {"no stop time", "end_time: 0.01", "max_speed: 0.01", {"bad.yaml:6:", "stop", "end_time or max_steps"}},
        {"not YAML", "seed: 3", "seed: [3", {"bad.yaml:", "not valid YAML"}},
        {"missing section", "materials:\n", "materialz:\n", {"bad.yaml:1:1", "missing key 'materials'"}},
        {"plugin file missing", "seed: 3", "seed: 3\nplugins: [no_such_plugin.so]", {"bad.yaml:2:", "plugins[0]", TILTH_TEST_BINARY_DIR "/no_such_plugin.so", "file not found"}},
        // yaml-cpp keeps both entries of a repeated key; the loader must not pick one silently.
        {"key repeated in a flow mapping", "density: 2610,", "density: 2610, density: 1000,",
         {"bad.yaml:8:25", "materials.soil.density", "given twice", "first at line 8, column 10"}},
        {"top-level section repeated", "  progress: false\n", "  progress: false\nparticles: []\n",
         {"bad.yaml:28:1", "key 'particles'", "given twice", "first at line 21"}},
        {"material defined twice", "  steel: {density: 7865", "  soil: {density: 7865", {"bad.yaml:9:3", "materials.soil", "given twice", "first at line 8"}},
        {"key repeated in a block mapping of a list item", "count: 10", "count: 10\n    count: 20",
         {"bad.yaml:24:5", "particles[0].count", "given twice", "first at line 23"}},
        {"model parameter repeated", "restitution: 0.5, friction: 0.4}", "restitution: 0.5, friction: 0.4, friction: 0.9}",
         {"bad.yaml:16:", "interactions[1].parameters.friction", "given twice"}},
        {"material pair repeated in the other order", "geometry:\n",
         "  - materials: [steel, soil]\n    model: hertz_mindlin\n    parameters: {restitution: 0.5, friction: 0.4}\ngeometry:\n",
         {"bad.yaml:17:", "interactions[2].materials", "[steel, soil] is given twice", "interactions[1].materials", "bad.yaml:14:"}},
        {"material pair repeated in the same order", "materials: [soil, steel]", "materials: [soil, soil]",
         {"bad.yaml:14:", "interactions[1].materials", "[soil, soil] is given twice", "interactions[0].materials", "bad.yaml:11:"}},
        {"list as a top-level key", "seed: 3", "seed: 3\n? [a, b]\n: 1", {"bad.yaml:2:3", "(top level)", "plain text"}},
        {"mapping as a material name", "materials:\n", "materials:\n  {clay: 1}: {density: 1}\n", {"bad.yaml:8:3", "key 'materials'", "plain text"}},
        // A model's parameter error points at the parameter (the mapping's position before).
        {"model parameter out of range", "restitution: 0.5, friction: 0.4}", "restitution: 0.5, friction: -0.4}",
         {"bad.yaml:16:46", "interactions[1].parameters.friction", "parameter 'friction': -0.4 is outside"}},
        {"model parameter unknown", "restitution: 0.5, friction: 0.4}", "restitution: 0.5, friction: 0.4, frction: 1}",
         {"bad.yaml:16:60", "interactions[1].parameters.frction", "unknown parameter 'frction'"}},
        {"model parameter missing", "restitution: 0.5, friction: 0.4}", "restitution: 0.5}",
         {"bad.yaml:16:17", "key 'interactions[1].parameters'", "missing parameter 'friction'"}},
        // A number given as a word or as true/false is named as such, not as missing.
        {"model parameter a word", "restitution: 0.5, friction: 0.4}", "restitution: 0.5, friction: abc}",
         {"bad.yaml:16:46", "interactions[1].parameters.friction", "parameter 'friction': expected a number, got 'abc'"}},
        {"model parameter true", "restitution: 0.5, friction: 0.4}", "restitution: 0.5, friction: true}",
         {"bad.yaml:16:46", "interactions[1].parameters.friction", "parameter 'friction': expected a number, got 'true'"}},
        {"geometry size true", "kind: plane", "kind: cylinder\n    parameters: {radius: true, height: 0.1}",
         {"bad.yaml:20:26", "geometry[0].parameters.radius", "parameter 'radius': expected a number, got 'true'"}},
        {"geometry flag a word", "kind: plane", "kind: cylinder\n    parameters: {radius: 0.1, height: 0.1, bottom: maybe}",
         {"bad.yaml:20:52", "geometry[0].parameters.bottom", "parameter 'bottom': expected true or false, got 'maybe'"}},
        {"geometry flag a number other than 0 or 1", "kind: plane", "kind: cylinder\n    parameters: {radius: 0.1, height: 0.1, top: 0.5}",
         {"geometry[0].parameters.top", "expected true or false, got 0.5"}},
        {"geometry parameter in block style", "kind: plane", "kind: cylinder\n    parameters:\n      radius: 0.1\n      height: -0.1",
         {"bad.yaml:22:15", "geometry[0].parameters.height", "parameter 'height': -0.1 is outside"}},
    };
    for (const auto& entry : table) {
      const std::string what = entry.what;
      CAPTURE(what);
      const std::string message = scene_error(replaced(valid_scene, entry.from, entry.to));
      CAPTURE(message);
      CHECK_FALSE(message.empty());
      for (const std::string part : entry.message_parts) {
        CAPTURE(part);
        CHECK(message.find(part) != std::string::npos);
      }
    }
  }

  TEST_CASE("--set overrides are applied, and wrong paths are named") {
    tilth::SceneOptions options;
    options.set = {"materials.soil.density=2700", "interactions.0.parameters.friction=0.3", "stop.end_time=0.02"};
    options.plugins = tilth::testing::build_tree_plugins();
    auto scene = tilth::load_scene_text(valid_scene, "good.yaml", TILTH_TEST_BINARY_DIR, options);
    CHECK(scene.simulation->materials()[0].density == 2700.0);
    CHECK(scene.stop.end_time == doctest::Approx(0.02));

    tilth::SceneOptions wrong;
    wrong.set = {"interactions.5.parameters.friction=0.3"};
    CHECK(scene_error(valid_scene, wrong).find("index 5 is beyond the list's 2 items") != std::string::npos);
    for (const std::string index : {"1abc", "-1", "+1", ""}) {  // read as 1 (or wrapped) before
      wrong.set = {"interactions." + index + ".parameters.friction=0.3"};
      CHECK(scene_error(valid_scene, wrong).find("'" + index + "' must be a list index") != std::string::npos);
    }
    wrong.set = {"materials.clay.density=2000"};
    CHECK(scene_error(valid_scene, wrong).find("the scene has no key 'materials.clay'") != std::string::npos);
    wrong.set = {"materials.soil.poisson_ratio=0.6"};
    CHECK(scene_error(valid_scene, wrong).find("materials.soil.poisson_ratio") != std::string::npos);
    // Under a YAML alias one node stands in two places: overriding it in one would change both.
    const std::string aliased = replaced(replaced(valid_scene, "  soil: {density: 2610", "  soil: &soil {density: 2610"),
                                         "  steel: {density: 7865, shear_modulus: 7.9e10, poisson_ratio: 0.3}", "  steel: *soil");
    // yaml-cpp takes `<<` for a plain key, so the merged keys would go missing unexplained.
    const std::string merged = replaced(replaced(valid_scene, "  soil: {density: 2610", "  soil: &soil {density: 2610"),
                                        "  steel: {density: 7865,", "  steel: {<<: *soil, density: 7865,");
    CHECK(scene_error(merged, tilth::SceneOptions{}).find("materials.steel.<<': YAML merge keys (<<) are not supported") != std::string::npos);
    wrong.set = {"materials.steel.density=7865"};
    CHECK(scene_error(aliased, wrong).find("materials.soil is one YAML node shared by an alias with materials.steel") != std::string::npos);
    wrong.set = {"stop.end_time=0.02"};  // elsewhere the alias does not matter
    CHECK(scene_error(aliased, wrong).empty());
    // A fixed step and a Rayleigh fraction exclude each other; a --set of one replaces the file's other.
    const std::string both = replaced(valid_scene, "  rayleigh_fraction: 0.19", "  rayleigh_fraction: 0.19\n  time_step: 1e-6");
    CHECK(scene_error(both).find("give time_step or rayleigh_fraction, not both") != std::string::npos);
    tilth::SceneOptions fixed;
    fixed.set = {"simulation.time_step=2e-6"};
    fixed.plugins = tilth::testing::build_tree_plugins();
    auto fixed_scene = tilth::load_scene_text(valid_scene, "good.yaml", TILTH_TEST_BINARY_DIR, fixed);
    CHECK(fixed_scene.simulation->settings().time_step == 2e-6);
  }

  TEST_CASE("errors in --set values name the override, not a file position") {
    struct Override {
      std::vector<std::string> set;
      std::vector<const char*> message_parts;
    };
    const std::vector<Override> table = {
        {{"particles.0.radius=abc"}, {"--set 'particles.0.radius=abc': key 'particles[0].radius'", "expected a number", "abc"}},
        {{"stop.end_time=-1"}, {"--set 'stop.end_time=-1': key 'stop.end_time'", "> 0"}},
        {{"simulation.timestep=1e-5"}, {"--set 'simulation.timestep=1e-5': key 'simulation.timestep'", "unknown key"}},
        {{"materials.soil={density: 2700}"}, {"--set 'materials.soil={density: 2700}': key 'materials.soil'", "missing key 'shear_modulus'"}},
        {{"geometry.0.kind=cylinder", "geometry.0.parameters={radius: abc, height: 0.1}"},
         {"--set 'geometry.0.parameters={radius: abc, height: 0.1}': key 'geometry[0].parameters.radius'", "expected a number, got 'abc'"}},
        {{"interactions.0.parameters.friction=-1"},
         {"--set 'interactions.0.parameters.friction=-1': key 'interactions[0].parameters.friction'", "-1 is outside"}},
        {{"interactions.1.parameters={friction: 0.4, friction: 0.5}"},
         {"--set 'interactions.1.parameters={friction: 0.4, friction: 0.5}'", "interactions[1].parameters.friction", "given twice"}},
        // The later override replaced the earlier one's value, so it is the one named.
        {{"materials.soil.shear_modulus=1e7", "materials.soil={density: 2700, shear_modulus: soft, poisson_ratio: 0.3}"},
         {"--set 'materials.soil={density: 2700, shear_modulus: soft, poisson_ratio: 0.3}'", "materials.soil.shear_modulus", "soft"}},
    };
    for (const auto& entry : table) {
      tilth::SceneOptions options;
      options.set = entry.set;
      const std::string message = scene_error(valid_scene, options);
      CAPTURE(message);
      CHECK_FALSE(message.empty());
      CHECK(message.find("bad.yaml") == std::string::npos);
      for (const std::string part : entry.message_parts) {
        CAPTURE(part);
        CHECK(message.find(part) != std::string::npos);
      }
    }

    // An error in the file itself still gives its position when an override touched another key.
    tilth::SceneOptions options;
    options.set = {"materials.soil.density=2700"};
    const std::string message = scene_error(replaced(valid_scene, "poisson_ratio: 0.41}", "poisson_ratio: 0.7}"), options);
    CAPTURE(message);
    CHECK(message.find("bad.yaml:8:") != std::string::npos);
    CHECK(message.find("--set") == std::string::npos);
  }
}
