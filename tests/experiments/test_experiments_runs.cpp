// SPDX-License-Identifier: MIT
// The three virtual experiments run end to end at small sizes and give physical observables;
// the same seed gives the same observables; the command line writes the observable file.
#include <doctest/doctest.h>

#include <sys/wait.h>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <thread>

#include "support/contact_probe.hpp"
#include "support/engine_fixtures.hpp"
#include "tilth/insertion.hpp"
#include "tilth/experiments/experiments.hpp"

namespace ex = tilth::experiments;

namespace {

// The most spheres any phase's sources created inside the geometry (insertion_overlaps()):
// each experiment keeps its insertion regions clear of its bodies.
struct InsertionWatch : tilth::Observer {
  std::uint64_t most_inside = 0;
  std::uint64_t steps_seen = 0;  // > 0: the watch did watch
  void on_step(const tilth::Simulation& simulation) override {
    most_inside = std::max(most_inside, simulation.insertion_overlaps().particles);
    ++steps_seen;
  }
};

ex::RunOptions quiet() {
  ex::RunOptions options;
  options.plugins = tilth::testing::build_tree_plugins();
  return options;
}

// quiet(), watched by `watch`.
ex::RunOptions watched(const std::shared_ptr<InsertionWatch>& watch) {
  ex::RunOptions options = quiet();
  options.observers.push_back(watch);
  return options;
}

// A cohesive lump whose base spheres cannot roll (rolling friction soil-65Mn as high as the
// sliding friction 0.4): it slides as a block near atan(0.4); tilted from 15 deg at 5 deg/s.
ex::ParameterSet sliding_block() {
  return ex::ParameterSet()
      .set("steel_friction", 0.40)
      .set("steel_rolling_friction", 0.40)
      .set("surface_energy", 0.2)
      .set("initial_angle", 15.0)
      .set("tilt_rate", 5.0);
}

double value_of(const ex::ExperimentResult& result, const std::string& name) {
  const ex::Observable* o = result.record.find(name);
  REQUIRE_MESSAGE(o != nullptr, "missing observable " << name);
  return o->estimate.value;
}

std::string file_text(const ex::ExperimentResult& result) {
  ex::ObservableFile file;
  file.records.push_back(result.record);
  return ex::format_observable_file(file);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Every observable of a run is one its experiment declares (ExperimentDefinition::observables),
// with the declared unit: what a campaign checks a measurement file against.
void check_declared(const ex::ExperimentResult& result) {
  for (const auto& o : result.record.observables) {
    CAPTURE(o.name);
    const ex::ObservableSpec spec = ex::observable_spec(result.record.experiment, o.name);
    CHECK(spec.unit == o.unit);
  }
}

}  // namespace

TEST_SUITE("experiments") {
  TEST_CASE("repose-funnel: a small pile has a plausible angle and every observable") {
    // 800 spheres from a low outlet, created fast: a small pile in about 0.8 s simulated. (From
    // the default 100 mm outlet a few hundred spheres bounce and roll into a carpet one or two
    // spheres deep rather than a pile; that is a condition of its own.)
    const auto out = std::filesystem::path(TILTH_TEST_BINARY_DIR) / "experiments_funnel";
    std::filesystem::remove_all(out);
    const auto watch = std::make_shared<InsertionWatch>();
    ex::RunOptions options = watched(watch);
    options.output_directory = out;
    const auto result = ex::run_experiment(
        "repose-funnel", ex::ParameterSet().set("particles", 800.0).set("outlet_height", 0.03).set("generation_rate", 20000.0), 1, options);
    INFO(file_text(result));
    check_declared(result);
    CHECK(result.record.observables.size() >= 15);
    CHECK(result.record.run->stop_reason == "at_rest");
    const double angle = value_of(result, "repose_angle");
    CHECK(angle > 15.0);
    CHECK(angle < 60.0);
    for (const char* name : {"repose_angle_left", "repose_angle_right", "repose_angle_sectors_sd", "pile_height", "pile_base_radius",
                             "bulk_density", "discharge_time", "flank_curvature", "apex_rounding", "toe_runout", "asymmetry"})
      CHECK_MESSAGE(result.record.find(name) != nullptr, name);
    // Left and right are two measurements of one angle: the mean's sd is their spread.
    CHECK(result.record.find("repose_angle")->estimate.n == 2);
    CHECK(std::isfinite(result.record.find("repose_angle")->estimate.sd));
    CHECK(value_of(result, "pile_height") > 6 * 1.5e-3);       // a pile, not a carpet
    CHECK(value_of(result, "pile_height") < 0.03);             // below the outlet
    CHECK(value_of(result, "bulk_density") > 0.4 * 2610.0);    // loose to dense random packing
    CHECK(value_of(result, "bulk_density") < 0.7 * 2610.0);
    CHECK(value_of(result, "discharge_time") > 800.0 / 20000.0);  // no sooner than the last sphere was made
    CHECK(std::filesystem::file_size(out / "silhouette.png") > 0);
    CHECK(std::filesystem::file_size(out / "profile_fit.png") > 0);
    CHECK(result.record.model->seed == 1);
    CHECK(std::get<double>(*result.record.condition("particles")) == 800.0);
    CHECK(watch->steps_seen > 0);
    CHECK(watch->most_inside == 0);
  }

  TEST_CASE("rod-drop: the rod stops inside the bed; the same seed gives the same observables") {
    const ex::ParameterSet small = ex::ParameterSet().set("scale", 0.1);
    const auto parameters = ex::resolve_parameters("rod-drop", small);
    const double bed = parameters.number("bed_depth");
    const auto watch = std::make_shared<InsertionWatch>();
    const auto first = ex::run_experiment(parameters, 7, watched(watch));
    INFO(file_text(first));
    CHECK(watch->steps_seen > 0);
    CHECK(watch->most_inside == 0);
    check_declared(first);
    const double depth = value_of(first, "insertion_depth");
    CHECK(depth > 0.0);
    CHECK(depth < bed);
    CHECK(value_of(first, "peak_deceleration") > 9.81);  // it was stopped harder than gravity pulls
    CHECK(value_of(first, "time_to_rest") > 0.0);
    CHECK(value_of(first, "time_to_rest") < 0.5);
    // Released near the surface at the speed of a 150 mm fall; the first sphere it meets lies a
    // little above or below the mean surface, so the speed there differs a little.
    CHECK(value_of(first, "impact_speed") == doctest::Approx(std::sqrt(2.0 * 9.81 * 0.15)).epsilon(0.01));
    CHECK(value_of(first, "bed_surface_height") == doctest::Approx(bed).epsilon(0.08));
    CHECK(value_of(first, "bed_packing_fraction") > 0.45);
    CHECK(value_of(first, "bed_packing_fraction") < 0.66);

    const auto again = ex::run_experiment(parameters, 7, quiet());
    CHECK(file_text(again) == file_text(first));
    const auto other = ex::run_experiment(parameters, 8, quiet());
    CHECK(value_of(other, "bed_packing_fraction") != value_of(first, "bed_packing_fraction"));
    CHECK(other.record.model->scene_hash == first.record.model->scene_hash);

    const ex::ObservableRecord combined = ex::combine_repeats({first, other});
    CHECK(combined.model->repeats == 2);
    CHECK(combined.find("insertion_depth")->estimate.n == 2);
    CHECK(combined.find("insertion_depth")->estimate.value == doctest::Approx(0.5 * (depth + value_of(other, "insertion_depth"))));
  }

  TEST_CASE("slope-friction: with rolling at the base held, the lump slides at atan(mu)") {
    // Rolling friction soil-65Mn at least the sliding friction, so that the plate's friction
    // cannot roll the lump's base spheres: the lump slides as a block. Tilting from 15 deg at
    // 5 deg/s keeps the run short; a rigid block passes 1 mm/s about 0.23 deg past its limit
    // at this rate (the run's note), so the angle may lie a little above atan(0.4) and, as the
    // lump creeps before it slides, a little below.
    const auto out = std::filesystem::path(TILTH_TEST_BINARY_DIR) / "experiments_slope";
    const auto watch = std::make_shared<InsertionWatch>();
    ex::RunOptions options = watched(watch);
    options.output_directory = out;
    const auto result = ex::run_experiment("slope-friction", sliding_block(), 1, options);
    INFO(file_text(result));
    CHECK(watch->steps_seen > 0);
    CHECK(watch->most_inside == 0);
    check_declared(result);
    const double limit = std::atan(0.40) * 180.0 / std::numbers::pi;  // 21.80 deg
    CHECK(value_of(result, "sliding_angle") == doctest::Approx(limit).epsilon(1.5 / limit));
    CHECK(value_of(result, "static_friction") == doctest::Approx(std::tan(value_of(result, "sliding_angle") * std::numbers::pi / 180.0)));
    CHECK(std::filesystem::file_size(out / "slope_trace.csv") > 0);
  }

  TEST_CASE("an experiment notes the spheres its insertion created inside its geometry") {
    // The experiments keep their regions clear (the runs above); a region that reaches 1 mm into
    // a floor stands for one that does not.
    tilth::testing::SoilWorld world(tilth::testing::ModelUnderTest{"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
    world.add_plane(tilth::Vec3::Zero(), tilth::Vec3::UnitZ());
    tilth::InsertionSettings pour;
    pour.region.lower = tilth::Vec3(-0.01, -0.01, -1e-3);
    pour.region.upper = tilth::Vec3(0.01, 0.01, 2e-3);
    pour.sizes = tilth::SizeDistribution::fixed(1e-3);
    pour.count = 40;
    world.simulation->add_source(tilth::make_insertion(pour, 3), world.soil);
    ex::ExperimentResult result;
    ex::note_insertion_overlaps(*world.simulation, result);
    CHECK(result.notes.empty());  // nothing created yet
    world.simulation->step();
    ex::note_insertion_overlaps(*world.simulation, result);
    REQUIRE(result.notes.size() == 1);
    CHECK(result.notes[0].starts_with(world.simulation->insertion_overlaps().summary()));
    CHECK(result.notes[0].find("insertion region reached into its geometry") != std::string::npos);
  }

  TEST_CASE("each experiment's observables: an unknown name is refused, listing those it reports") {
    CHECK(ex::observable_spec("rod-drop", "insertion_depth").unit == "m");
    CHECK(ex::observable_spec("repose-funnel", "bulk_density").unit == "kg/m^3");
    CHECK_THROWS_WITH_AS((void)ex::observable_spec("repose-funnel", "angle_of_repose"),
                         doctest::Contains("repose-funnel reports no observable 'angle_of_repose'; it reports: repose_angle, repose_angle_left"),
                         tilth::Error);
  }

  TEST_CASE("slope-friction: a lump that rolls over a base that holds is said not to measure the friction") {
    // Steel friction 0.9 and hardly any rolling resistance: the lump moves near 19 deg, far
    // below atan(0.9) = 42 deg, its base spheres rolling (their contact points slip at a fifth
    // of its speed). Before, nothing said that tan(angle) was not the friction coefficient.
    const auto rolling = ex::run_experiment("slope-friction",
                                            ex::ParameterSet()
                                                .set("lump_particles", 30.0)
                                                .set("steel_friction", 0.9)
                                                .set("steel_rolling_friction", 0.02)
                                                .set("initial_angle", 5.0)
                                                .set("tilt_rate", 20.0)
                                                .set("max_angle", 45.0),
                                            1, quiet());
    CHECK(value_of(rolling, "sliding_angle") < 30.0);
    auto noted = [](const ex::ExperimentResult& result) {
      return std::any_of(result.notes.begin(), result.notes.end(),
                         [](const std::string& n) { return n.find("rolled or sheared over a base that held") != std::string::npos; });
    };
    CHECK(noted(rolling));
    // The block that slides (the case above, rolling held) has no such note.
    const auto sliding = ex::run_experiment("slope-friction", sliding_block(), 1, quiet());
    CHECK_FALSE(noted(sliding));
  }

  TEST_CASE("slope-friction: a lump that never slides is reported as a lower bound") {
    const auto result = ex::run_experiment("slope-friction",
                                           ex::ParameterSet()
                                               .set("lump_particles", 30.0)
                                               .set("steel_friction", 0.9)
                                               .set("steel_rolling_friction", 0.9)
                                               .set("initial_angle", 20.0)
                                               .set("max_angle", 22.0)
                                               .set("tilt_rate", 20.0),
                                           1, quiet());
    const auto* angle = result.record.find("sliding_angle");
    REQUIRE(angle != nullptr);
    CHECK(angle->estimate.lower_bound);
    CHECK(angle->estimate.value == 22.0);
    CHECK(result.record.find("static_friction")->estimate.lower_bound);
    CHECK(result.record.run->stop_reason == "max_angle");
    const bool noted = std::any_of(result.notes.begin(), result.notes.end(),
                                   [](const std::string& n) { return n.find("did not slide before the plate reached max_angle = 22 deg") != std::string::npos; });
    CHECK(noted);
    // The bound survives the observable file and the mean over repeats.
    ex::ObservableFile file;
    file.source = "simulation";
    file.records.push_back(result.record);
    const auto text = ex::format_observable_file(file);
    CHECK(text.find("bound: lower") != std::string::npos);
    const auto back = ex::parse_observable_file(text, "censored.yaml");
    CHECK(back.records.at(0).find("sliding_angle")->estimate.lower_bound);
  }

  TEST_CASE("repose-funnel: a fit window a grain or two high is said to make the angle unreliable") {
    const auto result = ex::run_experiment(
        "repose-funnel", ex::ParameterSet().set("particles", 150.0).set("particle_radius", 0.0025).set("outlet_height", 0.035), 1, quiet());
    const bool noted = std::any_of(result.notes.begin(), result.notes.end(),
                                   [](const std::string& n) { return n.find("mean grain diameters: the repose angle") != std::string::npos; });
    CHECK(noted);
  }

  TEST_CASE("slope-friction: a lump gone before the tilt is an error, not the plate's limit") {
    // At 30 deg the 30 frictional spheres slide off while settling: nothing is left to measure.
    CHECK_THROWS_WITH_AS(ex::run_experiment("slope-friction",
                                            ex::ParameterSet().set("lump_particles", 30.0).set("initial_angle", 30.0).set("tilt_rate", 20.0),
                                            1, quiet()),
                         doctest::Contains("no lump is left on the plate after settling at initial_angle = 30 deg"), tilth::Error);
  }

  TEST_CASE("rod-drop: a rod still moving at max_drop_time gives its depth as a lower bound") {
    const auto result = ex::run_experiment(
        "rod-drop", ex::ParameterSet().set("scale", 0.05).set("surface_radius", 0.005).set("max_drop_time", 0.001), 1, quiet());
    const auto* depth = result.record.find("insertion_depth");
    REQUIRE(depth != nullptr);
    CHECK(depth->estimate.lower_bound);
    CHECK(result.record.find("time_to_rest") == nullptr);
  }

  TEST_CASE("bad parameters fail before anything runs") {
    CHECK_THROWS_WITH_AS(ex::run_experiment("repose-funnel", ex::ParameterSet().set("surface_energi", 0.4), 1, quiet()),
                         doctest::Contains("did you mean 'surface_energy'"), ex::ParameterError);
    CHECK_THROWS_WITH_AS(ex::run_experiment("rod-drop", ex::ParameterSet().set("drop_height", -0.1), 1, quiet()),
                         doctest::Contains("valid: 0 < drop_height <= 5 m"), ex::ParameterError);
    ex::RunOptions frames_nowhere = quiet();
    frames_nowhere.frame_interval = 0.01;
    CHECK_THROWS_WITH_AS(ex::run_experiment("rod-drop", {}, 1, frames_nowhere), doctest::Contains("need an output directory"), tilth::Error);
  }

  TEST_CASE("tilth experiment writes observables.yaml and run.yaml, and names a bad key") {
    const auto tilth_cli = std::filesystem::path(TILTH_TEST_BINARY_DIR).parent_path() / "bin" / "tilth";
    REQUIRE(std::filesystem::exists(tilth_cli));
    const auto out = std::filesystem::path(TILTH_TEST_BINARY_DIR) / "experiments_cli";
    std::filesystem::remove_all(out);
    const std::string log = (out.parent_path() / "experiments_cli.log").string();
    const auto run = [&](const std::string& args) {
      return std::system((tilth_cli.string() + " experiment " + args + " > " + log + " 2>&1").c_str());
    };
    CHECK(run("rod-drop --set scale=0.05 --set container_diameter=0.025 --seed 3 --quiet --out " + out.string()) == 0);
    const auto file = ex::read_observable_file(out / "observables.yaml");
    REQUIRE(file.records.size() == 1);
    CHECK(file.source == "simulation");
    CHECK(file.records[0].model->seed == 3);
    CHECK(file.records[0].find("insertion_depth") != nullptr);
    CHECK(read_text(out / "run.yaml").find("wall_time_s") != std::string::npos);

    CHECK(run("rod-drop --set bed_deph=0.03 --out " + out.string()) != 0);
    CHECK(read_text(log).find("unknown parameter 'bed_deph' (did you mean 'bed_depth'?)") != std::string::npos);
    CHECK(run("rod-drop --set container_diameter=0 --out " + out.string()) != 0);
    CHECK(read_text(log).find("valid: 0 < container_diameter <= 2 m") != std::string::npos);
    CHECK(run("rod-drop --help") == 0);
    CHECK(read_text(log).find("drop_height") != std::string::npos);
    CHECK(run("rod-drop --threads 4294967297 --out " + out.string()) != 0);  // not wrapped to 1
    CHECK(read_text(log).find("--threads must be 1 .. 1024") != std::string::npos);
    // A bad option value is a usage error (exit 2), as an unknown option is; a bad scene or
    // parameter value, read from the --set, is an input error (exit 1).
    const auto exit_status = [](int raw) { return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1; };
    CHECK(exit_status(run("rod-drop --threads 0 --out " + out.string())) == 2);
    CHECK(read_text(log).find("tilth: experiment: --threads must be 1 .. 1024, got 0 (tilth experiment --help lists the options)") !=
          std::string::npos);
    CHECK(exit_status(run("rod-drop --out")) == 2);
    CHECK(read_text(log).find("--out needs a value") != std::string::npos);
    CHECK(exit_status(run("rod-drop --set container_diameter=0 --out " + out.string())) == 1);
    CHECK(exit_status(std::system((tilth_cli.string() + " run scene.yaml --out > " + log + " 2>&1").c_str())) == 2);
    CHECK(exit_status(std::system((tilth_cli.string() + " plugins --load > " + log + " 2>&1").c_str())) == 2);
    CHECK(read_text(log).find("--load needs a plugin file") != std::string::npos);
  }

  TEST_CASE("tilth run: names quoted in summary.yaml and geometry_forces.csv, an unstable fixed step warned") {
    const auto tilth_cli = std::filesystem::path(TILTH_TEST_BINARY_DIR).parent_path() / "bin" / "tilth";
    const auto dir = std::filesystem::path(TILTH_TEST_BINARY_DIR) / "run_names";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const auto scene = dir / "names.yaml";
    std::ofstream(scene) << R"(seed: 1
simulation: {gravity: [0, 0, -9.81], rayleigh_fraction: 0.05}
stop: {end_time: 0.002}
materials:
  soil: {density: 2610, shear_modulus: 1.0e8, poisson_ratio: 0.3}
interactions:
  - {materials: [soil, soil], model: hertz_mindlin, parameters: {restitution: 0.5, friction: 0.5}}
geometry:
  - {name: "floor, left: #1", kind: plane, material: soil}
particles:
  - {material: soil, count: 2, rate: 0, radius: 2.0e-3, region: {box: {min: [-0.02, -0.02, 0.01], max: [0.02, 0.02, 0.05]}}}
output: {progress: false, geometry_force_interval: 0.001}
)";
    const std::string log = (dir / "log").string();
    REQUIRE(std::system((tilth_cli.string() + " run " + scene.string() + " --out " + (dir / "out").string() + " > " + log + " 2>&1").c_str()) == 0);
    const YAML::Node summary = YAML::LoadFile((dir / "out" / "summary.yaml").string());
    CHECK(summary["geometry"][0]["name"].as<std::string>() == "floor, left: #1");
    CHECK(summary["scene"].as<std::string>() == std::filesystem::absolute(scene).string());
    const std::string forces = read_text(dir / "out" / "geometry_forces.csv");
    CHECK(forces.find(",\"floor, left: #1\",") != std::string::npos);
    CHECK(std::system((tilth_cli.string() + " run " + scene.string() + " --threads 0 --out " + (dir / "o2").string() + " > " + log + " 2>&1").c_str()) != 0);
    CHECK_FALSE(summary["warnings"]);  // a sound run has none
    // A fixed step beyond the Rayleigh time is run, but said: on stderr and in summary.yaml.
    REQUIRE(std::system((tilth_cli.string() + " run " + scene.string() + " --set simulation.time_step=1e-3 --out " + (dir / "o3").string() +
                         " > " + log + " 2>&1")
                            .c_str()) == 0);
    CHECK(read_text(log).find("tilth: warning: the fixed time_step 0.001 s is longer than the Rayleigh time") != std::string::npos);
    const YAML::Node unstable = YAML::LoadFile((dir / "o3" / "summary.yaml").string());
    // The overrides are recorded, so that the run can be repeated from its summary.
    REQUIRE(unstable["set"].IsSequence());
    CHECK(unstable["set"][0].as<std::string>() == "simulation.time_step=1e-3");
    CHECK_FALSE(summary["set"]);
    REQUIRE(unstable["warnings"].IsSequence());
    CHECK(unstable["warnings"][0].as<std::string>().find("unstable") != std::string::npos);
    // An end time no run reaches is said (here the speed criterion ends it at the first check):
    // 1e4 s is about 6e9 steps of 1.7e-6 s.
    REQUIRE(std::system((tilth_cli.string() + " run " + scene.string() + " --set stop.end_time=1e4 --set stop.max_speed=1e6 --out " +
                         (dir / "o4").string() + " > " + log + " 2>&1")
                            .c_str()) == 0);
    CHECK(read_text(log).find("tilth: warning: end_time would take about") != std::string::npos);
    CHECK(YAML::LoadFile((dir / "o4" / "summary.yaml").string())["warnings"].IsSequence());
    // A frame interval far below the run's length writes a file a step: said.
    REQUIRE(std::system((tilth_cli.string() + " run " + scene.string() + " --set output.frame_interval=1e-12 --set stop.end_time=0.02 --set "
                         "stop.max_steps=2 --out " + (dir / "o9").string() + " > " + log + " 2>&1")
                            .c_str()) == 0);
    CHECK_MESSAGE(read_text(log).find("tilth: warning: output.frame_interval 1e-12 s writes about") != std::string::npos, read_text(log));
    // Beyond 1e12 steps (6e14 here) it is refused, unless max_steps caps the run; an end time
    // shorter than one step is refused too (the run would take none).
    auto runs = [&](const std::string& options) {
      return std::system((tilth_cli.string() + " run " + scene.string() + " " + options + " > " + log + " 2>&1").c_str()) == 0;
    };
    CHECK_FALSE(runs("--set stop.end_time=1e9 --set stop.max_speed=1e6 --out " + (dir / "o6").string()));
    CHECK(read_text(log).find("--set 'stop.end_time=1e9': stop.end_time would take about 5.") != std::string::npos);
    CHECK(read_text(log).find("or set stop.max_steps") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "o6"));  // refused before its folder is made
    CHECK(runs("--set stop.end_time=1e9 --set stop.max_steps=100 --out " + (dir / "o6").string()));
    CHECK_FALSE(runs("--set stop.end_time=1e-9 --out " + (dir / "o7").string()));
    CHECK(read_text(log).find("stop.end_time = 1e-09 s is shorter than the time step") != std::string::npos);
    // Where the scene file gives the end time, its line is named (a density of 1e-300 makes
    // the step about 1e150 times shorter).
    CHECK_FALSE(runs("--set materials.soil.density=1e-300 --out " + (dir / "o7").string()));
    CHECK_MESSAGE(read_text(log).find("names.yaml:3:") != std::string::npos, read_text(log));
    CHECK_FALSE(std::filesystem::exists(dir / "o7"));
    // A run that fails leaves no summary.yaml, not the one an earlier run into the folder wrote.
    REQUIRE(std::filesystem::exists(dir / "out" / "summary.yaml"));
    CHECK_FALSE(runs("--set geometry.0.angular_velocity=[0,0,1e300] --out " + (dir / "out").string()));
    CHECK_FALSE(std::filesystem::exists(dir / "out" / "summary.yaml"));
    // An output folder that cannot be made, and a folder given as the scene, are named plainly.
    CHECK_FALSE(runs("--out /proc/tilth-test-no-such-folder"));
    CHECK(read_text(log).find("tilth: error: cannot write '/proc/tilth-test-no-such-folder': ") != std::string::npos);
    CHECK(std::system((tilth_cli.string() + " run " + dir.string() + " --out " + (dir / "o8").string() + " > " + log + " 2>&1").c_str()) != 0);
    CHECK(read_text(log).find("is a folder, not a scene file") != std::string::npos);
    // Particles created inside a body are said (a region from 2 mm below the floor to 4 mm above
    // it holds the 2 mm spheres' centres 0 to 2 mm above it).
    REQUIRE(std::system((tilth_cli.string() + " run " + scene.string() +
                         " --set particles.0.region.box.min=[-0.02,-0.02,-0.002] --set particles.0.region.box.max=[0.02,0.02,0.004] --out " +
                         (dir / "o5").string() + " > " + log + " 2>&1")
                            .c_str()) == 0);
    CHECK(read_text(log).find("particles were created overlapping geometry by more than a tenth of their radius (the first: particle") !=
          std::string::npos);
    // More threads than cores: run, but said.
    const unsigned cores = std::thread::hardware_concurrency();
    if (cores > 0) {
      CHECK(runs(fmt::format("--threads {} --out {}", cores + 1, (dir / "o9").string())));
      CHECK(read_text(log).find(fmt::format("tilth: warning: --threads {} is more than the {} cores here", cores + 1, cores)) !=
            std::string::npos);
    }
    // `tilth plugins` names the search folders that are missing and the files it could not load.
    std::ofstream(dir / "empty.so").close();
    const std::string path = "TILTH_PLUGIN_PATH=" + dir.string() + ":" + (dir / "no_such_folder").string() + " ";
    REQUIRE(std::system((path + tilth_cli.string() + " plugins > " + log + " 2>&1").c_str()) == 0);
    CHECK(read_text(log).find((dir / "no_such_folder").string() + "  (not a folder here: skipped)") != std::string::npos);
    CHECK(read_text(log).find("not loaded:") != std::string::npos);
    CHECK(read_text(log).find("empty.so") != std::string::npos);
    // Help is help, not an unknown option.
    REQUIRE(std::system((tilth_cli.string() + " run --help > " + log + " 2>&1").c_str()) == 0);
    CHECK(read_text(log).find("--set key.path=value") != std::string::npos);
  }
}
