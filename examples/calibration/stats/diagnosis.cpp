// SPDX-License-Identifier: MIT
// The gap diagnosis (diagnosis.hpp): emulate, calibrate, locate, screen, refit, decide, bootstrap.
#include "tilth_calibrate/diagnosis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <map>
#include <nlopt.hpp>
#include <numeric>
#include <optional>
#include <set>

#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/quantiles.hpp"
#include "tilth_calibrate/random.hpp"

namespace tilth::calibration::diagnosis {

bool Effect::has_off_value() const {
  return !parameters.empty() && std::all_of(parameters.begin(), parameters.end(), [](const Parameter& p) { return std::isfinite(p.off_value); });
}

std::string ObservableId::group() const { return condition.empty() ? experiment : fmt::format("{}[{}]", experiment, condition); }
std::string ObservableId::label() const { return group() + "/" + observable; }

std::string ModelSpec::name() const {
  if (effects.empty()) return "baseline";
  std::string name;
  for (const auto& effect : effects) name += (name.empty() ? "" : "+") + effect;
  return name;
}

const Effect& find_effect(const std::vector<Effect>& catalog, const std::string& name) {
  for (const auto& effect : catalog)
    if (effect.name == name) return effect;
  std::string known;
  for (const auto& effect : catalog) known += (known.empty() ? "" : ", ") + effect.name;
  throw InputError(fmt::format("unknown candidate effect '{}'; the catalog has: {}", name, known));
}

std::vector<Parameter> model_parameters(const Simulator& simulator, const ModelSpec& model) {
  auto parameters = simulator.calibration_parameters();
  const auto catalog = simulator.truth_effects();
  for (const auto& name : model.effects) {
    const Effect& effect = find_effect(catalog, name);
    parameters.insert(parameters.end(), effect.parameters.begin(), effect.parameters.end());
  }
  return parameters;
}

std::vector<Effect> effect_catalog() {
  return {
      {"psd", "particle size distribution (3-class sieve table) instead of monodisperse spheres", {{"size_spread", 0.0, 0.5, "1", 0.0}}},
      {"rolling-epsd", "elastic-plastic spring-dashpot rolling resistance instead of a constant torque",
       {{"rolling_damping_ratio", 0.0, 1.0, "1", not_a_number}}},
      {"capillary", "liquid-bridge (capillary) cohesion on top of JKR", {{"liquid_bridge_volume_ratio", 0.0, 0.01, "1", 0.0}}},
      {"plasticity", "elasto-plastic adhesive contact (plastic overlap offset) instead of elastic JKR", {{"plasticity_ratio", 0.0, 0.8, "1", 0.0}}},
      {"base-roughness", "a glued layer of soil spheres on the steel surfaces instead of smooth steel", {{"base_roughness", 0.0, 0.6, "1", 0.0}}},
      {"stiffness", "unreduced soil shear modulus instead of the softened 1.15e7 Pa", {{"stiffness_log_ratio", 0.0, 0.7, "1", 0.0}}},
  };
}

std::vector<Parameter> paper_calibration_parameters() {
  return {{"surface_energy", 0.2, 0.8, "J/m^2"},
          {"soil_rolling_friction", 0.02, 0.08, "1"},
          {"steel_friction", 0.3, 0.9, "1"},
          {"soil_restitution", 0.2, 0.8, "1"}};
}

RunOutputs::RunOutputs(Eigen::Index rows, Eigen::Index columns)
    : value(Eigen::MatrixXd::Constant(rows, columns, not_a_number)), lower_bound(rows, columns) {
  lower_bound.setConstant(false);
}

namespace {

// Standard normal upper tail 1 - Phi(x).
double upper_tail(double x) { return 0.5 * std::erfc(x / std::sqrt(2.0)); }

// -2 log P(y > bound) for y ~ N(mean, variance): a censored measurement's term in -2 log L.
double censored_deviance(double bound, double mean, double variance) {
  const double x = (bound - mean) / std::sqrt(variance);  // P = 1 - Phi(x)
  if (x < 30.0) return -2.0 * std::log(upper_tail(x));
  return x * x + std::log(2.0 * M_PI * x * x);  // Mills ratio: 1 - Phi(x) ~ phi(x) / x
}

// E[y | y > bound] for y ~ N(mean, variance).
double mean_above(double bound, double mean, double variance) {
  const double sd = std::sqrt(std::max(variance, 1e-300));
  const double x = (bound - mean) / sd;
  const double hazard = x < 30.0 ? std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI) / upper_tail(x) : x;
  return std::max(bound, mean + sd * hazard);
}

// The variance of a measurement's residual against a prediction: the reported value's own
// (Measurement::reported_variance, given one run's seed noise tau^2) and the emulator's variance
// v (0 against a real run).
double residual_variance(const Measurement& measurement, double emulator_variance, double seed_noise) {
  return measurement.reported_variance(seed_noise) + emulator_variance;
}

}  // namespace

double standardised_residual(double value, bool lower_bound, double mean, double variance) {
  const double z = (value - mean) / std::sqrt(variance);
  return lower_bound ? std::max(0.0, z) : z;
}

double chi_square_p_value(double chi_square, double degrees_of_freedom) {
  if (!(chi_square > 0.0)) return 1.0;
  return boost::math::gamma_q(0.5 * degrees_of_freedom, 0.5 * chi_square);
}

// --- emulators ------------------------------------------------------------------------------

ModelEmulator::ModelEmulator(ModelSpec model, std::vector<Parameter> parameters, std::vector<ObservableId> observables)
    : model_(std::move(model)), parameters_(std::move(parameters)), observables_(std::move(observables)) {}

void ModelEmulator::fit(const Eigen::MatrixXd& unit_points, const RunOutputs& outputs, std::uint64_t seed) {
  unit_points_ = unit_points;
  processes_.assign(observables_.size(), GaussianProcess());
  leave_one_out_.assign(observables_.size(), GaussianProcessLeaveOneOut());
  approximation_variance_.assign(observables_.size(), 0.0);
  for (std::size_t k = 0; k < observables_.size(); ++k) {
    fit_observable(k, outputs, seed + 7919 * k);
    // The latent variance of a Gaussian process holds only what its kernel can explain; a
    // response rougher than the kernel (or a misfitting mean) leaves an error that does not
    // shrink with the runs' seed noise, and where that noise is small it would pass for an
    // effect. Leave-one-out measures it on the training runs.
    leave_one_out_[k] = processes_[k].leave_one_out();
    approximation_variance_[k] = leave_one_out_[k].excess_variance();
  }
}

