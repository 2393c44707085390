// SPDX-License-Identifier: MIT
// `tilth experiment`: runs a virtual experiment (tilth/experiments/experiments.hpp) and writes
// its observables.
//   tilth experiment --list
//   tilth experiment NAME --help
//   tilth experiment NAME [--set key=value]... [--series key=v1,v2,...] [--seed S] [--repeats N]
//                         [--frames INTERVAL] [--threads N] [--quiet] --out DIR
// DIR gets observables.yaml (the observable-file format: one record per series point), run.yaml
// (wall time, stop reason, notes, files), the funnel's silhouette.png and profile_fit.png, and VTK
// frames with --frames; with --series each point's pictures and frames go to DIR/KEY_VALUE/.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "tilth/error.hpp"
#include "tilth/experiments/experiments.hpp"
#include "tilth/experiments/observable_file.hpp"

namespace {

namespace fs = std::filesystem;
namespace ex = tilth::experiments;

constexpr const char* experiment_usage = R"(usage:
  tilth experiment --list
  tilth experiment NAME --help
  tilth experiment NAME [--set key=value]... [--series key=v1,v2,...] [--seed S] [--repeats N]
                        [--frames INTERVAL] [--threads N] [--quiet] --out DIR
    --set key=value   a parameter (see NAME --help); repeatable
    --series key=v1,v2,...  a condition series: one record per value of the key
    --seed S          random seed (default 1); the same seed gives the same observables
    --repeats N       run seeds S .. S+N-1 and report the mean and sd over them
    --frames INTERVAL write VTK frames every INTERVAL simulated seconds under DIR/frames
    --threads N       stepping threads (the observables do not depend on it)
    --quiet           no progress line
)";

using tilth::cli::whole_number;

double positive_number(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (...) {
    used = 0;
  }
  if (used != text.size() || !(value > 0.0) || !std::isfinite(value))
    throw tilth::cli::UsageError(fmt::format("{} expects a positive number of seconds, got '{}'", option, text));
  return value;
}

void print_observables(const ex::ObservableRecord& record) {
  for (const auto& o : record.observables) {
    const std::string sd = std::isfinite(o.estimate.sd) ? fmt::format(" +- {:.4g}", o.estimate.sd) : "";
    fmt::print("  {:<26} {:>12.6g}{} {} (n = {})\n", o.name, o.estimate.value, sd, o.unit, o.estimate.n);
  }
}

}  // namespace

