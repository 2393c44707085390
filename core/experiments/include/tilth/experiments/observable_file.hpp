// SPDX-License-Identifier: MIT
#pragma once
// The observable-file format of shared/design/experiments.md, for physical measurements and
// simulated runs alike, so any two files compare directly:
//
//   source: physical            # or: simulation
//   description: ...            # optional
//   records:
//     - experiment: repose-funnel
//       conditions: {particles: 24000, outlet_height: 0.10}
//       observables:
//         repose_angle: {value: 36.03, sd: null, n: 5, unit: deg}
//       model:                  # simulation records only, required there
//         plugins: [{materials: soil-soil, model: jkr, origin: tilth_jkr.so}, ...]
//         parameters: {soil_restitution: 0.522, ...}   # the complete resolved set
//         scene_hash: fnv1a64:0123456789abcdef
//         seed: 1
//         repeats: 5            # optional: seeds 1..5 combined (mean, sd over the repeats)
//       run: {stop_reason: at_rest, simulated_time: 2.31, steps: 161000, time_step: 1.43e-05, particles: 3000}
//                               # optional, simulation records only
//
// Names are snake_case; values SI unless the unit says otherwise (angles in degrees). `sd` is
// a number >= 0 or null (not estimated); `n` is the number of values the estimate combines
// (>= 1). `bound: lower` (optional) marks a censored value: the quantity exceeds `value` (the
// experiment reached its limit first). The reader checks all of this and reports errors as `FILE:LINE:COLUMN: KEY: what`,
// where KEY is the path to the value (e.g. `records[1].observables.repose_angle.sd`).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tilth/error.hpp"
#include "tilth/experiments/parameters.hpp"
#include "tilth/experiments/pile_measurement.hpp"  // Estimate, Observable

namespace tilth::experiments {

// A malformed observable file; what() starts with `FILE:LINE:COLUMN: KEY:`.
class ObservableFileError : public Error {
 public:
  ObservableFileError(const std::string& message, std::string file, int line, std::string key)
      : Error(message), file_(std::move(file)), line_(line), key_(std::move(key)) {}
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] int line() const { return line_; }  // 1-based; 0 when unknown
  [[nodiscard]] const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

// One contact model used by a simulated run: which material pair, which model, and the file
// (or "built-in") that provided it.
struct PluginUse {
  std::string materials;  // "soil-soil", "soil-65mn", ...
  std::string model;      // "jkr", "hertz_mindlin"
  std::string origin;     // plugin file name

  friend bool operator==(const PluginUse&, const PluginUse&) = default;
};

struct ModelDescription {
  std::vector<PluginUse> plugins;
  std::vector<std::pair<std::string, Value>> parameters;  // the complete resolved set, in order
  std::string scene_hash;                                 // "fnv1a64:" + 16 hex digits
  std::uint64_t seed = 0;
  // Runs combined into the record, with seeds seed, seed + 1, ... (written only when > 1).
  std::uint64_t repeats = 1;

  friend bool operator==(const ModelDescription&, const ModelDescription&) = default;
};

// How the run ended (simulated records); wall time is deliberately not here, so that the same
// seed writes the same file.
struct RunDescription {
  std::string stop_reason;
  double simulated_time = 0.0;  // s
  std::uint64_t steps = 0;
  double time_step = 0.0;       // s
  std::uint64_t particles = 0;  // at the end

  friend bool operator==(const RunDescription&, const RunDescription&) = default;
};

struct ObservableRecord {
  std::string experiment;
  std::vector<std::pair<std::string, Value>> conditions;
  std::vector<Observable> observables;
  std::optional<ModelDescription> model;  // simulation records
  std::optional<RunDescription> run;      // simulation records, optional
  int line = 0;  // 1-based line where the record starts in the file it was read from; 0: not read from one

  [[nodiscard]] const Observable* find(std::string_view name) const;
  // The condition's value, or nullptr.
  [[nodiscard]] const Value* condition(std::string_view key) const;
};

struct ObservableFile {
  std::string source = "simulation";  // "physical" or "simulation"
  std::string description;            // optional (empty: not written)
  std::vector<ObservableRecord> records;
};

// Reads and checks a file. Throws ObservableFileError (file, line, key) for malformed content
// and tilth::Error when the file cannot be read.
[[nodiscard]] ObservableFile read_observable_file(const std::filesystem::path& file);
// The same from text; `name` stands for the file in messages.
[[nodiscard]] ObservableFile parse_observable_file(const std::string& text, const std::string& name);

// YAML in the layout above: flow mappings for conditions, observables and parameters, numbers
// in their shortest exact form (with a decimal point before any exponent, so YAML 1.1 readers
// see floats too), sd NaN as null. Throws tilth::Error when a value cannot be written (a
// non-finite value, n < 1, a name that is not snake_case, a simulation record without model).
[[nodiscard]] std::string format_observable_file(const ObservableFile& file);
void write_observable_file(const ObservableFile& file, const std::filesystem::path& path);

// 64-bit FNV-1a of a byte string, as 16 lower-case hex digits.
[[nodiscard]] std::string fnv1a64_hex(std::string_view bytes);

}  // namespace tilth::experiments
