// SPDX-License-Identifier: MIT
#pragma once
// Sim-to-real gap diagnosis (shared/design/gap-diagnosis.md): given physical measurements of
// several experiments and conditions, a baseline model M0 with free parameters theta and a
// catalog of candidate effects D_j (each with parameters phi_j), says
//   where  the calibrated M0 misses (standardised residuals, history matching, leave one
//          experiment out),
//   which  effect explains the miss (signature screen, then confirmatory refits scored on
//          held-out observables with a BIC penalty), or that none is needed, none of the
//          candidates explains it, or the data cannot tell two candidates apart (and which
//          experiment would),
//   how far the gap shrinks (G before and after, overall and held out, with bootstrap
//          intervals; the caller confirms by one real simulation at the new optimum).
//
// Everything here works on emulators (Gaussian processes, gaussian_process.hpp) of a
// Simulator: the DEM experiments through the campaign runner, or an analytic stand-in for the
// method's own tests (standin_simulator.hpp). Parameters are in their units at the interface
// and in the unit cube inside.
#include <Eigen/Dense>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tilth_calibrate/gaussian_process.hpp"
#include "tilth_calibrate/json.hpp"

namespace tilth::calibration::diagnosis {

inline constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

struct Parameter {
  std::string name;  // e.g. "surface_energy", "liquid_bridge_volume_ratio"
  double low = 0.0;
  double high = 1.0;
  std::string unit;
  // An effect's parameter value that switches the effect off (the baseline model); NaN when
  // the effect has none (it replaces a baseline law rather than adding to it). Runs of M0 are
  // reused as the candidate's runs at this value.
  double off_value = not_a_number;
  [[nodiscard]] double to_unit(double value) const { return (value - low) / (high - low); }
  [[nodiscard]] double from_unit(double u) const { return low + u * (high - low); }
};

// A candidate effect from the catalog.
struct Effect {
  std::string name;         // "capillary"
  std::string description;  // one line
  std::vector<Parameter> parameters;
  [[nodiscard]] bool has_off_value() const;
};

// One observable of one experiment under one condition: "repose-funnel[particles=1600]/repose_angle".
struct ObservableId {
  std::string experiment;
  std::string condition;  // "key=value,key=value" (sorted), empty for the experiment's default
  std::string observable;
  std::string unit;
  [[nodiscard]] std::string group() const;  // experiment[condition]
  [[nodiscard]] std::string label() const;  // group()/observable
  friend bool operator==(const ObservableId& a, const ObservableId& b) {
    return a.experiment == b.experiment && a.condition == b.condition && a.observable == b.observable;
  }
};

struct Measurement {
  ObservableId id;
  double value = 0.0;
  double sd = 0.0;   // of the reported value
  int repeats = 1;   // physical repeats averaged into value
  // Censored: the quantity exceeds `value` (the experiment reached its limit first, e.g. a lump
  // that has not slid at the plate's max_angle). It enters the likelihood as P(y > value) and
  // the residuals only where the prediction falls below it.
  bool lower_bound = false;
  // Whether sd comes from the scatter of the repeats themselves (a file's sd with n > 1): it then
  // already holds the test's own variation from specimen to specimen, the physical counterpart
  // of the simulator's seed noise tau^2. An instrument's sd (n = 1, or one given with --sd, the
  // sd of the reported value) does not, and tau^2 / repeats is added for it.
  bool sd_from_repeats = false;
  // The variance of the reported value about the simulator's mean at the truth, given one run's
  // seed noise tau^2: s^2 + tau^2 / n for an instrument's sd; for an sd from the repeats s^2, but
  // not below tau^2 / n (a variance from a few repeats is often far too small, n = 3 gives under a
  // tenth of the true one one time in ten, and the test's scatter is what the simulator's is).
  [[nodiscard]] double reported_variance(double seed_noise) const {
    const double per_repeat = seed_noise / std::max(1, repeats);
    return sd_from_repeats ? std::max(sd * sd, per_repeat) : sd * sd + per_repeat;
  }
};

// A model: the baseline plus zero, one or two effects of the catalog, in catalog order.
struct ModelSpec {
  std::vector<std::string> effects;
  [[nodiscard]] std::string name() const;  // "baseline", "capillary", "capillary+psd"
  [[nodiscard]] bool is_baseline() const { return effects.empty(); }
};

// What a batch of runs gave: one row per point and one column per observable; `value` is NaN
// where a run measured nothing, and where `lower_bound` is set the run reached its experiment's
// limit first, so the quantity exceeds `value` (a censored output).
struct RunOutputs {
  Eigen::MatrixXd value;
  Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> lower_bound;
  RunOutputs() = default;
  RunOutputs(Eigen::Index rows, Eigen::Index columns);  // all NaN, none censored
  [[nodiscard]] Eigen::Index rows() const { return value.rows(); }
};

// What produces observables. One row of `points` is theta (calibration_parameters() order)
// followed by each of the model's effects' parameters, in their units. Runs are reproducible
// from `seed` (point i may use seed + i).
class Simulator {
 public:
  virtual ~Simulator() = default;
  [[nodiscard]] virtual std::string describe() const = 0;
  [[nodiscard]] virtual std::vector<ObservableId> observables() const = 0;
  [[nodiscard]] virtual std::vector<Parameter> calibration_parameters() const = 0;
  [[nodiscard]] virtual std::vector<Effect> effects() const = 0;
  // What a twin may hide in its truth: the catalog plus decoys the diagnosis is never offered
  // (an effect the calibration parameters can absorb). simulate() accepts these names too.
  [[nodiscard]] virtual std::vector<Effect> truth_effects() const { return effects(); }
  [[nodiscard]] virtual RunOutputs simulate(const ModelSpec& model, const Eigen::MatrixXd& points, std::uint64_t seed,
                                            const std::string& stage) = 0;
};

// The catalog the project ships (gap-diagnosis.md), one parameter each, with its range and
// off value; the DEM simulator maps each onto experiment keys (tilth-calibrate's dem_simulator),
// the stand-in onto its own signatures:
//   psd             size_spread                 0 .. 0.5   off 0   relative half-width of a 3-class sieve table
//   rolling-epsd    rolling_damping_ratio       0 .. 1     (none)  elastic-plastic spring-dashpot rolling, Ai et al. 2011
//   capillary       liquid_bridge_volume_ratio  0 .. 0.01  off 0   liquid bridge volume / sphere volume
//   plasticity      plasticity_ratio            0 .. 0.8   off 0   plastic share of the peak overlap
//   base-roughness  base_roughness              0 .. 0.6   off 0   areal coverage of a glued sphere layer
//   stiffness       stiffness_log_ratio         0 .. 0.7   off 0   log10 of the shear modulus over the reduced one
[[nodiscard]] std::vector<Effect> effect_catalog();
// The seed paper's four calibrated factors with Table 4's ranges: surface_energy (G),
// soil_rolling_friction (C), steel_friction (E), soil_restitution (A).
[[nodiscard]] std::vector<Parameter> paper_calibration_parameters();

// The parameters of a model (theta, then each effect's), from a simulator's catalog.
[[nodiscard]] std::vector<Parameter> model_parameters(const Simulator& simulator, const ModelSpec& model);
[[nodiscard]] const Effect& find_effect(const std::vector<Effect>& catalog, const std::string& name);

// One emulator of one observable, checked on its own design. A seed-noise sd near the spread
// says one run's noise is as large as the response over the whole box (the observable barely
// informs the fit, and an effect has to move it by more than that to be seen); a leave-one-out
// rms z well above 1 says the Gaussian process's variance understates its error, which the
// approximation sd (added to every prediction) makes up.
struct EmulatorQuality {
  std::string model;
  std::string observable;  // its label
  int runs = 0;            // design runs that measured it
  double spread_sd = 0.0;  // sd of those runs' values over the design (output units)
  double seed_noise_sd = 0.0;     // one run's seed-to-seed sd, the fitted nugget
  double approximation_sd = 0.0;  // sqrt of ModelEmulator::approximation_variance
  double leave_one_out_rms_z = 0.0;  // of the Gaussian process's own standardised LOO residuals
};

// Gaussian-process emulators of one model, one per observable of the simulator.
class ModelEmulator {
 public:
  ModelEmulator(ModelSpec model, std::vector<Parameter> parameters, std::vector<ObservableId> observables);
  // Fits on runs at `unit_points` (n x parameters, unit cube) with `outputs` (n x observables);
  // rows with NaN are left out of that observable's fit. A censored output (> its bound) enters
  // at its conditional mean given the bound under the emulator fitted without it (truncated
  // normal, iterated), so the bound pulls the surface up without pinning it to the limit.
  // Throws InputError when an observable has fewer than 3 finite runs.
  void fit(const Eigen::MatrixXd& unit_points, const RunOutputs& outputs, std::uint64_t seed);
  struct Prediction {
    Eigen::VectorXd mean;      // per observable
    Eigen::VectorXd variance;  // the emulator's own variance v_k: latent, plus its approximation variance
    Eigen::VectorXd noise;     // the simulator's seed-to-seed variance of one run, tau_k^2
  };
  [[nodiscard]] Prediction predict(const Eigen::VectorXd& unit_point) const;
  // Only the observables at `columns`, for the inner loops of the fits.
  void predict_columns(const Eigen::VectorXd& unit_point, const std::vector<int>& columns, Eigen::VectorXd& mean,
                       Eigen::VectorXd& variance, Eigen::VectorXd& noise) const;
  [[nodiscard]] const ModelSpec& model() const { return model_; }
  [[nodiscard]] const std::vector<Parameter>& parameters() const { return parameters_; }
  [[nodiscard]] const std::vector<ObservableId>& observables() const { return observables_; }
  [[nodiscard]] int runs() const { return static_cast<int>(unit_points_.rows()); }
  // How well observable k's emulator resolves it over its design (the report's emulator check).
  [[nodiscard]] EmulatorQuality quality(int observable) const;
  // The variance of observable k's emulator error that its Gaussian process's latent variance
  // leaves out, from leave-one-out (GaussianProcessLeaveOneOut::excess_variance); part of
  // every predicted variance.
  [[nodiscard]] double approximation_variance(int observable) const {
    return approximation_variance_.at(static_cast<std::size_t>(observable));
  }