void ModelEmulator::fit_observable(std::size_t k, const RunOutputs& outputs, std::uint64_t seed) {
  const auto column = static_cast<Eigen::Index>(k);
  std::vector<Eigen::Index> rows;
  for (Eigen::Index i = 0; i < outputs.rows(); ++i)
    if (std::isfinite(outputs.value(i, column))) rows.push_back(i);
  if (rows.size() < 3)
    throw InputError(fmt::format("{}: only {} of {} runs measured {}; too few to emulate it", model_.name(), rows.size(), outputs.rows(),
                                 observables_[k].label()));
  const auto n = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd x(n, unit_points_.cols());
  Eigen::VectorXd y(n);
  std::vector<Eigen::Index> censored, exact;  // positions in x
  for (Eigen::Index r = 0; r < n; ++r) {
    const Eigen::Index i = rows[static_cast<std::size_t>(r)];
    x.row(r) = unit_points_.row(i);
    y(r) = outputs.value(i, column);
    (outputs.lower_bound(i, column) ? censored : exact).push_back(r);
  }
  GaussianProcessOptions options;
  options.seed = seed;
  options.mean = GaussianProcessMean::linear;  // effects and parameters act mostly monotonically
  GaussianProcess& process = processes_[k];
  if (censored.empty() || exact.size() < 3) {
    process.fit(x, y, options);  // nothing censored, or too little besides: bounds as values
    return;
  }
  // Censored runs: start from the uncensored ones' surface, replace each bound by its
  // conditional mean above the bound, refit on all, and repeat (a few rounds settle it).
  Eigen::MatrixXd x_exact(static_cast<Eigen::Index>(exact.size()), x.cols());
  Eigen::VectorXd y_exact(x_exact.rows());
  for (std::size_t r = 0; r < exact.size(); ++r) {
    x_exact.row(static_cast<Eigen::Index>(r)) = x.row(exact[r]);
    y_exact(static_cast<Eigen::Index>(r)) = y(exact[r]);
  }
  process.fit(x_exact, y_exact, options);
  const Eigen::VectorXd bounds = y;
  for (int round = 0; round < 3; ++round) {
    for (const Eigen::Index r : censored) {
      const auto p = process.predict(Eigen::VectorXd(x.row(r).transpose()));
      y(r) = mean_above(bounds(r), p.mean, p.predictive_variance());
    }
    process.fit(x, y, options);
  }
}

ModelEmulator::Prediction ModelEmulator::predict(const Eigen::VectorXd& unit_point) const {
  std::vector<int> all(observables_.size());
  std::iota(all.begin(), all.end(), 0);
  Prediction prediction;
  predict_columns(unit_point, all, prediction.mean, prediction.variance, prediction.noise);
  return prediction;
}

void ModelEmulator::predict_columns(const Eigen::VectorXd& unit_point, const std::vector<int>& columns, Eigen::VectorXd& mean,
                                    Eigen::VectorXd& variance, Eigen::VectorXd& noise) const {
  const auto n = static_cast<Eigen::Index>(columns.size());
  mean.resize(n);
  variance.resize(n);
  noise.resize(n);
  for (Eigen::Index c = 0; c < n; ++c) {
    const auto k = static_cast<std::size_t>(columns[static_cast<std::size_t>(c)]);
    const auto p = processes_[k].predict(unit_point);
    mean(c) = p.mean;
    variance(c) = std::max(0.0, p.variance) + approximation_variance_[k];
    noise(c) = std::max(0.0, p.noise_variance);
  }
}

EmulatorQuality ModelEmulator::quality(int observable) const {
  const auto k = static_cast<std::size_t>(observable);
  const GaussianProcess& process = processes_.at(k);
  const Eigen::VectorXd& values = process.outputs();
  const auto n = static_cast<double>(values.size());
  const GaussianProcessLeaveOneOut& loo = leave_one_out_.at(k);
  EmulatorQuality q;
  q.model = model_.name();
  q.observable = observables_.at(k).label();
  q.runs = static_cast<int>(values.size());
  q.spread_sd = n > 1 ? std::sqrt((values.array() - values.mean()).square().sum() / (n - 1.0)) : 0.0;
  q.seed_noise_sd = std::sqrt(std::max(0.0, loo.noise_variance));
  q.approximation_sd = std::sqrt(approximation_variance_.at(k));
  q.leave_one_out_rms_z = std::sqrt(loo.standardised_residuals.squaredNorm() / n);
  return q;
}

namespace {

std::uint64_t text_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

// A maximin Latin hypercube in the unit cube, the same for the same model name and seed, plus
// replicates of its first fifth (at least 3): the same parameters run again with other seeds,
// so the emulators' nugget (one run's seed noise, tau^2) is estimated from real repeats rather
// than left to the smoothness prior, which sets it near zero on sparse designs.
Eigen::MatrixXd unit_design(int dimensions, int runs, std::uint64_t seed) {
  const Design design = latin_hypercube(dimensions, runs, seed, 32);
  const int replicates = std::min(runs, std::max(3, runs / 5));
  Eigen::MatrixXd unit(runs + replicates, dimensions);
  unit.topRows(runs) = (design.coded.array() + 1.0) * 0.5;
  unit.bottomRows(replicates) = unit.topRows(replicates);
  return unit;
}

Eigen::MatrixXd to_actual(const std::vector<Parameter>& parameters, const Eigen::MatrixXd& unit) {
  Eigen::MatrixXd actual(unit.rows(), unit.cols());
  for (Eigen::Index j = 0; j < unit.cols(); ++j)
    for (Eigen::Index i = 0; i < unit.rows(); ++i) actual(i, j) = parameters[static_cast<std::size_t>(j)].from_unit(unit(i, j));
  return actual;
}

}  // namespace

EmulatorSet::EmulatorSet(Simulator& simulator, const DiagnosisOptions& options) : simulator_(simulator), options_(options) {}

