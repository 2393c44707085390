// SPDX-License-Identifier: MIT
#pragma once
// The seed paper's physical tests as virtual experiments (shared/design/experiments.md): each
// builds its scene from named parameters, runs it, and measures the result into observables in
// the observable-file format (observable_file.hpp), so a simulated record compares directly
// with a physical one.
//
//   repose-funnel   soil poured through a 65Mn funnel onto a 65Mn plate; the pile's repose
//                   angle (silhouette and sector fits, pile_measurement.hpp), its profile
//                   signatures, core bulk density and the discharge time.
//   rod-drop        a 65Mn rod dropped into a soil bed in a glass (or 65Mn) cylinder; the
//                   insertion depth, peak deceleration, time to rest, bed packing.
//   slope-friction  a small cohesive soil lump on a 65Mn plate tilted at a constant rate; the
//                   angle at which it slides (static friction mu = tan(angle)).
//
// What `scale` means (1 = the paper's size; every experiment also takes its count directly):
//   repose-funnel   the pile size: particles = round(24000 x scale); the funnel and plate keep
//                   their size (a small pile is a different condition, not a cheap copy).
//   rod-drop        the bed: container diameter 60 mm and bed depth 50 mm are both multiplied
//                   by scale^(1/3), so the bed holds about scale x the paper-size bed's spheres
//                   (about 6,500 at scale 1 with 1.5 mm spheres); the rod keeps its size.
//   slope-friction  the lump: round(200 x scale) spheres, formed in a mould of diameter
//                   18 mm x scale^(1/3) (a lump about as high as wide at any scale).
//
// Scene options for the gap diagnosis' candidate effects, in every experiment's table: the
// contact-model options passed through to the plugins (rolling_model, plasticity_ratio, the
// liquid-bridge keys; soil_model.hpp) and a glued layer of soil spheres on the steel base
// (base_roughness; base_roughness.hpp). At their defaults a run is what it was without them,
// bit for bit, and so is its scene hash.
//
// From code:
//   tilth::experiments::ParameterSet set;
//   set.set("scale", 0.125).set("surface_energy", 0.4);
//   auto result = tilth::experiments::run_experiment("repose-funnel", set, 1, {});
//   result.record.find("repose_angle")->estimate.value;   // deg
// From the command line: tilth experiment repose-funnel --set scale=0.125 --seed 1 --out DIR
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tilth/experiments/observable_file.hpp"
#include "tilth/experiments/parameters.hpp"
#include "tilth/plugin_host.hpp"
#include "tilth/simulation.hpp"

