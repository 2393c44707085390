// SPDX-License-Identifier: MIT
#pragma once
// Twin experiments: the diagnosis proven on data with a hidden truth (gap-diagnosis.md,
// "Validation on withheld-effect data"). generate_twins draws truths (no effect, one effect of
// the catalog, two effects, or a decoy the calibration absorbs; magnitudes down to the
// detection limit), simulates every observable with them, adds measurement noise of a stated
// size and returns the measurements and the sealed answers apart; score_twins compares
// diagnoses with the answers and gives the suite's figures.
#include <cstdint>
#include <string>
#include <vector>

#include "tilth_calibrate/diagnosis.hpp"

namespace tilth::calibration::diagnosis {

struct TwinOptions {
  int cases = 20;
  std::uint64_t seed = 1;
  // Measurement sd of each observable: this fraction of its spread (sd) over the baseline's
  // calibration box, estimated from `noise_reference_runs` baseline runs at seeded points.
  double noise_fraction = 0.08;
  int noise_reference_runs = 16;
  // Repeats of each case's truth (seeds seed, seed + 1, ...), averaged as a laboratory averages
  // repeated tests: the file states the mean, the sd of one repeat and the count, so the
  // diagnosis counts the simulator's seed noise and the measurement noise once per repeat.
  int repeats = 1;
  // Shares of the truth categories (normalised): none, one effect, two effects, decoy.
  double share_none = 0.2, share_one = 0.5, share_two = 0.15, share_decoy = 0.15;
  // An effect's magnitude (its parameter's distance from off over the range) is drawn in
  // [minimum_magnitude, 1]; the low end is near the detection limit. Decoys: magnitude in
  // [0.2, 0.6] with theta* in the middle half of the box, so the calibration can absorb them.
  double minimum_magnitude = 0.15;
  // Effects a truth may use (empty: the whole catalog), and the decoys (empty: the simulator's
  // truth effects that are not in the catalog).
  std::vector<std::string> effects;
  std::vector<std::string> decoys;
};

struct TwinAnswer {
  int index = 0;
  std::uint64_t seed = 0;
  std::string category;            // "none", "effect", "two-effects", "decoy"
  ModelSpec truth;                 // its effects (decoys included)
  std::vector<double> parameters;  // theta* then phi*, in units
  double magnitude = 0.0;          // the smallest effect magnitude (0 for none)
  // Verdict labels that count as right at top 1 (see verdict_label).
  std::vector<std::string> accepted;
};

struct TwinCase {
  TwinAnswer answer;                      // sealed: written apart, never shown to the diagnosis
  std::vector<Measurement> measurements;  // what the diagnosis sees
};

// The stated measurement sd of each simulator observable (TwinOptions::noise_fraction).
[[nodiscard]] std::vector<double> twin_measurement_sd(Simulator& simulator, const TwinOptions& options);

// The truths are simulated on `truth_simulator` where given (a DEM simulator with a run store
// of its own, sealed beside the answers: the store the diagnosis opens then holds no run of a
// hidden truth), else on `simulator`, which runs the noise-reference runs.
[[nodiscard]] std::vector<TwinCase> generate_twins(Simulator& simulator, const TwinOptions& options, Simulator* truth_simulator = nullptr);

// The verdict as one label: "none" (no effect needed), an effect name, "a+b" (two effects),
// "not-identifiable", "none-of-the-candidates".
[[nodiscard]] std::string verdict_label(const Verdict& verdict);
// The truth as the label a perfect diagnosis gives ("none" for no effect and for decoys).
[[nodiscard]] std::string truth_label(const TwinAnswer& answer);

struct TwinOutcome {
  TwinAnswer answer;
  std::string verdict;               // verdict_label
  std::vector<std::string> ranking;  // Verdict::ranking
  bool top1 = false, top2 = false;
  double held_out_before = 0.0, held_out_after = 0.0, shrinkage = 0.0;
  std::vector<double> recovered;     // fitted effect parameters when the named effect is the truth's
  std::string ablation_verdict;      // with repose-angle data alone ("" when not run)
  bool ablation_top1 = false;
};

[[nodiscard]] TwinOutcome score_case(const TwinAnswer& answer, const Diagnosis& diagnosis, const Diagnosis* ablation);

// An effect case whose calibrated baseline leaves a held-out gap G before of at least this
// (an rms z) is one the experiments show: only there can the gap shrink. A figure about the
// suite, not a rule of the diagnosis; proposed after the first two DEM suites had been scored
// (thirteenth session), so the figures over it describe those suites rather than test them.
inline constexpr double visible_gap = 2.0;

struct TwinSummary {
  int cases = 0;
  double top1 = 0.0, top2 = 0.0;       // shares of all cases
  int none_cases = 0;
  double false_alarm = not_a_number;   // share of "none" truths given any other verdict (NaN: no such truth)
  int effect_cases = 0;                // truths with an effect (one or two)
  double median_shrinkage = not_a_number;  // held-out gap shrinkage over those that have one (NaN: none)
  int shrinkage_cases = 0;                 // effect cases with a held-out shrinkage (two groups or more)
  double share_halved = 0.0;           // of those, the share with shrinkage >= 0.5
  double ablation_top1 = -1.0;         // -1: no ablation run
  int ablation_cases = 0;              // the cases with an ablation (all of them, unless some are missing)
  std::vector<std::string> truth_labels, verdict_labels;
  std::vector<std::vector<int>> confusion;  // [truth][verdict]
  // Detection power: share of effect truths named at top 1, by magnitude bin.
  std::vector<std::pair<std::string, std::pair<int, int>>> power;  // bin -> (named, cases)
  // The same by the held-out gap G before the effect leaves (its size as the experiments see it).
  std::vector<std::pair<std::string, std::pair<int, int>>> power_by_gap;
  int visible_cases = 0;                  // effect cases with G before >= visible_gap
  double visible_top1 = 0.0;              // of those, the share named at top 1
  double visible_median_shrinkage = not_a_number;  // their median held-out gap shrinkage (NaN: none)
};

[[nodiscard]] TwinSummary summarise(const std::vector<TwinOutcome>& outcomes);

}  // namespace tilth::calibration::diagnosis