const ModelEmulator& EmulatorSet::get(const ModelSpec& model) {
  for (const auto& emulator : emulators_)
    if (emulator->model().name() == model.name()) return *emulator;
  const auto parameters = model_parameters(simulator_, model);
  const int theta = static_cast<int>(simulator_.calibration_parameters().size());
  const int dimensions = static_cast<int>(parameters.size());
  const int wanted = std::max(options_.min_runs, options_.runs_per_dimension * dimensions);
  const std::uint64_t seed = options_.seed * 1000003ULL + text_hash(model.name()) % 1000003ULL;
  auto emulator = std::make_unique<ModelEmulator>(model, parameters, simulator_.observables());

  Eigen::MatrixXd unit;
  RunOutputs outputs;
  if (model.is_baseline()) {
    unit = unit_design(dimensions, wanted, seed);
    if (options_.progress) options_.progress(fmt::format("emulating {}: {} runs over {} parameters", model.name(), unit.rows(), dimensions));
    outputs = simulator_.simulate(model, to_actual(parameters, unit), seed, "design:" + model.name());
    own_runs_[model.name()] = {unit, outputs};
    runs_.emplace_back(model.name(), static_cast<int>(unit.rows()));
  } else {
    const auto catalog = simulator_.effects();
    // The columns of each of the model's effects in its parameter layout.
    std::vector<int> first_column;
    {
      int column = theta;
      for (const auto& e : model.effects) {
        first_column.push_back(column);
        column += static_cast<int>(find_effect(catalog, e).parameters.size());
      }
    }
    // Runs of a nested model (the effects in `kept` on, the others at their off values), mapped
    // into this model's layout.
    const auto nested = [&](const std::vector<std::size_t>& kept, const Runs& runs) {
      Eigen::MatrixXd mapped(runs.unit.rows(), dimensions);
      mapped.leftCols(theta) = runs.unit.leftCols(theta);
      int source = theta;
      for (std::size_t i = 0; i < model.effects.size(); ++i) {
        const auto& effect_parameters = find_effect(catalog, model.effects[i]).parameters;
        const bool on = std::find(kept.begin(), kept.end(), i) != kept.end();
        for (std::size_t j = 0; j < effect_parameters.size(); ++j) {
          const auto column = static_cast<Eigen::Index>(first_column[i] + static_cast<int>(j));
          if (on) mapped.col(column) = runs.unit.col(source++);
          else mapped.col(column).setConstant(effect_parameters[j].to_unit(effect_parameters[j].off_value));
        }
      }
      return mapped;
    };
    std::vector<Eigen::MatrixXd> shared_units;
    std::vector<RunOutputs> shared_outputs;
    Eigen::Index shared_baseline_rows = 0;
    const bool shares = std::all_of(model.effects.begin(), model.effects.end(),
                                    [&](const std::string& e) { return find_effect(catalog, e).has_off_value(); });
    if (shares) {
      (void)get(ModelSpec{});  // the baseline's runs, at phi = off
      const Runs& base = own_runs_.at("baseline");
      shared_units.push_back(nested({}, base));
      shared_outputs.push_back(base.outputs);
      shared_baseline_rows = base.unit.rows();
    }
    // Several effects: each member alone is this model with the others off, where they have an
    // off value; its own runs count here too (its reused baseline runs are counted above).
    std::vector<std::string> reused_members;
    if (model.effects.size() == 2)
      for (std::size_t i = 0; i < 2; ++i) {
        const std::size_t partner = 1 - i;
        if (!find_effect(catalog, model.effects[partner]).has_off_value()) continue;
        const ModelSpec member{{model.effects[i]}};
        (void)get(member);
        const Runs& runs = own_runs_.at(member.name());
        shared_units.push_back(nested({i}, runs));
        shared_outputs.push_back(runs.outputs);
        reused_members.push_back(fmt::format("{} of {}", runs.unit.rows(), member.name()));
      }
    // The own design's size counts only the baseline's reused runs (as for a single effect).
    const int fresh = std::max(options_.min_runs, wanted - static_cast<int>(shared_baseline_rows / 2));
    const Eigen::MatrixXd fresh_unit = unit_design(dimensions, fresh, seed);
    if (options_.progress) {
      std::string reused = shares ? fmt::format(", {} baseline runs reused at the effect's off value", shared_baseline_rows) : "";
      for (const auto& r : reused_members) reused += fmt::format(", {} runs reused", r);
      options_.progress(fmt::format("emulating {}: {} new runs over {} parameters{}", model.name(), fresh_unit.rows(), dimensions, reused));
    }
    const RunOutputs fresh_outputs = simulator_.simulate(model, to_actual(parameters, fresh_unit), seed, "design:" + model.name());
    own_runs_[model.name()] = {fresh_unit, fresh_outputs};
    Eigen::Index rows = fresh_unit.rows();
    for (const auto& u : shared_units) rows += u.rows();
    unit.resize(rows, dimensions);
    outputs = RunOutputs(rows, fresh_outputs.value.cols());
    Eigen::Index at = 0;
    for (std::size_t s = 0; s < shared_units.size(); ++s) {
      unit.middleRows(at, shared_units[s].rows()) = shared_units[s];
      outputs.value.middleRows(at, shared_units[s].rows()) = shared_outputs[s].value;
      outputs.lower_bound.middleRows(at, shared_units[s].rows()) = shared_outputs[s].lower_bound;
      at += shared_units[s].rows();
    }
    unit.bottomRows(fresh_unit.rows()) = fresh_unit;
    outputs.value.bottomRows(fresh_unit.rows()) = fresh_outputs.value;
    outputs.lower_bound.bottomRows(fresh_unit.rows()) = fresh_outputs.lower_bound;
    runs_.emplace_back(model.name(), static_cast<int>(fresh_unit.rows()));
  }
  emulator->fit(unit, outputs, seed);
  emulators_.push_back(std::move(emulator));
  return *emulators_.back();
}

// --- fits -----------------------------------------------------------------------------------

namespace {

// What one fit compares: the measured columns it uses, their values and measurements.
struct Target {
  std::vector<int> columns;  // simulator observable columns
  std::vector<const Measurement*> measured;
  Eigen::VectorXd value;
  std::vector<bool> lower_bound;
};

Target target_of(const std::vector<Measurement>& measurements, const std::vector<int>& columns, const std::vector<std::size_t>& use) {
  Target t;
  t.value.resize(static_cast<Eigen::Index>(use.size()));
  for (std::size_t i = 0; i < use.size(); ++i) {
    const auto& m = measurements[use[i]];
    t.columns.push_back(columns[use[i]]);
    t.value(static_cast<Eigen::Index>(i)) = m.value;
    t.measured.push_back(&m);
    t.lower_bound.push_back(m.lower_bound);
  }
  return t;
}

struct Evaluation {
  double chi_square = 0.0;     // sum of z^2
  double log_variance = 0.0;   // sum of log(2 pi var) over the uncensored measurements
  double deviance = 0.0;       // -2 log L
  Eigen::VectorXd mean, total_variance, z;
};

Evaluation evaluate(const ModelEmulator& emulator, const Target& target, const Eigen::VectorXd& unit) {
  Evaluation e;
  Eigen::VectorXd variance, noise;
  emulator.predict_columns(unit, target.columns, e.mean, variance, noise);
  e.total_variance.resize(e.mean.size());
  e.z.resize(e.mean.size());
  for (Eigen::Index i = 0; i < e.mean.size(); ++i) {
    const bool bound = target.lower_bound[static_cast<std::size_t>(i)];
    const double value = target.value(i);
    const double var = e.total_variance(i) = residual_variance(*target.measured[static_cast<std::size_t>(i)], variance(i), noise(i));
    e.z(i) = standardised_residual(value, bound, e.mean(i), var);
    e.chi_square += e.z(i) * e.z(i);
    if (bound) {
      e.deviance += censored_deviance(value, e.mean(i), var);
    } else {
      const double log_variance = std::log(2.0 * M_PI * var);
      e.log_variance += log_variance;
      e.deviance += e.z(i) * e.z(i) + log_variance;
    }
  }
  return e;
}

struct Minimum {
  Eigen::VectorXd unit;
  double objective = 0.0;  // -2 log likelihood
};

// The fit's objective, -2 log L = sum z^2 + sum log(2 pi var): chi^2 alone would reward the
// corners of the box, where the emulators' own variance inflates var and shrinks z.
double objective(const ModelEmulator& emulator, const Target& target, const Eigen::VectorXd& unit) {
  return evaluate(emulator, target, unit).deviance;
}

// Smallest -2 log L over the unit cube: the best of a seeded random sample as starts, then
// BOBYQA from each. `start` (if given) is tried first (bootstrap refits start there).
Minimum minimise(const ModelEmulator& emulator, const Target& target, int starts, std::uint64_t seed, const Eigen::VectorXd* start = nullptr,
                 int samples = 400) {
  const auto d = static_cast<unsigned>(emulator.parameters().size());
  SeededRandom random(seed);
  std::vector<std::pair<double, Eigen::VectorXd>> candidates;
  if (start) candidates.emplace_back(objective(emulator, target, *start), *start);
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd u(d);
    for (unsigned j = 0; j < d; ++j) u(j) = random.uniform();
    candidates.emplace_back(objective(emulator, target, u), u);
  }
  const std::size_t keep = std::min(candidates.size(), static_cast<std::size_t>(std::max(1, starts)));
  std::partial_sort(candidates.begin() + (start ? 1 : 0), candidates.begin() + static_cast<long>(keep), candidates.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  Minimum best{candidates.front().second, candidates.front().first};
  for (std::size_t s = 0; s < keep; ++s) {
    nlopt::opt opt(nlopt::LN_BOBYQA, d);
    opt.set_lower_bounds(std::vector<double>(d, 0.0));
    opt.set_upper_bounds(std::vector<double>(d, 1.0));
    opt.set_xtol_abs(1e-6);
    opt.set_ftol_abs(1e-9);
    opt.set_maxeval(120 * static_cast<int>(d) + 200);
    opt.set_initial_step(0.1);
    struct Context {
      const ModelEmulator* emulator;
      const Target* target;
    } context{&emulator, &target};
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>& /*gradient*/, void* data) {
          const auto* c = static_cast<Context*>(data);
          const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
          return objective(*c->emulator, *c->target, u);
        },
        &context);
    std::vector<double> x(candidates[s].second.data(), candidates[s].second.data() + d);
    double value = candidates[s].first;
    try {
      (void)opt.optimize(x, value);
    } catch (const std::exception&) {
      // A stopped search still leaves its best point in x (roundoff-limited, max evaluations).
      value = objective(emulator, target, Eigen::Map<const Eigen::VectorXd>(x.data(), d));
    }
    if (value < best.objective) best = {Eigen::Map<const Eigen::VectorXd>(x.data(), d), value};
  }
  return best;
}