namespace tilth::experiments {

struct RunOptions {
  // A progress line on stderr about once a second (tilth::ProgressReporter), per phase.
  bool progress = false;
  // Where pictures (the funnel's silhouette and fit), VTK frames and other files go; nothing is
  // written without it.
  std::optional<std::filesystem::path> output_directory;
  // Simulated seconds between VTK frames (needs output_directory), under output_directory/frames.
  std::optional<double> frame_interval;
  // The plugin host; null = a default one (TILTH_PLUGIN_PATH, then the installed plugin folder).
  std::shared_ptr<PluginHost> plugins;
  // Stepping threads of the engine; the observables do not depend on it.
  int threads = 1;
  // More observers, attached to the simulation of every phase (as the VTK writer is): probes
  // and tests that watch a run from inside (e.g. that the glued base layer stays in place).
  std::vector<std::shared_ptr<Observer>> observers;
};

struct ExperimentResult {
  // experiment, conditions, observables, model (plugins, parameters, scene hash, seed), run.
  ObservableRecord record;
  // What a reader of the numbers must know: a run stopped by its time limit, spheres lost,
  // a rod that reached the container floor, the detection lag of the sliding angle.
  std::vector<std::string> notes;
  std::vector<std::filesystem::path> files;  // written under output_directory
  double wall_seconds = 0.0;
};

// An experiment's definition: its table of parameters, how derived defaults follow from the
// others (and the checks that involve several keys), and the run itself.
struct ExperimentDefinition {
  std::string name;
  std::string summary;
  std::string scale;  // what `scale` means for it
  std::vector<ParameterSpec> (*parameters)();
  void (*derive)(ResolvedParameters& parameters);
  ExperimentResult (*run)(const ResolvedParameters& parameters, std::uint64_t seed, const RunOptions& options);
  // Every observable a run can report (a run reports those it could measure), with its unit.
  std::vector<ObservableSpec> (*observables)();
};

[[nodiscard]] const std::vector<ExperimentDefinition>& experiment_definitions();
// Throws tilth::Error listing the experiments when `name` is none of them.
[[nodiscard]] const ExperimentDefinition& experiment_definition(const std::string& name);
// The observable `name` of `experiment`; throws tilth::Error listing the experiment's
// observables when it reports no such one.
[[nodiscard]] ObservableSpec observable_spec(const std::string& experiment, const std::string& name);

// The complete, checked parameter set: defaults filled in, derived values computed, every key
// validated. Throws ParameterError naming the key and its valid range.
[[nodiscard]] ResolvedParameters resolve_parameters(const std::string& experiment, const ParameterSet& requested);

// "fnv1a64:<16 hex digits>" of the canonical text of the experiment name, every resolved
// parameter (sorted by key, shortest exact numbers) and the contact models; not the seed. Scene
// options that have no effect with the other keys (inactive_scene_options, soil_model.hpp) are
// left out, so a scene that does not use them keeps the hash it had before they existed.
[[nodiscard]] std::string scene_hash(const ResolvedParameters& parameters);

// Builds, runs and measures one experiment. Same parameters and seed: the same observables, bit
// for bit. Throws ParameterError for bad parameters, tilth::Error when the run cannot give its
// observables (e.g. a lump that never slides below max_angle).
[[nodiscard]] ExperimentResult run_experiment(const std::string& experiment, const ParameterSet& parameters, std::uint64_t seed,
                                              const RunOptions& options = {});
[[nodiscard]] ExperimentResult run_experiment(const ResolvedParameters& parameters, std::uint64_t seed, const RunOptions& options = {});

// Runs with seeds seed, seed + 1, ... and combines them (combine_repeats).
[[nodiscard]] std::vector<ExperimentResult> run_repeats(const ResolvedParameters& parameters, std::uint64_t first_seed, int repeats,
                                                        const RunOptions& options = {});
// One record from repeats of the same experiment and parameters: per observable the mean and
// sample sd of the repeats' values, n = the repeats that measured it. The model is the
// first's, with repeats = their number; no run description. Throws tilth::Error for an empty
// list or results of different scenes.
[[nodiscard]] ObservableRecord combine_repeats(const std::vector<ExperimentResult>& results);

// --- building blocks for the experiments' sources ---

// A result with the record's experiment, conditions and model filled in.
[[nodiscard]] ExperimentResult start_result(const ResolvedParameters& parameters, std::uint64_t seed,
                                            const std::vector<PluginUse>& plugins);
// Adds a progress reporter, a VTK writer (under output_directory/frames/<phase>) and the
// options' observers, as asked.
void attach_observers(Simulation& simulation, const RunOptions& options, const std::string& phase, std::optional<double> end_time,
                      ExperimentResult& result);
// Notes the spheres the simulation's sources created inside its geometry (insertion_overlaps()),
// if any: the experiment's insertion region reached into a body at these parameters, and such
// spheres are pushed out at speed. Call once a phase's sources have finished.
void note_insertion_overlaps(const Simulation& simulation, ExperimentResult& result);
// An observable with one value (sd not estimated, n = 1).
[[nodiscard]] Observable single(std::string name, double value, std::string unit);

// The three experiments' definitions (their sources: repose_funnel.cpp, rod_drop.cpp, slope_friction.cpp).
[[nodiscard]] const ExperimentDefinition& repose_funnel_definition();
[[nodiscard]] const ExperimentDefinition& rod_drop_definition();
[[nodiscard]] const ExperimentDefinition& slope_friction_definition();

}  // namespace tilth::experiments