int experiment_command(const std::vector<std::string>& args) {
  if (args.empty()) {
    fmt::print(stderr, "tilth: experiment needs a name\n{}", experiment_usage);
    return 2;
  }
  if (args[0] == "--list" || args[0] == "--help" || args[0] == "-h") {
    if (args[0] != "--list") fmt::print("{}\n", experiment_usage);
    fmt::print("experiments:\n");
    for (const auto& d : ex::experiment_definitions()) fmt::print("  {:<16} {}\n  {:<16} scale: {}\n", d.name, d.summary, "", d.scale);
    return 0;
  }
  const ex::ExperimentDefinition& definition = ex::experiment_definition(args[0]);
  ex::ParameterSet parameters;
  std::uint64_t seed = 1;
  int repeats = 1;
  ex::RunOptions options;
  options.progress = true;
  fs::path out;
  std::string series_key;
  std::vector<std::string> series_values;
  for (std::size_t k = 1; k < args.size(); ++k) {
    const std::string& arg = args[k];
    auto value = [&]() -> const std::string& {
      if (k + 1 >= args.size()) throw tilth::cli::UsageError(fmt::format("{} needs a value", arg));
      return args[++k];
    };
    if (arg == "--help" || arg == "-h") {
      fmt::print("{}: {}\nscale: {}\nparameters (--set key=value):\n{}", definition.name, definition.summary, definition.scale,
                 ex::describe_parameters(definition.parameters()));
      fmt::print("observables (those a run could measure):\n");
      for (const auto& spec : definition.observables()) fmt::print("  {} ({})\n", spec.name, spec.unit);
      return 0;
    }
    if (arg == "--set") parameters.assign(value());
    else if (arg == "--seed") seed = whole_number(arg, value());
    else if (arg == "--repeats") {
      const std::uint64_t n = whole_number(arg, value());
      if (n < 1 || n > 10000) throw tilth::cli::UsageError(fmt::format("--repeats must be 1 .. 10000, got {}", n));
      repeats = static_cast<int>(n);
    } else if (arg == "--series") {
      const std::string& text = value();
      const auto equals = text.find('=');
      if (!series_key.empty()) throw tilth::cli::UsageError("--series can be given once");
      if (equals == std::string::npos || equals == 0 || equals + 1 == text.size())
        throw tilth::cli::UsageError(fmt::format("--series expects key=v1,v2,..., got '{}'", text));
      series_key = text.substr(0, equals);
      std::size_t start = equals + 1;
      while (start <= text.size()) {
        const auto comma = std::min(text.find(',', start), text.size());
        if (comma == start) throw tilth::cli::UsageError(fmt::format("--series {}: an empty value", series_key));
        series_values.push_back(text.substr(start, comma - start));
        start = comma + 1;
      }
    } else if (arg == "--threads") {
      options.threads = tilth::cli::thread_count(arg, value());
    } else if (arg == "--frames") options.frame_interval = positive_number(arg, value());
    else if (arg == "--out") out = value();
    else if (arg == "--quiet") options.progress = false;
    else {
      fmt::print(stderr, "tilth: experiment: unexpected argument '{}'\n{}", arg, experiment_usage);
      return 2;
    }
  }
  if (out.empty()) {
    fmt::print(stderr, "tilth: experiment needs --out DIR\n{}", experiment_usage);
    return 2;
  }
  // Resolve every point before running anything, so a bad key or value costs nothing.
  if (series_values.empty()) series_values.push_back("");
  std::vector<ex::ResolvedParameters> points;
  for (const auto& v : series_values) {
    ex::ParameterSet point = parameters;
    if (!series_key.empty()) {
      if (parameters.contains(series_key)) throw tilth::cli::UsageError(fmt::format("{} is given both by --set and by --series", series_key));
      point.assign(series_key + "=" + v);
    }
    points.push_back(ex::resolve_parameters(definition.name, point));
  }
  fs::create_directories(out);

  std::vector<ex::ExperimentResult> results;
  ex::ObservableFile file;
  file.source = "simulation";
  const std::string seeds = repeats > 1 ? fmt::format("seeds {} .. {} combined", seed, seed + static_cast<std::uint64_t>(repeats) - 1)
                                        : fmt::format("seed {}", seed);
  file.description = series_key.empty() ? fmt::format("tilth experiment {}, {}", definition.name, seeds)
                                        : fmt::format("tilth experiment {}, series over {}, {}", definition.name, series_key, seeds);
  for (std::size_t k = 0; k < points.size(); ++k) {
    ex::RunOptions each = options;
    each.output_directory = series_key.empty() ? out : out / fmt::format("{}_{}", series_key, series_values[k]);
    const auto point_results = ex::run_repeats(points[k], seed, repeats, each);
    file.records.push_back(ex::combine_repeats(point_results));
    results.insert(results.end(), point_results.begin(), point_results.end());
  }
  ex::write_observable_file(file, out / "observables.yaml");

  std::ofstream run(out / "run.yaml");
  run << fmt::format("# tilth experiment: how the runs went (not part of the observables)\nexperiment: {}\nthreads: {}\nruns:\n", definition.name,
                     options.threads);
  double wall = 0.0;
  for (const auto& r : results) {
    wall += r.wall_seconds;
    const auto& rd = r.record.run;
    run << fmt::format("  - seed: {}\n    scene_hash: {}\n    wall_time_s: {:.6g}\n", r.record.model->seed, r.record.model->scene_hash, r.wall_seconds);
    if (rd)
      run << fmt::format("    stop_reason: {}\n    simulated_time_s: {:.9g}\n    steps: {}\n    time_step_s: {:.9g}\n    particles: {}\n",
                         rd->stop_reason, rd->simulated_time, rd->steps, rd->time_step, rd->particles);
    run << "    notes:" << (r.notes.empty() ? " []\n" : "\n");
    for (const auto& note : r.notes) run << "      - " << tilth::cli::yaml_quoted(note) << "\n";
    run << "    files:" << (r.files.empty() ? " []\n" : "\n");
    for (const auto& f : r.files) run << "      - " << tilth::cli::yaml_quoted(f.string()) << "\n";
  }
  run.close();
  if (!run) throw tilth::Error(fmt::format("writing {} failed", (out / "run.yaml").string()));

  fmt::print("{}, {}: {:.1f} s wall\n", definition.name, seeds, wall);
  for (const auto& record : file.records) {
    std::string conditions;
    for (const auto& [key, v] : record.conditions) conditions += fmt::format("{}{} = {}", conditions.empty() ? "" : ", ", key, ex::format_value(v));
    fmt::print(" {} ({})\n", conditions, record.model->scene_hash);
    print_observables(record);
  }
  for (const auto& r : results)
    for (const auto& note : r.notes) fmt::print("  note ({}, seed {}): {}\n", r.record.model->scene_hash, r.record.model->seed, note);
  fmt::print("wrote {}\n", (out / "observables.yaml").string());
  return 0;
}