std::vector<std::size_t> all_indices(std::size_t n) {
  std::vector<std::size_t> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

struct Problem {
  const std::vector<Measurement>* measurements;
  std::vector<int> columns;  // measurement -> simulator column
  std::size_t observables;   // simulator's
  std::vector<std::string> groups;             // distinct measured groups
  std::vector<std::size_t> group_of;           // measurement -> group
  std::vector<std::string> experiments;        // distinct measured experiments
  std::vector<std::size_t> experiment_of;      // measurement -> experiment
  int starts;
};

// Fits `model` on the measurements `use`; z etc. filled for those measurements.
Fit fit_on(const ModelEmulator& emulator, const Problem& problem, const std::vector<std::size_t>& use, std::uint64_t seed,
           const Eigen::VectorXd* start = nullptr, int samples = 400) {
  const Target target = target_of(*problem.measurements, problem.columns, use);
  const Minimum minimum = minimise(emulator, target, problem.starts, seed, start, samples);
  const Evaluation e = evaluate(emulator, target, minimum.unit);
  Fit fit;
  fit.model = emulator.model();
  fit.unit_point.assign(minimum.unit.data(), minimum.unit.data() + minimum.unit.size());
  for (std::size_t j = 0; j < emulator.parameters().size(); ++j) fit.parameter_names.push_back(emulator.parameters()[j].name);
  for (std::size_t j = 0; j < emulator.parameters().size(); ++j)
    fit.parameters.push_back(emulator.parameters()[j].from_unit(minimum.unit(static_cast<Eigen::Index>(j))));
  fit.observables = static_cast<int>(use.size());
  fit.chi_square = e.chi_square;
  fit.log_variance_sum = e.log_variance;
  const auto k = static_cast<double>(emulator.parameters().size());
  const auto n = static_cast<double>(use.size());
  fit.bic = e.deviance + k * std::log(std::max(n, 1.0));
  fit.p_value = chi_square_p_value(e.chi_square, std::max(1.0, n - k));
  fit.z.assign(problem.observables, not_a_number);
  fit.predicted.assign(problem.observables, not_a_number);
  fit.prediction_sd.assign(problem.observables, not_a_number);
  // Predictions for every simulator observable (unmeasured too, for the separating experiment).
  const auto all = emulator.predict(minimum.unit);
  for (std::size_t c = 0; c < problem.observables; ++c) fit.predicted[c] = all.mean(static_cast<Eigen::Index>(c));
  double sum = 0.0;
  for (std::size_t i = 0; i < use.size(); ++i) {
    const auto c = static_cast<std::size_t>(problem.columns[use[i]]);
    fit.prediction_sd[c] = std::sqrt(e.total_variance(static_cast<Eigen::Index>(i)));
    fit.z[c] = e.z(static_cast<Eigen::Index>(i));
    sum += fit.z[c] * fit.z[c];
  }
  fit.gap = std::sqrt(sum / std::max(1.0, n));
  return fit;
}

// Every measured group predicted by a fit on the other groups.
void held_out(const ModelEmulator& emulator, const Problem& problem, Fit& fit, std::uint64_t seed) {
  fit.held_out_z.assign(problem.observables, not_a_number);
  double sum = 0.0;
  int count = 0;
  for (std::size_t g = 0; g < problem.groups.size(); ++g) {
    std::vector<std::size_t> train, test;
    for (std::size_t i = 0; i < problem.group_of.size(); ++i) (problem.group_of[i] == g ? test : train).push_back(i);
    if (train.empty()) continue;
    const Eigen::VectorXd start = Eigen::Map<const Eigen::VectorXd>(fit.unit_point.data(), static_cast<Eigen::Index>(fit.unit_point.size()));
    const Fit other = fit_on(emulator, problem, train, seed + 31 * g, &start, 100);
    const Target target = target_of(*problem.measurements, problem.columns, test);
    const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(other.unit_point.data(), static_cast<Eigen::Index>(other.unit_point.size()));
    const Evaluation e = evaluate(emulator, target, u);
    for (std::size_t i = 0; i < test.size(); ++i) {
      const double z = e.z(static_cast<Eigen::Index>(i));
      fit.held_out_z[static_cast<std::size_t>(problem.columns[test[i]])] = z;
      sum += z * z;
      ++count;
    }
  }
  fit.held_out_gap = count > 0 ? std::sqrt(sum / count) : not_a_number;
}

Fit full_fit(const ModelEmulator& emulator, const Problem& problem, std::uint64_t seed) {
  Fit fit = fit_on(emulator, problem, all_indices(problem.columns.size()), seed);
  held_out(emulator, problem, fit, seed + 17);
  return fit;
}

// Standardised predictions' change along each parameter at `unit` (central differences).
Eigen::MatrixXd sensitivities(const ModelEmulator& emulator, const Target& target, const Eigen::VectorXd& unit, const Eigen::VectorXd& scale,
                              int first, int count) {
  Eigen::MatrixXd jacobian(static_cast<Eigen::Index>(target.columns.size()), count);
  const double h = 0.05;
  for (int j = 0; j < count; ++j) {
    Eigen::VectorXd up = unit, down = unit;
    up(first + j) = std::min(1.0, unit(first + j) + h);
    down(first + j) = std::max(0.0, unit(first + j) - h);
    const double step = up(first + j) - down(first + j);
    const Evaluation a = evaluate(emulator, target, up), b = evaluate(emulator, target, down);
    jacobian.col(j) = ((a.mean - b.mean).array() / scale.array()).matrix() / step;
  }
  return jacobian;
}

// The part of v outside the column span of `basis`.
Eigen::VectorXd beyond_span(const Eigen::MatrixXd& basis, const Eigen::VectorXd& v) {
  if (basis.cols() == 0) return v;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(basis, Eigen::ComputeThinU);
  const auto& s = svd.singularValues();
  Eigen::VectorXd out = v;
  for (Eigen::Index k = 0; k < s.size(); ++k)
    if (s(k) > 1e-8 * s(0)) out -= svd.matrixU().col(k) * svd.matrixU().col(k).dot(v);
  return out;
}

}  // namespace

// --- the diagnosis --------------------------------------------------------------------------

