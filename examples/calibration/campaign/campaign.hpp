// SPDX-License-Identifier: MIT
#pragma once
// A calibration campaign: the physical measurements, the virtual experiment and scale to
// simulate, the factors with their ranges, and the stages (screening -> steepest ascent ->
// Box-Behnken -> optimisation to the target -> verification). Read from YAML (see
// examples/calibration/campaigns/paper_small.yaml for every key) and checked completely
// before any simulation: bad input names the file, line and key.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tilth/experiments/observable_file.hpp"

namespace tilth::calibration::campaign {

// Bad campaign input; what() is "FILE:LINE:COLUMN: KEY: what" (line 0 when unknown).
class CampaignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Factor {
  std::string symbol;     // the letter in tables ("G")
  std::string parameter;  // the experiment parameter it sets ("surface_energy")
  double low = 0.0;       // screening levels, coded -1 and +1
  double high = 0.0;
  // The physically valid interval from the experiment's ParameterSpec: steepest-ascent steps
  // and the Box-Behnken box are clipped to it, so no run asks for an invalid value.
  double valid_min = 0.0;
  double valid_max = 0.0;
};

// Fixed parameters of one experiment (scale, particle size, geometry), as key=value text.
using Settings = std::vector<std::pair<std::string, std::string>>;

struct Target {
  std::string experiment;   // "repose-funnel"
  std::string observable;   // "repose_angle"
  double value = 0.0;       // from the measurement file
  double sd = 0.0;          // from the file, or the campaign's `sd` where the file has none
  std::string unit;
  std::string sd_source;    // "measurement file" or "campaign file (assumed)"
};

struct Verification {
  std::string experiment;
  std::string observable;
  double measured = 0.0;
  // The measurement's sd (the target's where this is the target observable, so a stated one
  // counts); NaN where the file gives none, and the verdict then says so.
  double measured_sd = 0.0;
  int measured_n = 1;  // tests the measured mean combines
  std::string unit;
  int replicates = 1;
  // The seed paper's own simulated value at its optimum, for the side-by-side (NaN: none).
  double paper_value = 0.0;
  bool has_paper_value = false;
};

struct Campaign {
  std::filesystem::path file;  // where it was read from
  std::string name;
  std::string description;
  std::uint64_t seed = 1;      // run seeds derive from it
  std::filesystem::path measurements;
  Target target;
  std::vector<std::pair<std::string, Settings>> settings;  // per experiment
  std::vector<Factor> factors;
  // What the report and the start say about the inputs, not refused: where the measurements'
  // conditions (a record's `conditions:`) differ from the simulated experiments' (the settings
  // and the defaults; a small-scale campaign against full-scale measurements is a deliberate
  // choice), or a stated target sd that the measurement file's replaces.
  std::vector<std::string> input_notes;

  // Screening: Plackett-Burman with `screening_runs` runs, `screening_centre` centre
  // replicates (different seeds: real pure error), factors with p < `screening_alpha` go on,
  // at most `screening_max`; `steepest_factors` (if set) chooses them by hand instead.
  int screening_runs = 12;
  int screening_centre = 3;
  double screening_alpha = 0.05;
  int screening_max = 4;
  std::vector<std::string> steepest_factors;
  // Steepest ascent: rule "sign" (the paper: each moving factor `steepest_step` coded units
  // per run) or "proportional"; start "corner" (each moving factor at the end opposite to its
  // direction, as Table 7) or "centre".
  std::string steepest_rule = "sign";
  double steepest_step = 0.5;
  int steepest_runs = 5;
  std::string steepest_start = "corner";
  // Which path step the Box-Behnken box is centred on (1-based); 0 = the closest to target.
  int bbd_centre_step = 0;
  int bbd_centre = 5;
  std::string bbd_model = "quadratic";
  bool bbd_reduce = true;
  std::vector<Verification> verification;
  std::optional<std::filesystem::path> paper_data;  // the paper's tables, for side by side

  [[nodiscard]] const Settings& settings_for(const std::string& experiment) const;
  [[nodiscard]] const Factor& factor(const std::string& symbol) const;
};

// Reads and checks the campaign: experiments exist, factor parameters are parameters of the
// target experiment and their ranges lie in the physically valid range, every fixed setting
// resolves, the measurement file exists and holds the target (with an sd) and the verified
// observables. Throws CampaignError.
[[nodiscard]] Campaign load_campaign(const std::filesystem::path& file);

// A measured record's conditions as a reader writes them, "key = value, ..." ("" without any):
// for the notes and messages of the campaign and the diagnosis.
[[nodiscard]] std::string conditions_text(const tilth::experiments::ObservableRecord& record);

// The embedded default (paper_small.yaml) and its measurement file, written into `directory`
// so the output folder records what was run; returns the campaign file's path.
[[nodiscard]] std::filesystem::path write_embedded_campaign(const std::filesystem::path& directory, bool full_scale);

}  // namespace tilth::calibration::campaign
