// SPDX-License-Identifier: MIT
// tilth: runs scene files.
//   tilth run SCENE.yaml --out DIR [--set key.path=value]... [--threads N] [--seed S]
//   tilth plugins            lists the contact models and geometry kinds that can be found
#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "tilth/error.hpp"
#include "tilth/observers.hpp"
#include "tilth/scene.hpp"

#ifdef TILTH_HAVE_EXPERIMENTS
// core/cli/experiment_command.cpp: `tilth experiment NAME ...`
int experiment_command(const std::vector<std::string>& args);
#endif

namespace {

namespace fs = std::filesystem;

constexpr const char* usage = R"(usage (each command takes --help):
  tilth run SCENE.yaml --out DIR [--set key.path=value]... [--threads N] [--seed S]
  tilth plugins [--load FILE]...
  tilth experiment repose-funnel|rod-drop|slope-friction [--set key=value]... [--seed S] --out DIR
)";

constexpr const char* run_help = R"(usage: tilth run SCENE.yaml --out DIR [--set key.path=value]... [--threads N] [--seed S]
Runs a scene file (its format: README.md, "Scene format") and writes its outputs and summary.yaml to DIR.
options:
  --out DIR             output folder (created; summary.yaml and frames are written whole, by rename;
                        geometry_forces.csv is rewritten as the run goes; an earlier run's
                        summary.yaml is removed at the start and written anew at the end, so a
                        folder without one holds no finished run)
  --set key.path=value  override one scene value, e.g. --set materials.soil.density=2000 (repeatable)
  --threads N           threads of the step (1..1024; default 1)
  --seed S              seed of the scene's random insertion (replaces the scene's `seed`)
Warnings (an unstable fixed step, an absurd step count, particles created inside geometry, no
particles at the end, an unfinished source) go to stderr and under `warnings:` in summary.yaml.
)";

int usage_error(const std::string& message) {
  fmt::print(stderr, "tilth: {}\n{}", message, usage);
  return 2;
}