void require_usable(const Measurement& m) {
  if (!(m.sd > 0.0) || !std::isfinite(m.value))
    throw InputError(fmt::format("measurement {}: needs a finite value and an sd > 0 (got {} +- {})", m.id.label(), m.value, m.sd));
  // Squares and sums of squares of larger numbers overflow to inf, and the fits to NaN: no SI
  // measurement of a soil test comes near this.
  constexpr double largest_measured = 1e100;
  if (!(std::abs(m.value) < largest_measured && m.sd < largest_measured))
    throw InputError(fmt::format("measurement {}: {} +- {} is out of range (|value| and sd must be below {:g} in its unit)", m.id.label(), m.value,
                                 m.sd, largest_measured));
}

Diagnosis diagnose(EmulatorSet& emulators, const std::vector<Measurement>& measurements, const DiagnosisOptions& options) {
  Simulator& simulator = emulators.simulator();
  Diagnosis d;
  d.simulator = simulator.describe();
  d.settings = settings_json(options);
  d.observables = simulator.observables();
  d.measurements = measurements;
  if (measurements.empty()) throw InputError("diagnose: no measurements");
  for (const auto& m : measurements) {
    const auto at = std::find(d.observables.begin(), d.observables.end(), m.id);
    if (at == d.observables.end()) {
      std::string known;
      for (const auto& o : d.observables) known += "\n  " + o.label();
      throw InputError(fmt::format("measurement {} is not an observable of the simulator ({}); it gives:{}", m.id.label(), d.simulator, known));
    }
    require_usable(m);
    d.measured_columns.push_back(static_cast<int>(at - d.observables.begin()));
  }
  const auto progress = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };

  Problem problem;
  problem.measurements = &d.measurements;
  problem.columns = d.measured_columns;
  problem.observables = d.observables.size();
  problem.starts = options.fit_starts;
  for (const auto& m : measurements) {
    const auto find_or_add = [](std::vector<std::string>& list, const std::string& name) {
      const auto at = std::find(list.begin(), list.end(), name);
      if (at != list.end()) return static_cast<std::size_t>(at - list.begin());
      list.push_back(name);
      return list.size() - 1;
    };
    problem.group_of.push_back(find_or_add(problem.groups, m.id.group()));
    problem.experiment_of.push_back(find_or_add(problem.experiments, m.id.experiment));
  }
  const std::uint64_t seed = options.seed * 7777 + 1;

  // Where: the baseline calibrated on everything, its residuals, history matching, LOEO.
  const ModelEmulator& baseline = emulators.get(ModelSpec{});
  progress("calibrating the baseline");
  d.baseline = full_fit(baseline, problem, seed);
  // A non-finite fit (simulated observables or their noise out of any sensible range) would
  // give NaN scores and a verdict read from them: stop instead.
  if (!std::isfinite(d.baseline.chi_square))
    throw InputError(fmt::format("the calibrated baseline's chi^2 is not finite ({}): the emulators' predictions or variances are not "
                                 "finite here (the simulator's observables or their seed noise out of range, or too few of its runs "
                                 "measured them)",
                                 d.baseline.chi_square));
  {
    SeededRandom random(seed + 5);
    const Target all = target_of(d.measurements, problem.columns, all_indices(measurements.size()));
    std::vector<std::pair<std::string, std::vector<std::size_t>>> subsets{{"all", all_indices(measurements.size())}};
    for (std::size_t e = 0; e < problem.experiments.size(); ++e) {
      std::vector<std::size_t> members;
      for (std::size_t i = 0; i < measurements.size(); ++i)
        if (problem.experiment_of[i] == e) members.push_back(i);
      subsets.emplace_back(problem.experiments[e], members);
    }
    if (problem.groups.size() > problem.experiments.size())
      for (std::size_t g = 0; g < problem.groups.size(); ++g) {
        // An experiment of one group (no condition) is already its own subset.
        if (std::find(problem.experiments.begin(), problem.experiments.end(), problem.groups[g]) != problem.experiments.end()) continue;
        std::vector<std::size_t> members;
        for (std::size_t i = 0; i < measurements.size(); ++i)
          if (problem.group_of[i] == g) members.push_back(i);
        subsets.emplace_back(problem.groups[g], members);
      }
    std::vector<int> inside(subsets.size(), 0);
    std::vector<double> smallest(subsets.size(), std::numeric_limits<double>::infinity());
    const auto dims = static_cast<Eigen::Index>(baseline.parameters().size());
    for (int s = 0; s < options.history_samples; ++s) {
      Eigen::VectorXd u(dims);
      for (Eigen::Index j = 0; j < dims; ++j) u(j) = random.uniform();
      const Evaluation e = evaluate(baseline, all, u);
      const Eigen::ArrayXd implausibility = e.z.array().abs();
      for (std::size_t k = 0; k < subsets.size(); ++k) {
        double worst = 0.0;
        for (const auto i : subsets[k].second) worst = std::max(worst, implausibility(static_cast<Eigen::Index>(i)));
        if (worst < options.implausibility_cutoff) ++inside[k];
        smallest[k] = std::min(smallest[k], worst);
      }
    }
    // The calibrated optimum too: a small region that fits can fall between the uniform samples
    // (the share then reads 0 while the fit itself is not implausible). It counts towards the
    // smallest implausibility only, not the share, which stays a uniform estimate.
    {
      const Evaluation e = evaluate(baseline, all, Eigen::Map<const Eigen::VectorXd>(d.baseline.unit_point.data(), dims));
      for (std::size_t k = 0; k < subsets.size(); ++k) {
        double worst = 0.0;
        for (const auto i : subsets[k].second) worst = std::max(worst, std::abs(e.z(static_cast<Eigen::Index>(i))));
        smallest[k] = std::min(smallest[k], worst);
      }
    }
    for (std::size_t k = 0; k < subsets.size(); ++k)
      d.history.push_back({subsets[k].first, static_cast<double>(inside[k]) / std::max(1, options.history_samples), smallest[k]});
  }
  if (problem.experiments.size() > 1)
    for (std::size_t e = 0; e < problem.experiments.size(); ++e) {
      std::vector<std::size_t> train;
      for (std::size_t i = 0; i < measurements.size(); ++i)
        if (problem.experiment_of[i] != e) train.push_back(i);
      Fit fit = fit_on(baseline, problem, train, seed + 101 * (e + 1));
      // The held-out experiment's residuals at the others' optimum.
      const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(fit.unit_point.data(), static_cast<Eigen::Index>(fit.unit_point.size()));
      const auto prediction = baseline.predict(u);
      for (std::size_t i = 0; i < measurements.size(); ++i) {
        if (problem.experiment_of[i] != e) continue;
        const auto c = static_cast<Eigen::Index>(problem.columns[i]);
        const double var = residual_variance(measurements[i], prediction.variance(c), prediction.noise(c));
        fit.z[static_cast<std::size_t>(c)] = standardised_residual(measurements[i].value, measurements[i].lower_bound, prediction.mean(c), var);
        fit.prediction_sd[static_cast<std::size_t>(c)] = std::sqrt(var);
      }
      d.leave_one_experiment_out.emplace_back(problem.experiments[e], std::move(fit));
    }

  // Which: the screen at the baseline optimum, then a refit of every candidate.
  const auto catalog = simulator.effects();
  std::vector<std::string> names = options.candidates;
  if (names.empty())
    for (const auto& effect : catalog) names.push_back(effect.name);
  const Target all = target_of(d.measurements, problem.columns, all_indices(measurements.size()));
  const Eigen::VectorXd u0 = Eigen::Map<const Eigen::VectorXd>(d.baseline.unit_point.data(), static_cast<Eigen::Index>(d.baseline.unit_point.size()));
  const Evaluation at_baseline = evaluate(baseline, all, u0);
  const Eigen::VectorXd scale = at_baseline.total_variance.array().sqrt();
  const Eigen::VectorXd residual = at_baseline.z;
  const int theta = static_cast<int>(simulator.calibration_parameters().size());
  const Eigen::MatrixXd theta_span = sensitivities(baseline, all, u0, scale, 0, theta);
  const Eigen::VectorXd unabsorbed = beyond_span(theta_span, residual);
  std::map<std::string, Eigen::VectorXd> signatures;  // beyond theta's span, for identifiability
  for (const auto& name : names) {
    const ModelSpec model{{name}};
    const ModelEmulator& emulator = emulators.get(model);
    progress(fmt::format("refitting {}", name));
    CandidateScore score;
    score.model = model;
    // Signature: the change the effect makes at the baseline optimum, from off (or from the
    // baseline model's prediction when it has no off value) to each of three magnitudes.
    const Effect& effect = find_effect(catalog, name);
    Eigen::VectorXd best_signature = Eigen::VectorXd::Zero(residual.size());
    for (const double level : {0.25, 0.5, 1.0}) {
      Eigen::VectorXd u(emulator.parameters().size());
      u.head(theta) = u0;
      Eigen::VectorXd off = u;
      for (std::size_t j = 0; j < effect.parameters.size(); ++j) {
        const Parameter& p = effect.parameters[j];
        const double u_off = std::isfinite(p.off_value) ? p.to_unit(p.off_value) : 0.0;
        off(theta + static_cast<Eigen::Index>(j)) = u_off;
        u(theta + static_cast<Eigen::Index>(j)) = u_off + level * ((u_off > 0.5 ? 0.0 : 1.0) - u_off);
      }
      const Evaluation with = evaluate(emulator, all, u);
      const Eigen::VectorXd reference = effect.has_off_value() ? evaluate(emulator, all, off).mean : at_baseline.mean;
      const Eigen::VectorXd signature = beyond_span(theta_span, ((with.mean - reference).array() / scale.array()).matrix());
      const double norm = signature.norm();
      double share = 0.0;
      if (norm > 0.0 && unabsorbed.norm() > 0.0) {
        const double cosine = signature.dot(unabsorbed) / (norm * unabsorbed.norm());
        share = cosine > 0.0 ? cosine * cosine : 0.0;
      }
      if (share >= score.screen) {
        score.screen = share;
        score.signature_norm = norm;
        best_signature = signature;
      }
    }
    signatures[name] = best_signature;
    score.fit = full_fit(emulator, problem, seed + text_hash(name) % 9973);
    score.delta_bic = d.baseline.bic - score.fit.bic;
    score.held_out_gain = d.baseline.held_out_gap - score.fit.held_out_gap;
    d.candidates.push_back(std::move(score));
  }
  // A held-out gap that grows by more than held_out_veto over the reference model's vetoes the
  // in-sample evidence (NaN: one group only, nothing held out, no veto).
  const auto held_out_vetoed = [&](double gap, double reference_gap) { return gap - reference_gap > options.held_out_veto; };
  const auto vetoed = [&](const CandidateScore& c) { return held_out_vetoed(c.fit.held_out_gap, d.baseline.held_out_gap); };
  // Ranked by Delta BIC, the vetoed after the others: a vetoed candidate is no answer, and the
  // next one is judged on its own evidence rather than hidden behind it.
  std::stable_sort(d.candidates.begin(), d.candidates.end(), [](const auto& a, const auto& b) { return a.delta_bic > b.delta_bic; });
  std::stable_partition(d.candidates.begin(), d.candidates.end(), [&](const CandidateScore& c) { return !vetoed(c); });

  // Decide (thresholds in DiagnosisOptions, fixed before validation).
  Verdict& v = d.verdict;
  d.chosen = d.baseline;
  const CandidateScore* best = d.candidates.empty() ? nullptr : &d.candidates.front();
  const bool strong = best && best->delta_bic >= options.evidence_bic && !vetoed(*best);
  // What a verdict without an effect says of the strongest candidates it set aside.
  std::string set_aside;
  if (best) set_aside = fmt::format(" (best: {}, Delta BIC {:.1f})", best->model.name(), best->delta_bic);
  for (const auto& c : d.candidates)
    if (vetoed(c) && c.delta_bic >= options.evidence_bic) {
      set_aside += fmt::format("; {} (Delta BIC {:.1f}) is set aside: its held-out gap grows by {:.3g}, more than {}", c.model.name(),
                               c.delta_bic, c.fit.held_out_gap - d.baseline.held_out_gap, options.held_out_veto);
      break;
    }
  if (!strong) {
    if (d.baseline.p_value >= options.adequate_p) {
      v.kind = "no-effect-needed";
      v.explanation = fmt::format("the calibrated baseline fits within noise (chi^2 = {:.2f} on {} observables, p = {:.3g}); no candidate "
                                  "improves BIC by {} or more without a worse held-out gap{}",
                                  d.baseline.chi_square, d.baseline.observables, d.baseline.p_value, options.evidence_bic, set_aside);
    } else {
      v.kind = "none-of-the-candidates";
      v.explanation = fmt::format("the baseline misses (p = {:.3g}) and no candidate improves BIC by {} or more without a worse held-out "
                                  "gap{}",
                                  d.baseline.p_value, options.evidence_bic, set_aside);
    }
  } else {
    Fit chosen = best->fit;
    v.kind = "effect";
    v.effects = {best->model.name()};
    bool settled = false;
    if (options.try_pairs && d.candidates.size() > 1) {
      // A second effect beside the first (forward selection): the best single paired with every
      // other candidate, whatever that one scored alone (a weak effect beside a strong one is
      // masked until the strong one is modelled), plus the pairs of the next strongest (the best
      // single may be a compromise between two others). Tried whenever one effect is named, not
      // only when it leaves a gap: a single that fits within noise can still hide a weaker
      // partner. The pair must lower BIC below the best single's by evidence_bic (the extra
      // parameter's log n penalty included), and its held-out gap must not grow by more than the
      // held-out veto allows, as for a single against the baseline.
      const std::size_t singles = d.candidates.size();
      const std::size_t top = std::min(singles, static_cast<std::size_t>(std::max(2, options.pair_candidates)));
      std::vector<std::pair<std::size_t, std::size_t>> pairs;
      for (std::size_t b = 1; b < singles; ++b) pairs.emplace_back(0, b);
      for (std::size_t a = 1; a < top; ++a)
        for (std::size_t b = a + 1; b < top; ++b)
          if (d.candidates[b].delta_bic >= 0.0) pairs.emplace_back(a, b);
      const double single_bic = best->fit.bic, single_held_out = best->fit.held_out_gap;
      const std::string single_name = best->model.name();
      const double single_p = best->fit.p_value;
      std::optional<Fit> best_pair;
      for (const auto& [a, b] : pairs) {
        std::vector<std::string> pair{d.candidates[a].model.name(), d.candidates[b].model.name()};
        std::sort(pair.begin(), pair.end(), [&](const std::string& x, const std::string& y) {
          const auto rank = [&](const std::string& n) { return std::find_if(catalog.begin(), catalog.end(), [&](const Effect& e) { return e.name == n; }) - catalog.begin(); };
          return rank(x) < rank(y);
        });
        const ModelSpec model{pair};
        progress(fmt::format("refitting the pair {}", model.name()));
        const ModelEmulator& emulator = emulators.get(model);
        Fit fit = full_fit(emulator, problem, seed + text_hash(model.name()) % 9973);
        CandidateScore score;
        score.model = model;
        score.fit = fit;
        score.delta_bic = d.baseline.bic - fit.bic;
        score.held_out_gain = d.baseline.held_out_gap - fit.held_out_gap;
        d.candidates.push_back(score);  // may move the singles: indices only above
        if (fit.bic < single_bic - options.evidence_bic && !held_out_vetoed(fit.held_out_gap, single_held_out) &&
            (!best_pair || fit.bic < best_pair->bic))
          best_pair = fit;
      }
      best = &d.candidates.front();
      if (best_pair && best_pair->p_value >= options.residual_p) {
        v.kind = "two-effects";
        v.effects = best_pair->model.effects;
        v.explanation = single_p < options.residual_p
                            ? fmt::format("one effect leaves a gap (best single: {}, p = {:.3g}); {} closes it (p = {:.3g}, BIC {:.1f} below the single)",
                                          single_name, single_p, best_pair->model.name(), best_pair->p_value, single_bic - best_pair->bic)
                            : fmt::format("{} fits better than the best single, {} (BIC {:.1f} below it; p = {:.3g} against {:.3g})",
                                          best_pair->model.name(), single_name, single_bic - best_pair->bic, best_pair->p_value, single_p);
        chosen = *best_pair;
        settled = true;
      }
    }
    const CandidateScore* second = d.candidates.size() > 1 ? &d.candidates[1] : nullptr;
    if (!settled && best->fit.p_value < options.residual_p) {
      v.kind = "none-of-the-candidates";
      v.effects.clear();
      v.explanation = fmt::format("{} explains part of the gap (Delta BIC {:.1f}) but a discrepancy remains (p = {:.3g} after the refit)",
                                  best->model.name(), best->delta_bic, best->fit.p_value);
      chosen = best->fit;
      settled = true;
    }
    if (!settled && second && second->model.effects.size() == 1 && !vetoed(*second) &&
        second->delta_bic >= best->delta_bic - options.ambiguity_bic) {
      v.kind = "not-identifiable";
      v.effects = {best->model.name(), second->model.name()};
      v.explanation = fmt::format("{} and {} explain the gap equally well (Delta BIC {:.1f} and {:.1f})", best->model.name(),
                                  second->model.name(), best->delta_bic, second->delta_bic);
      // Which observables (any the simulator gives, measured or not) tell them apart: their
      // predictions at their own optima, in combined emulator and seed sd.
      const ModelEmulator& ea = emulators.get(best->model);
      const ModelEmulator& eb = emulators.get(second->model);
      const auto pa = ea.predict(Eigen::Map<const Eigen::VectorXd>(best->fit.unit_point.data(), static_cast<Eigen::Index>(best->fit.unit_point.size())));
      const auto pb = eb.predict(Eigen::Map<const Eigen::VectorXd>(second->fit.unit_point.data(), static_cast<Eigen::Index>(second->fit.unit_point.size())));
      std::map<std::string, double> by_group;
      for (std::size_t c = 0; c < d.observables.size(); ++c) {
        const auto k = static_cast<Eigen::Index>(c);
        const double separation = std::fabs(pa.mean(k) - pb.mean(k)) / std::sqrt(pa.variance(k) + pb.variance(k) + pa.noise(k) + pb.noise(k) + 1e-300);
        auto& slot = by_group[d.observables[c].label()];
        slot = std::max(slot, separation);
      }
      for (const auto& [label, separation] : by_group) v.separating_observables.emplace_back(label, separation);
      std::sort(v.separating_observables.begin(), v.separating_observables.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
      if (v.separating_observables.size() > 8) v.separating_observables.resize(8);
      if (!v.separating_observables.empty())
        v.explanation += fmt::format("; measure {} to separate them ({:.1f} sd apart at their optima)", v.separating_observables.front().first,
                                     v.separating_observables.front().second);
      settled = true;
    }
    if (!settled)
      v.explanation = fmt::format("{} improves BIC by {:.1f} over the baseline (next: {}), fits within noise after the refit (p = {:.3g})",
                                  best->model.name(), best->delta_bic, second ? fmt::format("{} {:.1f}", second->model.name(), second->delta_bic) : "none",
                                  best->fit.p_value);
    d.chosen = chosen;
  }
  std::stable_sort(d.candidates.begin(), d.candidates.end(), [](const auto& a, const auto& b) { return a.delta_bic > b.delta_bic; });
  std::stable_partition(d.candidates.begin(), d.candidates.end(), [&](const CandidateScore& c) { return !vetoed(c); });
  // The ranking: named answer first, then candidates by Delta BIC with "none" where the
  // evidence threshold falls (the vetoed after it).
  if (v.kind == "two-effects") v.ranking.push_back(ModelSpec{v.effects}.name());
  bool none_placed = false;
  for (const auto& c : d.candidates) {
    if (c.model.effects.size() != 1) continue;
    if (!none_placed && (c.delta_bic < options.evidence_bic || vetoed(c))) {
      v.ranking.emplace_back("none");
      none_placed = true;
    }
    v.ranking.push_back(c.model.name());
  }
  if (!none_placed) v.ranking.emplace_back("none");

  // What an added measurement would tell: for each candidate, the unmeasured observables where
  // its fitted prediction and the baseline's differ most.
  {
    const auto point = [](const Fit& f) { return Eigen::Map<const Eigen::VectorXd>(f.unit_point.data(), static_cast<Eigen::Index>(f.unit_point.size())); };
    const auto at_base = baseline.predict(point(d.baseline));
    for (const auto& c : d.candidates) {
      if (c.model.effects.size() != 1) continue;
      const auto at_candidate = emulators.get(c.model).predict(point(c.fit));
      std::vector<InformativeObservable> list;
      for (std::size_t k = 0; k < d.observables.size(); ++k) {
        if (std::find(d.measured_columns.begin(), d.measured_columns.end(), static_cast<int>(k)) != d.measured_columns.end()) continue;
        const auto i = static_cast<Eigen::Index>(k);
        const double sd = std::sqrt(at_base.variance(i) + at_candidate.variance(i) + at_base.noise(i) + at_candidate.noise(i) + 1e-300);
        list.push_back({c.model.name(), d.observables[k].label(), std::fabs(at_candidate.mean(i) - at_base.mean(i)) / sd});
      }
      std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.separation > b.separation; });
      if (list.size() > 3) list.resize(3);
      d.informative.insert(d.informative.end(), list.begin(), list.end());
    }
  }

  // How far: G before and after with bootstrap intervals over the measurement noise.
  GapSummary& g = d.gap;
  g.before = d.baseline.gap;
  g.after = d.chosen.gap;
  g.held_out_before = d.baseline.held_out_gap;
  g.held_out_after = d.chosen.held_out_gap;
  g.shrinkage = g.held_out_before > 0.0 ? 1.0 - g.held_out_after / g.held_out_before : not_a_number;
  if (options.bootstrap > 0) {
    progress(fmt::format("bootstrap: {} replicates", options.bootstrap));
    SeededRandom random(seed + 99);
    std::vector<double> before, after, shrink;
    const ModelEmulator& chosen_emulator = emulators.get(d.chosen.model);
    // Replicates are drawn around the truth's best estimate, not around the measurements: a
    // measurement is already the truth plus noise, and noise added to it again inflates every
    // replicate's misfit (the point estimate then fell outside its own interval). The estimate
    // keeps the residuals r from the chosen model's predictions m, shrunk by one factor k so
    // that, summed in the fit's weights 1/V, the replicates' expected squared residuals equal the
    // measured ones: k^2 sum r^2/V + sum e^2/V = sum r^2/V (k = 0 where the residuals are all
    // noise). One pooled factor, as clipping each residual alone would bias a fit that is right.
    // The noise e^2 of a reported value is Measurement::reported_variance (s^2, and the test's own
    // scatter where s does not hold it).
    const auto start_of = [](const Fit& f) { return Eigen::Map<const Eigen::VectorXd>(f.unit_point.data(), static_cast<Eigen::Index>(f.unit_point.size())); };
    const auto at_chosen = chosen_emulator.predict(start_of(d.chosen));
    std::vector<double> truth_estimate(d.measurements.size()), noise_sd(d.measurements.size());
    double noise_sum = 0.0, residual_sum = 0.0;
    for (std::size_t i = 0; i < d.measurements.size(); ++i) {
      const auto& m = d.measurements[i];
      const auto col = static_cast<std::size_t>(d.measured_columns[i]);
      noise_sd[i] = std::sqrt(m.reported_variance(at_chosen.noise(static_cast<Eigen::Index>(col))));
      const double predicted = d.chosen.predicted[col], sd = d.chosen.prediction_sd[col];
      if (m.lower_bound || !std::isfinite(predicted) || !(sd > 0.0)) continue;
      const double miss = m.value - predicted;
      noise_sum += noise_sd[i] * noise_sd[i] / (sd * sd);
      residual_sum += miss * miss / (sd * sd);
    }
    const double residual_kept = residual_sum > 0.0 ? std::sqrt(std::max(0.0, 1.0 - noise_sum / residual_sum)) : 0.0;
    for (std::size_t i = 0; i < d.measurements.size(); ++i) {
      const auto& m = d.measurements[i];
      const double predicted = d.chosen.predicted[static_cast<std::size_t>(d.measured_columns[i])];
      truth_estimate[i] = m.lower_bound || !std::isfinite(predicted) ? m.value : predicted + residual_kept * (m.value - predicted);
    }
    for (int b = 0; b < options.bootstrap; ++b) {
      std::vector<Measurement> replica = d.measurements;
      for (std::size_t i = 0; i < replica.size(); ++i) {
        auto& m = replica[i];
        const double normal = random.standard_normal();                         // drawn for a bound too, so the stream stays aligned
        if (!m.lower_bound) m.value = truth_estimate[i] + noise_sd[i] * normal;  // a bound is the rig's limit
      }
      Problem p = problem;
      p.measurements = &replica;
      // Every fit of a replicate searches as the estimate's did (as many starts and samples) and
      // from the estimate's point too: one local search from that point can stay in an optimum
      // that the estimate's search left, and the interval then missed its own estimate (a DEM
      // twin's shrinkage: 0.07 against [0.22, 0.34]).
      const Eigen::VectorXd s0 = start_of(d.baseline), s1 = start_of(d.chosen);
      Fit f0 = fit_on(baseline, p, all_indices(replica.size()), seed + 1000 + b, &s0);
      Fit f1 = fit_on(chosen_emulator, p, all_indices(replica.size()), seed + 2000 + b, &s1);
      held_out(baseline, p, f0, seed + 3000 + b);
      held_out(chosen_emulator, p, f1, seed + 4000 + b);
      before.push_back(f0.gap);
      after.push_back(f1.gap);
      if (f0.held_out_gap > 0.0) shrink.push_back(1.0 - f1.held_out_gap / f0.held_out_gap);
    }
    g.before_low = percentile(before, 0.025);
    g.before_high = percentile(before, 0.975);
    g.after_low = percentile(after, 0.025);
    g.after_high = percentile(after, 0.975);
    if (!shrink.empty()) {
      g.shrinkage_low = percentile(shrink, 0.025);
      g.shrinkage_high = percentile(shrink, 0.975);
    }
  }
  std::vector<const ModelSpec*> checked{&d.baseline.model};
  if (!d.chosen.model.is_baseline()) checked.push_back(&d.chosen.model);
  for (const ModelSpec* model : checked) {
    const ModelEmulator& emulator = emulators.get(*model);
    for (const int column : d.measured_columns) d.emulator_quality.push_back(emulator.quality(column));
  }
  d.runs = emulators.runs();
  return d;
}

