// SPDX-License-Identifier: MIT
#include "tilth/experiments/experiments.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "tilth/experiments/soil_model.hpp"
#include "tilth/observers.hpp"

namespace tilth::experiments {

const std::vector<ExperimentDefinition>& experiment_definitions() {
  static const std::vector<ExperimentDefinition> all = {repose_funnel_definition(), rod_drop_definition(), slope_friction_definition()};
  return all;
}

const ExperimentDefinition& experiment_definition(const std::string& name) {
  for (const auto& d : experiment_definitions())
    if (d.name == name) return d;
  std::string names;
  for (const auto& d : experiment_definitions()) names += (names.empty() ? "" : ", ") + d.name;
  throw Error(fmt::format("unknown experiment '{}'; the experiments are: {}", name, names));
}

ObservableSpec observable_spec(const std::string& experiment, const std::string& name) {
  const auto specs = experiment_definition(experiment).observables();
  for (const auto& spec : specs)
    if (spec.name == name) return spec;
  std::string names;
  for (const auto& spec : specs) names += (names.empty() ? "" : ", ") + spec.name;
  throw Error(fmt::format("{} reports no observable '{}'; it reports: {}", experiment, name, names));
}

ResolvedParameters resolve_parameters(const std::string& experiment, const ParameterSet& requested) {
  const ExperimentDefinition& definition = experiment_definition(experiment);
  ResolvedParameters resolved = resolve_against(definition.name, definition.parameters(), requested);
  check_soil_model(resolved);
  definition.derive(resolved);
  for (const auto& spec : resolved.specs())
    if (!resolved.has_value(spec.key))
      throw Error(fmt::format("{}: internal error: parameter '{}' was not derived", experiment, spec.key));
  return resolved;
}

std::string scene_hash(const ResolvedParameters& parameters) {
  auto sorted = parameters.all();
  // Scene options without effect are left out: such a scene is the one hashed before they existed.
  const auto inactive = inactive_scene_options(parameters);
  std::erase_if(sorted, [&](const auto& entry) { return std::find(inactive.begin(), inactive.end(), entry.first) != inactive.end(); });
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string canonical = "tilth-experiment/1\nexperiment=" + parameters.experiment() + "\n";
  for (const auto& [key, value] : sorted) canonical += key + "=" + format_value(value) + "\n";
  // The force laws are part of the scene: the same numbers under another model are another scene.
  canonical += "model.soil-soil=jkr\nmodel.soil-wall=hertz_mindlin\n";
  return "fnv1a64:" + fnv1a64_hex(canonical);
}

ExperimentResult run_experiment(const ResolvedParameters& parameters, std::uint64_t seed, const RunOptions& options) {
  const ExperimentDefinition& definition = experiment_definition(parameters.experiment());
  if (options.frame_interval && !(*options.frame_interval > 0.0))
    throw Error(fmt::format("the frame interval must be positive, got {}", *options.frame_interval));
  if (options.frame_interval && !options.output_directory) throw Error("VTK frames need an output directory");
  if (options.output_directory) std::filesystem::create_directories(*options.output_directory);
  const auto started = std::chrono::steady_clock::now();
  ExperimentResult result = definition.run(parameters, seed, options);
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

ExperimentResult run_experiment(const std::string& experiment, const ParameterSet& parameters, std::uint64_t seed, const RunOptions& options) {
  return run_experiment(resolve_parameters(experiment, parameters), seed, options);
}

std::vector<ExperimentResult> run_repeats(const ResolvedParameters& parameters, std::uint64_t first_seed, int repeats, const RunOptions& options) {
  if (repeats < 1) throw Error(fmt::format("repeats must be at least 1, got {}", repeats));
  std::vector<ExperimentResult> results;
  for (int k = 0; k < repeats; ++k) {
    RunOptions each = options;
    // Each repeat's pictures and frames in a folder of its own.
    if (options.output_directory && repeats > 1) each.output_directory = *options.output_directory / fmt::format("seed_{}", first_seed + static_cast<std::uint64_t>(k));
    results.push_back(run_experiment(parameters, first_seed + static_cast<std::uint64_t>(k), each));
  }
  return results;
}

ObservableRecord combine_repeats(const std::vector<ExperimentResult>& results) {
  if (results.empty()) throw Error("combine_repeats: no results");
  const ObservableRecord& first = results.front().record;
  if (results.size() == 1) return first;
  for (const auto& r : results)
    if (r.record.experiment != first.experiment || !r.record.model || !first.model || r.record.model->scene_hash != first.model->scene_hash)
      throw Error("combine_repeats: the results are not repeats of one scene (experiment or scene hash differ)");
  ObservableRecord combined;
  combined.experiment = first.experiment;
  combined.conditions = first.conditions;
  combined.model = first.model;
  combined.model->repeats = results.size();
  // Observables in the order of their first appearance.
  std::vector<std::string> names;
  std::map<std::string, std::string> units;
  for (const auto& r : results)
    for (const auto& o : r.record.observables)
      if (!units.count(o.name)) names.push_back(o.name), units[o.name] = o.unit;
  for (const auto& name : names) {
    std::vector<double> values;
    bool lower_bound = false;  // one censored repeat makes the mean a lower bound
    for (const auto& r : results)
      if (const Observable* o = r.record.find(name)) {
        values.push_back(o->estimate.value);
        lower_bound = lower_bound || o->estimate.lower_bound;
      }
    double mean = 0.0;
    for (double v : values) mean += v;
    mean /= static_cast<double>(values.size());
    double sd = not_measured;
    if (values.size() > 1) {
      double sum = 0.0;
      for (double v : values) sum += (v - mean) * (v - mean);
      sd = std::sqrt(sum / static_cast<double>(values.size() - 1));
    }
    combined.observables.push_back({name, {mean, sd, static_cast<int>(values.size()), lower_bound}, units[name]});
  }
  return combined;
}

ExperimentResult start_result(const ResolvedParameters& parameters, std::uint64_t seed, const std::vector<PluginUse>& plugins) {
  ExperimentResult result;
  result.record.experiment = parameters.experiment();
  result.record.conditions = parameters.conditions();
  ModelDescription model;
  model.plugins = plugins;
  model.parameters = parameters.all();
  model.scene_hash = scene_hash(parameters);
  model.seed = seed;
  result.record.model = std::move(model);
  return result;
}

void attach_observers(Simulation& simulation, const RunOptions& options, const std::string& phase, std::optional<double> end_time,
                      ExperimentResult& result) {
  if (options.progress) {
    fmt::print(stderr, "tilth: {}: {}\n", result.record.experiment, phase);
    simulation.add_observer(std::make_shared<ProgressReporter>(end_time));
  }
  if (options.frame_interval && options.output_directory) {
    const auto directory = *options.output_directory / "frames" / phase;
    std::filesystem::create_directories(directory);
    simulation.add_observer(std::make_shared<VtkWriter>(directory, *options.frame_interval));
    result.files.push_back(directory);
  }
  for (const auto& observer : options.observers) simulation.add_observer(observer);
}

void note_insertion_overlaps(const Simulation& simulation, ExperimentResult& result) {
  const InsertionOverlaps& inside = simulation.insertion_overlaps();
  if (inside.particles == 0) return;
  result.notes.push_back(inside.summary() +
                         ": the experiment's insertion region reached into its geometry at these parameters; such spheres are pushed "
                         "out at speed and disturb the sample");
}

Observable single(std::string name, double value, std::string unit) { return Observable{std::move(name), {value, not_measured, 1}, std::move(unit)}; }

}  // namespace tilth::experiments