int run_command(const std::vector<std::string>& args) {
  std::string scene_file;
  fs::path out;
  tilth::SceneOptions options;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& arg = args[k];
    auto value = [&]() -> const std::string& {
      if (k + 1 >= args.size()) throw tilth::cli::UsageError(fmt::format("{} needs a value", arg));
      return args[++k];
    };
    if (arg == "--help" || arg == "-h") {
      fmt::print("{}", run_help);
      return 0;
    }
    if (arg == "--out") out = value();
    else if (arg == "--set") options.set.push_back(value());
    else if (arg == "--threads") options.threads = tilth::cli::thread_count(arg, value());
    else if (arg == "--seed") options.seed = tilth::cli::whole_number(arg, value());
    else if (!arg.empty() && arg[0] == '-') return usage_error(fmt::format("unknown option '{}'", arg));
    else if (scene_file.empty()) scene_file = arg;
    else return usage_error(fmt::format("unexpected argument '{}'", arg));
  }
  if (scene_file.empty()) return usage_error("run needs a scene file");
  if (out.empty()) return usage_error("run needs --out DIR");

  tilth::Scene scene = tilth::load_scene(scene_file, options);
  auto& simulation = *scene.simulation;
  simulation.initialise();
  std::vector<std::string> warnings;
  if (simulation.settings().time_step && simulation.time_step() > simulation.smallest_rayleigh_time())
    warnings.push_back(fmt::format("the fixed time_step {:.4g} s is longer than the Rayleigh time {:.4g} s of the smallest sphere: an "
                                   "explicit DEM step that long is unstable (energy grows, spheres pass through walls); use "
                                   "rayleigh_fraction, or a step of about {:.3g} s",
                                   simulation.time_step(), simulation.smallest_rayleigh_time(),
                                   0.19 * simulation.smallest_rayleigh_time()));
  // A step count no run finishes is most often a unit slip (density in g/cm^3, a modulus in MPa):
  // warned of from 1e9 steps, refused from 1e12 (days of computing even for one sphere) unless
  // max_steps caps the run; a step longer than end_time, the other way round, runs no step.
  constexpr double absurd_steps = 1e9, refused_steps = 1e12;
  if (const auto end_time = scene.stop.end_time; end_time) {
    const double needed = *end_time / simulation.time_step();
    const auto capped_at = [&](double limit) { return scene.stop.max_steps && static_cast<double>(*scene.stop.max_steps) <= limit; };
    if (needed < 0.5)
      throw tilth::Error(fmt::format("{}: stop.end_time = {:.4g} s is shorter than the time step {:.4g} s: the run would take no step; "
                                     "check the materials' units (density in kg/m^3, shear modulus in Pa) and time_step",
                                     scene.end_time_position, *end_time, simulation.time_step()));
    if (needed > refused_steps && !capped_at(refused_steps))
      throw tilth::Error(fmt::format("{}: stop.end_time would take about {:.3g} steps (end_time {:.4g} s / time step {:.4g} s), more "
                                     "than {:.0e}: check the materials' units (density in kg/m^3, shear modulus in Pa) and the "
                                     "smallest radius, or set stop.max_steps if the run is meant to be that long",
                                     scene.end_time_position, needed, *end_time, simulation.time_step(), refused_steps));
    if (needed > absurd_steps && !capped_at(absurd_steps))
      warnings.push_back(fmt::format("end_time would take about {:.3g} steps (end_time {:.4g} s / time step {:.4g} s), unless a rest "
                                     "criterion stops the run first: check the materials' units (density in kg/m^3, shear modulus in "
                                     "Pa) and the smallest radius",
                                     needed, *end_time, simulation.time_step()));
  }
  // Outputs only once the scene is known to run: a refused scene leaves no folder or files. An
  // earlier run's summary.yaml goes first, so that a run that fails leaves none claiming success.
  std::error_code no_earlier_summary;
  fs::remove(out / "summary.yaml", no_earlier_summary);
  tilth::attach_outputs(scene, out);
  // A frame interval shorter than the run's steps writes one file a step: most often a slip.
  if (scene.output.frame_interval && scene.stop.end_time) {
    const double frames = *scene.stop.end_time / std::max(*scene.output.frame_interval, simulation.time_step());
    if (frames > 1e4)
      warnings.push_back(fmt::format("output.frame_interval {:.4g} s writes about {:.3g} frames (one file each) over end_time {:.4g} s: "
                                     "check its unit (seconds of simulated time)",
                                     *scene.output.frame_interval, frames, *scene.stop.end_time));
  }
  for (const auto& warning : warnings) fmt::print(stderr, "tilth: warning: {}\n", warning);
  const std::size_t before_run = warnings.size();
  const tilth::RunResult result = simulation.run(scene.stop);
  // What a user would otherwise find only by reading the numbers.
  if (simulation.particles().empty())
    warnings.push_back("the run ended with no particles: none were created, or all left the domain (check the insertion regions, "
                       "the domain and the time step)");
  if (const auto& inside = simulation.insertion_overlaps(); inside.particles > 0)
    warnings.push_back(inside.summary() +
                       ": an insertion region reaches into a body, and such spheres are pushed out at speed; keep the regions clear of "
                       "the geometry");
  if (!simulation.sources_finished())
    warnings.push_back("a particle source had not created all its particles when the run stopped (its region full, or the run "
                       "shorter than the insertion): the particle count is short of the scene's");
  for (std::size_t k = before_run; k < warnings.size(); ++k) fmt::print(stderr, "tilth: warning: {}\n", warnings[k]);

  const auto& particles = simulation.particles();
  std::string summary = fmt::format(
      "# tilth run summary\nscene: {}\nseed: {}\nthreads: {}\nstop_reason: {}\nsteps: {}\ntime_step_s: {:.9g}\nsimulated_time_s: {:.9g}\n"
      "wall_time_s: {:.6g}\nparticle_steps_per_second: {:.6g}\nparticles: {}\ncontacts: {}\nmean_coordination: {:.6g}\n"
      "final_kinetic_energy_J: {:.9g}\nmax_speed_m_s: {:.9g}\nneighbour_rebuilds: {}\n",
      tilth::cli::yaml_quoted(fs::absolute(scene_file).string()), scene.seed, simulation.settings().threads, result.stop_reason, result.steps, simulation.time_step(), result.simulated_time,
      result.wall_seconds, result.particle_steps_per_second, particles.size(), simulation.contact_count(), simulation.mean_coordination(),
      particles.kinetic_energy(), particles.max_speed(), simulation.neighbour_rebuilds());
  if (!options.set.empty()) {  // what the scene file alone does not say, so that the run can be repeated
    summary += "set:\n";
    for (const auto& assignment : options.set) summary += fmt::format("  - {}\n", tilth::cli::yaml_quoted(assignment));
  }
  if (!warnings.empty()) {
    summary += "warnings:\n";
    for (const auto& warning : warnings) summary += fmt::format("  - {}\n", tilth::cli::yaml_quoted(warning));
  }
  summary += "geometry:\n";
  for (const auto& body : simulation.geometry())
    summary += fmt::format("  - {{name: {}, force_N: [{:.9g}, {:.9g}, {:.9g}]}}\n", tilth::cli::yaml_quoted(body.name), body.force.x(),
                           body.force.y(), body.force.z());
  tilth::write_atomically(out / "summary.yaml", summary);
  fmt::print(stderr, "tilth: {} steps, {:.4f} s simulated in {:.2f} s wall ({:.3g} particle-steps/s); stopped by {}; wrote {}\n",
             result.steps, result.simulated_time, result.wall_seconds, result.particle_steps_per_second, result.stop_reason, out.string());
  return 0;
}