bool confirmation_agrees(const Diagnosis& d) {
  return !(d.confirmed.gap_after > d.chosen.gap + confirmation_gap_tolerance);  // NaN (not confirmed): agrees
}

void confirm(EmulatorSet& emulators, Diagnosis& d, std::uint64_t seed) {
  auto& c = d.confirmed;
  const auto simulate_at = [&](const Fit& fit, std::vector<double>& values, std::vector<double>& z) {
    Eigen::MatrixXd point(1, static_cast<Eigen::Index>(fit.parameters.size()));
    for (std::size_t j = 0; j < fit.parameters.size(); ++j) point(0, static_cast<Eigen::Index>(j)) = fit.parameters[j];
    const RunOutputs out = emulators.simulator().simulate(fit.model, point, seed, "confirm:" + fit.model.name());
    const auto at = emulators.get(fit.model).predict(
        Eigen::Map<const Eigen::VectorXd>(fit.unit_point.data(), static_cast<Eigen::Index>(fit.unit_point.size())));
    values.assign(d.observables.size(), not_a_number);
    z.assign(d.observables.size(), not_a_number);
    for (std::size_t col = 0; col < d.observables.size(); ++col) values[col] = out.value(0, static_cast<Eigen::Index>(col));
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < d.measurements.size(); ++i) {
      const auto col = static_cast<std::size_t>(d.measured_columns[i]);
      const auto& m = d.measurements[i];
      // The run's own seed noise stands where the emulator's variance would: the run is one
      // draw around the mean the measurement is compared with, beside the measurement's noise.
      const double seed_noise = at.noise(static_cast<Eigen::Index>(col));
      const double var = residual_variance(m, seed_noise, seed_noise);
      // A simulated bound counts as a value (the run says only that the quantity lies above it).
      z[col] = standardised_residual(m.value, m.lower_bound, values[col], var);
      if (std::isfinite(z[col])) {
        sum += z[col] * z[col];
        ++n;
      }
    }
    return n > 0 ? std::sqrt(sum / n) : not_a_number;
  };
  c.gap_before = simulate_at(d.baseline, c.baseline_values, c.baseline_z);
  if (d.chosen.model.is_baseline()) {
    c.gap_after = c.gap_before;
    c.chosen_values = c.baseline_values;
    c.chosen_z = c.baseline_z;
  } else {
    c.gap_after = simulate_at(d.chosen, c.chosen_values, c.chosen_z);
  }
}

}  // namespace tilth::calibration::diagnosis