 private:
  void fit_observable(std::size_t k, const RunOutputs& outputs, std::uint64_t seed);

  ModelSpec model_;
  std::vector<Parameter> parameters_;
  std::vector<ObservableId> observables_;
  Eigen::MatrixXd unit_points_;
  std::vector<GaussianProcess> processes_;
  std::vector<GaussianProcessLeaveOneOut> leave_one_out_;  // [observable], of the fit's design runs
  std::vector<double> approximation_variance_;             // [observable], their excess_variance(), output units squared
};

struct DiagnosisOptions {
  // Design sizes: runs per model = max(min_runs, runs_per_dimension x parameters).
  int runs_per_dimension = 10;
  int min_runs = 20;
  std::uint64_t seed = 1;
  // Decision thresholds, fixed before any validation suite is run (see diagnose()).
  double adequate_p = 0.01;          // baseline chi^2 p-value at or above this: "no effect needed"
  double evidence_bic = 6.0;         // Delta BIC over the baseline for "strong evidence" (Kass & Raftery 1995)
  double ambiguity_bic = 2.0;        // two candidates within this Delta BIC: "not identifiable"
  double residual_p = 0.001;         // the chosen model's chi^2 p-value below this: a gap remains
  double held_out_veto = 0.25;       // a held-out G that grows by more than this vetoes in-sample evidence
  double implausibility_cutoff = 3.0;
  int history_samples = 20000;       // parameter points for history matching
  int bootstrap = 200;               // bootstrap replicates of the measurement noise
  int fit_starts = 6;                // local searches per fit
  // Whenever one effect is named: refit the best single paired with every other candidate, and
  // the pairs among the `pair_candidates` best; a pair is named when its BIC is evidence_bic
  // below the best single's (held-out gap not worse by more than held_out_veto) and it fits (residual_p).
  bool try_pairs = true;
  int pair_candidates = 3;
  std::vector<std::string> candidates;  // empty: the whole catalog
  // Progress lines (stage, runs) on stderr.
  std::function<void(const std::string&)> progress;
};

// One model's calibration to a set of observables.
struct Fit {
  ModelSpec model;
  std::vector<std::string> parameter_names;
  std::vector<double> parameters;  // in their units
  std::vector<double> unit_point;
  double chi_square = 0.0;         // sum of z_k^2 over the fitted observables
  double log_variance_sum = 0.0;   // sum of log(2 pi var_k) over the uncensored ones
  // -2 log L + parameters x log(n): -2 log L is chi_square + log_variance_sum for uncensored
  // measurements, and -2 log P(y > bound) for each censored one.
  double bic = 0.0;
  double p_value = 0.0;            // chi^2 with n - parameters degrees of freedom (at least 1)
  int observables = 0;
  std::vector<double> z;           // per simulator observable; NaN where not measured; 0 for a bound the prediction exceeds
  std::vector<double> predicted;
  std::vector<double> prediction_sd;  // sqrt(v + Measurement::reported_variance(tau^2))
  double gap = 0.0;                   // G = sqrt(mean z^2) over the measured observables
  double held_out_gap = 0.0;          // G of the observables each predicted with its group held out
  std::vector<double> held_out_z;     // per simulator observable
};

struct HistoryMatch {
  std::string subset;          // "all", an experiment, or an experiment group
  double non_implausible = 0;  // fraction of the sampled parameter space with max_k I_k < cut-off
  double min_max_implausibility = 0;  // smallest over the sample of max_k I_k
};

struct CandidateScore {
  ModelSpec model;
  double screen = 0.0;          // share of the unabsorbed residual along the effect's signature (0..1)
  double signature_norm = 0.0;  // size of the effect's signature beyond the span of theta's
  Fit fit;
  double delta_bic = 0.0;       // BIC(baseline) - BIC(model); > 0 favours the model
  double held_out_gain = 0.0;   // held-out G of the baseline minus that of the model
};

struct Verdict {
  // "no-effect-needed", "effect", "two-effects", "not-identifiable", "none-of-the-candidates"
  std::string kind;
  std::vector<std::string> effects;  // the named effect(s); both candidates for not-identifiable
  std::string explanation;
  // For not-identifiable: simulator observables (groups) that would separate the two, best first,
  // with the separation in combined standard deviations.
  std::vector<std::pair<std::string, double>> separating_observables;
  // The ranking: effect names (and "none" where the evidence threshold falls), best first.
  std::vector<std::string> ranking;
};

struct GapSummary {
  double before = 0.0, after = 0.0;                    // G of the baseline and the chosen model
  double held_out_before = 0.0, held_out_after = 0.0;  // the same on held-out predictions
  // Bootstrap 2.5 % and 97.5 % points over the measurement noise (NaN: no bootstrap ran).
  double before_low = not_a_number, before_high = not_a_number, after_low = not_a_number, after_high = not_a_number;
  double shrinkage = not_a_number;  // 1 - held_out_after / held_out_before (NaN: nothing held out)
  double shrinkage_low = not_a_number, shrinkage_high = not_a_number;
};

// An observable the simulator gives but nobody measured, and how far a candidate's prediction
// there (at its fit) lies from the baseline's (at its fit), in combined emulator and seed sd:
// the measurement that would tell the candidate apart from the baseline.
struct InformativeObservable {
  std::string candidate;
  std::string observable;
  double separation = 0.0;
};

struct Diagnosis {
  std::string simulator;
  // The options it ran with (settings_json) and whether it was confirmed by real runs: a
  // resumed suite keeps a case only when these are the same.
  json::Value settings;
  // What the diagnosis assumed of its input (an sd given with --sd, a condition not compared,
  // a measurement not used), for the report and the JSON.
  std::vector<std::string> input_notes;
  // A digest of the measurement file's text it diagnosed (empty: not known), so that a
  // diagnosis copied beside other measurements is not taken for theirs.
  std::string measurements_digest;
  std::vector<ObservableId> observables;  // all the simulator gives
  std::vector<Measurement> measurements;  // what was measured (a subset)
  std::vector<int> measured_columns;      // their columns in observables
  Fit baseline;
  std::vector<HistoryMatch> history;
  std::vector<std::pair<std::string, Fit>> leave_one_experiment_out;  // experiment -> fit on the others
  std::vector<CandidateScore> candidates;                             // ranked, best first
  Verdict verdict;
  Fit chosen;  // the chosen model's fit (the baseline's when no effect)
  // Per single-effect candidate, its most telling unmeasured observables (best first, up to 3).
  std::vector<InformativeObservable> informative;
  // The baseline's emulators and the chosen model's, on the measured observables.
  std::vector<EmulatorQuality> emulator_quality;
  GapSummary gap;
  std::vector<std::pair<std::string, int>> runs;  // model -> simulations it took (new, not reused)
  // confirm(): simulated observables at the optima and the gap they give (NaN before).
  struct Confirmation {
    std::vector<double> baseline_values, chosen_values;  // per simulator observable
    std::vector<double> baseline_z, chosen_z;
    double gap_before = not_a_number, gap_after = not_a_number;
  } confirmed;
};

// How much larger than the emulated gap G (an rms z) the confirming simulation's may be before
// the report says the emulators are off at the optimum (a real run's seed noise moves G by
// about one). A warning only: the verdict and its scoring do not use it.
inline constexpr double confirmation_gap_tolerance = 2.0;
// False when the chosen model's confirming simulation misses by more than that (true before
// confirm() has run).
[[nodiscard]] bool confirmation_agrees(const Diagnosis& diagnosis);

// The emulators of every model asked for, built once from deterministic space-filling designs
// (the same designs for any measurements, so twin cases and repeated diagnoses share runs;
// the simulator caches them, e.g. in the campaign store). A candidate whose parameters all have
// an off value reuses the baseline's runs at phi = off; a pair of effects also reuses each
// member's own runs where its partner has an off value (a run of A is a run of A+B at B off),
// on top of its own design, whose size is unchanged.
class EmulatorSet {
 public:
  EmulatorSet(Simulator& simulator, const DiagnosisOptions& options);
  [[nodiscard]] const ModelEmulator& get(const ModelSpec& model);
  [[nodiscard]] Simulator& simulator() { return simulator_; }
  // Simulations each model's design needed (new ones, not the reused baseline runs).
  [[nodiscard]] const std::vector<std::pair<std::string, int>>& runs() const { return runs_; }