int plugins_command(const std::vector<std::string>& args) {
  tilth::PluginHost host;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--help" || args[k] == "-h") {
      fmt::print("usage: tilth plugins [--load FILE]...\nLists the plugin search path and the contact models and geometry kinds found "
                 "there (and in each FILE).\n");
      return 0;
    }
    if (args[k] != "--load") return usage_error(fmt::format("unexpected argument '{}'", args[k]));
    if (k + 1 >= args.size()) return usage_error("plugins: --load needs a plugin file");
    host.load(args[++k]);
  }
  // Ask for a name nobody has, so every directory on the search path gets loaded.
  try {
    (void)host.create_contact_model("\x01", tilth::abi::PairSetup{});
  } catch (const tilth::PluginError&) {
  }
  fmt::print("search path:\n");
  for (const auto& directory : host.search_directories()) {
    std::error_code error;
    fmt::print("  {}{}\n", directory.string(), std::filesystem::is_directory(directory, error) ? "" : "  (not a folder here: skipped)");
  }
  if (!host.search_failures().empty()) {
    fmt::print("not loaded:\n");
    for (const auto& failure : host.search_failures()) fmt::print("  {}\n", failure);
  }
  fmt::print("contact models:\n");
  for (const auto& name : host.contact_model_names()) fmt::print("  {:<20} {}\n", name, host.origin_of_contact_model(name));
  fmt::print("geometry kinds:\n");
  for (const auto& name : host.geometry_kind_names()) fmt::print("  {}\n", name);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    fmt::print("{}", usage);
    return args.empty() ? 2 : 0;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (args[0] == "run") return run_command(rest);
    if (args[0] == "plugins") return plugins_command(rest);
#ifdef TILTH_HAVE_EXPERIMENTS
    if (args[0] == "experiment") return experiment_command(rest);
#endif
    return usage_error(fmt::format("unknown command '{}'", args[0]));
  } catch (const tilth::cli::UsageError& error) {
    fmt::print(stderr, "tilth: {}: {} (tilth {} --help lists the options)\n", args[0], error.what(), args[0]);
    return 2;
  } catch (const std::filesystem::filesystem_error& error) {
    // An output folder that cannot be made or written: the path and the reason, not the library's text.
    fmt::print(stderr, "tilth: error: cannot write '{}': {}\n", error.path1().string(), error.code().message());
    return 1;
  } catch (const std::exception& error) {
    fmt::print(stderr, "tilth: error: {}\n", error.what());
    return 1;
  }
}
