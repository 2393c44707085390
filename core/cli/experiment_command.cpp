// SPDX-License-Identifier: MIT
// `tilth experiment`: runs a virtual experiment (tilth/experiments/experiments.hpp) and writes
// its observables.
//   tilth experiment --list
//   tilth experiment NAME --help
//   tilth experiment NAME [--set key=value]... [--seed S] [--repeats N] [--frames INTERVAL] [--quiet] --out DIR
// DIR gets observables.yaml (the observable-file format), run.yaml (wall time, stop reason,
// notes, files), the funnel's silhouette.png and profile_fit.png, and VTK frames with --frames.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tilth/error.hpp"
#include "tilth/experiments/experiments.hpp"
#include "tilth/experiments/observable_file.hpp"

namespace {

namespace fs = std::filesystem;
namespace ex = tilth::experiments;

constexpr const char* experiment_usage = R"(usage:
  tilth experiment --list
  tilth experiment NAME --help
  tilth experiment NAME [--set key=value]... [--seed S] [--repeats N] [--frames INTERVAL] [--quiet] --out DIR
    --set key=value   a parameter (see NAME --help); repeatable
    --seed S          random seed (default 1); the same seed gives the same observables
    --repeats N       run seeds S .. S+N-1 and report the mean and sd over them
    --frames INTERVAL write VTK frames every INTERVAL simulated seconds under DIR/frames
    --quiet           no progress line
)";

std::uint64_t whole_number(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  unsigned long long value = 0;
  try {
    value = std::stoull(text, &used);
  } catch (...) {
    used = 0;
  }
  if (text.empty() || text[0] == '-' || used != text.size()) throw tilth::Error(fmt::format("{} expects a whole number, got '{}'", option, text));
  return value;
}

double positive_number(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (...) {
    used = 0;
  }
  if (used != text.size() || !(value > 0.0) || !std::isfinite(value))
    throw tilth::Error(fmt::format("{} expects a positive number of seconds, got '{}'", option, text));
  return value;
}

std::string yaml_quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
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
  for (std::size_t k = 1; k < args.size(); ++k) {
    const std::string& arg = args[k];
    auto value = [&]() -> const std::string& {
      if (k + 1 >= args.size()) throw tilth::Error(fmt::format("{} needs a value", arg));
      return args[++k];
    };
    if (arg == "--help" || arg == "-h") {
      fmt::print("{}: {}\nscale: {}\nparameters (--set key=value):\n{}", definition.name, definition.summary, definition.scale,
                 ex::describe_parameters(definition.parameters()));
      return 0;
    }
    if (arg == "--set") parameters.assign(value());
    else if (arg == "--seed") seed = whole_number(arg, value());
    else if (arg == "--repeats") {
      const std::uint64_t n = whole_number(arg, value());
      if (n < 1 || n > 10000) throw tilth::Error(fmt::format("--repeats must be 1 .. 10000, got {}", n));
      repeats = static_cast<int>(n);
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
  // Resolve before creating anything, so a bad key costs nothing.
  const ex::ResolvedParameters resolved = ex::resolve_parameters(definition.name, parameters);
  fs::create_directories(out);
  options.output_directory = out;

  const std::vector<ex::ExperimentResult> results = ex::run_repeats(resolved, seed, repeats, options);
  ex::ObservableFile file;
  file.source = "simulation";
  file.description = repeats > 1 ? fmt::format("tilth experiment {}, seeds {} .. {} combined", definition.name, seed, seed + static_cast<std::uint64_t>(repeats) - 1)
                                 : fmt::format("tilth experiment {}, seed {}", definition.name, seed);
  file.records.push_back(ex::combine_repeats(results));
  ex::write_observable_file(file, out / "observables.yaml");

  std::ofstream run(out / "run.yaml");
  run << fmt::format("# tilth experiment: how the runs went (not part of the observables)\nexperiment: {}\nscene_hash: {}\nruns:\n", definition.name,
                     ex::scene_hash(resolved));
  double wall = 0.0;
  for (const auto& r : results) {
    wall += r.wall_seconds;
    const auto& rd = r.record.run;
    run << fmt::format("  - seed: {}\n    wall_time_s: {:.6g}\n", r.record.model->seed, r.wall_seconds);
    if (rd)
      run << fmt::format("    stop_reason: {}\n    simulated_time_s: {:.9g}\n    steps: {}\n    time_step_s: {:.9g}\n    particles: {}\n",
                         rd->stop_reason, rd->simulated_time, rd->steps, rd->time_step, rd->particles);
    run << "    notes:" << (r.notes.empty() ? " []\n" : "\n");
    for (const auto& note : r.notes) run << "      - " << yaml_quoted(note) << "\n";
    run << "    files:" << (r.files.empty() ? " []\n" : "\n");
    for (const auto& f : r.files) run << "      - " << yaml_quoted(f.string()) << "\n";
  }
  run.close();
  if (!run) throw tilth::Error(fmt::format("writing {} failed", (out / "run.yaml").string()));

  fmt::print("{} ({}), seed {}{}: {:.1f} s wall\n", definition.name, ex::scene_hash(resolved), seed,
             repeats > 1 ? fmt::format(" .. {}", seed + static_cast<std::uint64_t>(repeats) - 1) : "", wall);
  print_observables(file.records.front());
  for (const auto& r : results)
    for (const auto& note : r.notes) fmt::print("  note (seed {}): {}\n", r.record.model->seed, note);
  fmt::print("wrote {}\n", (out / "observables.yaml").string());
  return 0;
}