 private:
  Simulator& simulator_;
  DiagnosisOptions options_;
  std::vector<std::unique_ptr<ModelEmulator>> emulators_;
  std::vector<std::pair<std::string, int>> runs_;
  // Each model's own design runs (unit points in its parameter layout, outputs), for the models
  // that nest it: the baseline's for every candidate with an off value, a single effect's for
  // the pairs it belongs to (at the partner's off value).
  struct Runs {
    Eigen::MatrixXd unit;
    RunOutputs outputs;
  };
  std::map<std::string, Runs> own_runs_;
};

// Diagnoses the measurements. Throws InputError when a measurement is not among the
// simulator's observables or has no positive sd.
// A measurement diagnose() can use: a finite value and sd > 0, both below 1e100 (InputError
// naming it otherwise); checked up front by callers that diagnose many.
void require_usable(const Measurement& measurement);
[[nodiscard]] Diagnosis diagnose(EmulatorSet& emulators, const std::vector<Measurement>& measurements, const DiagnosisOptions& options);

// One real simulation of the baseline and of the chosen model at their optima: their
// observables replace the emulators' in `confirmed` (z with the simulator's seed noise kept,
// the emulator variance dropped).
void confirm(EmulatorSet& emulators, Diagnosis& diagnosis, std::uint64_t seed);

// The diagnosis method's revision, raised whenever a change makes the same data diagnose
// differently; diagnosis.json records it, and twin diagnose --resume redoes a case of another.
inline constexpr int method_revision = 1;  // 1: the eighteenth session's (sd of repeats, bootstrap searches)

[[nodiscard]] json::Value to_json(const Diagnosis& diagnosis);
// The options that decide a diagnosis's outcome (design sizes, seed, bootstrap, candidates,
// thresholds), as diagnosis.json records them under "settings".
[[nodiscard]] json::Value settings_json(const DiagnosisOptions& options);
// The verdict of a diagnosis.json (for scoring twins).
[[nodiscard]] Verdict verdict_from_json(const json::Value& diagnosis);
// Markdown report; figures (SVG by gnuplot) are written next to it and linked.
void write_report(const Diagnosis& diagnosis, const std::filesystem::path& directory, const std::string& gnuplot);

// (value - mean) / sd of a measurement against a prediction with that total variance; for a
// lower bound only a prediction below it is a miss (the residual is 0 above it).
[[nodiscard]] double standardised_residual(double value, bool lower_bound, double mean, double variance);

// chi^2 upper-tail probability with k degrees of freedom.
[[nodiscard]] double chi_square_p_value(double chi_square, double degrees_of_freedom);

}  // namespace tilth::calibration::diagnosis
