// SPDX-License-Identifier: MIT
#include "campaign.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include "embedded_campaigns.hpp"
#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/model.hpp"
#include "yaml_reader.hpp"
#include "tilth/experiments/experiments.hpp"
#include "tilth/experiments/observable_file.hpp"

namespace tilth::calibration::campaign {

const Settings& Campaign::settings_for(const std::string& experiment) const {
  static const Settings none;
  for (const auto& [experiment_name, s] : settings)
    if (experiment_name == experiment) return s;
  return none;
}

std::string conditions_text(const ex::ObservableRecord& record) {
  std::string text;
  for (const auto& [key, value] : record.conditions) text += fmt::format("{}{} = {}", text.empty() ? "" : ", ", key, ex::format_value(value));
  return text;
}

const Factor& Campaign::factor(const std::string& symbol) const {
  for (const auto& f : factors)
    if (f.symbol == symbol) return f;
  throw CampaignError(fmt::format("{}: no factor '{}'", file.string(), symbol));
}

Campaign load_campaign(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw CampaignError(fmt::format("{}: campaign file not found", path.string()));
  const Reader r(path);
  const YAML::Node root = r.load("campaign file");
  r.only(root, "", {"name", "description", "seed", "measurements", "target", "settings", "factors", "screening", "steepest",
                    "box_behnken", "verification", "paper_data"});
  Campaign c;
  c.file = path;
  const auto base = path.parent_path();
  c.name = r.text(root, "", "name");
  c.description = r.text_or(root, "", "description", "");
  c.seed = static_cast<std::uint64_t>(r.integer_or(root, "", "seed", 1, 0, 1 << 30));

  // Fixed settings per experiment; each experiment must exist.
  c.settings = read_experiment_settings(r, root["settings"]);

  // The measurements: a physical observable file.
  const std::string measurements = r.text(root, "", "measurements");
  c.measurements = std::filesystem::path(measurements).is_absolute() ? std::filesystem::path(measurements) : base / measurements;
  if (!std::filesystem::exists(c.measurements))
    r.fail(root["measurements"], "measurements", fmt::format("measurement file '{}' not found", c.measurements.string()));
  if (std::filesystem::is_directory(c.measurements))
    r.fail(root["measurements"], "measurements", fmt::format("'{}' is a folder, not a measurement file", c.measurements.string()));
  ex::ObservableFile physical;
  try {
    physical = ex::read_observable_file(c.measurements);
    // A record of an experiment that does not exist, or of an observable its experiment does not
    // report (a misspelt name), would be matched to nothing: the campaign would then say only
    // that the measurement is missing, or (for an experiment it does not use) nothing at all.
    const Reader measured(c.measurements);
    for (std::size_t k = 0; k < physical.records.size(); ++k) {
      const auto& record = physical.records[k];
      try {
        (void)ex::experiment_definition(record.experiment);
      } catch (const std::exception& e) {
        const YAML::Node records = YAML::LoadFile(c.measurements.string())["records"];
        measured.fail(records[k]["experiment"], fmt::format("records[{}].experiment", k), e.what());
      }
      for (const auto& o : record.observables) {
        try {
          (void)ex::observable_spec(record.experiment, o.name);
        } catch (const std::exception& e) {
          const YAML::Node records = YAML::LoadFile(c.measurements.string())["records"];
          measured.fail(records[k]["observables"][o.name], fmt::format("records[{}].observables.{}", k, o.name), e.what());
        }
      }
    }
  } catch (const std::exception& e) {
    r.fail(root["measurements"], "measurements", e.what());
  }
  // An experiment's parameters as the campaign simulates them (its settings with the defaults).
  const auto resolve_settings = [&](const std::string& experiment) {
    return ex::resolve_parameters(experiment, parameter_set(c.settings_for(experiment)));
  };
  const auto has_parameter = [](const ex::ResolvedParameters& parameters, const std::string& key) {
    const auto& specs = parameters.specs();
    return std::any_of(specs.begin(), specs.end(), [&](const ex::ParameterSpec& spec) { return spec.key == key; });
  };
  const auto note_once = [&](const std::string& note) {
    if (std::find(c.input_notes.begin(), c.input_notes.end(), note) == c.input_notes.end()) c.input_notes.push_back(note);
  };
  // A measured condition against the simulated value of its key: true when they differ.
  const auto differs = [](const ex::Value& simulated, const ex::Value& measured_value) {
    return std::holds_alternative<double>(simulated) && std::holds_alternative<double>(measured_value)
               ? std::get<double>(simulated) != std::get<double>(measured_value)
               : ex::format_value(simulated) != ex::format_value(measured_value);
  };
  const auto conditions_match = [&](const ex::ObservableRecord& record, const ex::ResolvedParameters& simulated) {
    return std::none_of(record.conditions.begin(), record.conditions.end(), [&](const auto& condition) {
      return simulated.has_value(condition.first) && differs(simulated.value(condition.first), condition.second);
    });
  };
  // The record of `experiment` that measures `observable` and that the campaign compares with:
  // of several, the first measured at the conditions the campaign simulates, else the first with
  // a value (not only a bound), else the first; the choice is noted.
  const auto measuring_record = [&](const std::string& experiment, const std::string& observable) -> const ex::ObservableRecord* {
    std::vector<const ex::ObservableRecord*> found;
    for (const auto& record : physical.records)
      if (record.experiment == experiment && record.find(observable) != nullptr) found.push_back(&record);
    if (found.size() <= 1) return found.empty() ? nullptr : found.front();
    const ex::ResolvedParameters simulated = resolve_settings(experiment);
    const auto valued = [&](const ex::ObservableRecord* record) { return !record->find(observable)->estimate.lower_bound; };
    const ex::ObservableRecord* chosen = nullptr;
    std::string why;
    for (const auto* record : found)
      if (!chosen && valued(record) && conditions_match(*record, simulated)) chosen = record, why = "measured at the simulated conditions";
    for (const auto* record : found)
      if (!chosen && valued(record)) chosen = record, why = "none was measured at the simulated conditions: the first with a value";
    if (!chosen) chosen = found.front(), why = "the first";
    const std::string at = conditions_text(*chosen);
    note_once(fmt::format("the measurement file {} has {} records of {} of {}; the campaign uses the one {}({})",
                                        c.measurements.string(), found.size(), observable, experiment,
                                        at.empty() ? "without conditions " : "at " + at + " ", why));
    return chosen;
  };

  const auto check_experiment = [&](const YAML::Node& node, const std::string& key, const std::string& name) {
    try {
      (void)ex::experiment_definition(name);
    } catch (const std::exception& e) {
      r.fail(node, key, e.what());
    }
  };
  // The measured record's conditions against the simulated experiment's parameters (the
  // settings with the defaults); each difference noted once, and each condition the experiment
  // has no parameter for (not compared: a misspelt key, or a condition the simulation lacks).
  const auto compare_conditions = [&](const ex::ObservableRecord& record, const std::string& observable) {
    const ex::ResolvedParameters simulated = resolve_settings(record.experiment);
    for (const auto& [key, measured_value] : record.conditions) {
      if (!has_parameter(simulated, key)) {
        note_once(fmt::format("{} of {} was measured at {} = {}, which is not a parameter of {}, so that condition is not compared "
                              "(`tilth experiment {} --help` lists its parameters)",
                              observable, record.experiment, key, ex::format_value(measured_value), record.experiment,
                              record.experiment));
        continue;
      }
      if (!simulated.has_value(key)) continue;
      const ex::Value& value = simulated.value(key);
      if (differs(value, measured_value))
        note_once(fmt::format("{} of {} was measured at {} = {}; the campaign simulates {} = {} (set it under settings.{} "
                              "to simulate the measured condition)",
                              observable, record.experiment, key, ex::format_value(measured_value), key, ex::format_value(value),
                              record.experiment));
    }
  };
  // An observable the experiment reports, measured in the unit the simulation reports it in.
  const auto check_observable = [&](const YAML::Node& node, const std::string& key, const std::string& experiment,
                                    const std::string& observable) {
    ex::ObservableSpec spec;
    try {
      spec = ex::observable_spec(experiment, observable);
    } catch (const std::exception& e) {
      r.fail(node, key, e.what());
    }
    const ex::ObservableRecord* record = measuring_record(experiment, observable);
    if (!record)
      r.fail(node, key, fmt::format("the measurement file {} has no {} for {}", c.measurements.string(), observable, experiment));
    const ex::Observable* m = record->find(observable);
    if (m->unit != spec.unit)
      r.fail(node, key,
             fmt::format("the measurement file {} gives {} of {} in '{}', the simulation reports it in '{}': convert the measurement",
                         c.measurements.string(), observable, experiment, m->unit, spec.unit));
    compare_conditions(*record, observable);
    return m;
  };

  // The target: a measured observable with an sd (the file's, or one the campaign states).
  const YAML::Node target = root["target"];
  if (!target) r.fail(root, "target", "missing");
  r.only(target, "target", {"experiment", "observable", "sd"});
  c.target.experiment = r.text(target, "target", "experiment");
  check_experiment(target["experiment"], "target.experiment", c.target.experiment);
  c.target.observable = r.text(target, "target", "observable");
  const ex::Observable* goal = check_observable(target["observable"], "target.observable", c.target.experiment, c.target.observable);
  if (goal->estimate.lower_bound)
    r.fail(target["observable"], "target.observable",
           fmt::format("the measurement file {} gives only a lower bound for {} (bound: lower); a target needs a value", c.measurements.string(),
                       c.target.observable));
  c.target.value = goal->estimate.value;
  c.target.unit = goal->unit;
  if (c.settings_for(c.target.experiment).empty())
    c.input_notes.push_back(fmt::format("target.experiment: {} has no settings, so the campaign simulates it at the experiment's "
                                        "defaults (the paper's scale: `tilth experiment {} --help`)",
                                        c.target.experiment, c.target.experiment));
  if (std::isfinite(goal->estimate.sd)) {
    c.target.sd = goal->estimate.sd;
    c.target.sd_source = "measurement file";
    if (target["sd"] && !target["sd"].IsNull())
      c.input_notes.push_back(fmt::format("target.sd {} of the campaign file is not used: the measurement file {} gives sd {}",
                                          r.number(target, "target", "sd"), c.measurements.string(), goal->estimate.sd));
  } else if (target["sd"] && !target["sd"].IsNull()) {
    c.target.sd = r.number(target, "target", "sd");
    c.target.sd_source = "campaign file (stated there, not measured)";
  } else {
    r.fail(target, "target.sd",
           fmt::format("the target {} of {} has no sd: the measurement file {} gives none, so state one here", c.target.observable,
                       c.target.experiment, c.measurements.string()));
  }
  // A stated sd is pointed at where it is written, not at the target's mapping (another line
  // in block style); the file's sd has no place in the campaign file but the target.
  if (!(c.target.sd > 0.0)) {
    if (c.target.sd_source == "measurement file")
      r.fail(target, "target.sd",
             fmt::format("the measurement file {} gives sd {} for {} of {}: a target needs an sd > 0", c.measurements.string(),
                         c.target.sd, c.target.observable, c.target.experiment));
    r.fail(target["sd"], "target.sd", "must be > 0");
  }

  // Factors: parameters of the target experiment, screening levels inside the valid range.
  const YAML::Node factors = root["factors"];
  if (!factors || !factors.IsSequence() || factors.size() < 2) r.fail(root, "factors", "must list at least two factors");
  // An experiment's parameters with its settings and one factor's parameter at `at`; throws
  // ParameterError naming the key.
  const auto resolve_with = [&](const std::string& experiment, const std::string& parameter, double at) {
    Settings s = c.settings_for(experiment);
    s.emplace_back(parameter, fmt::format("{}", at));
    return ex::resolve_parameters(experiment, parameter_set(s));
  };
  const ex::ResolvedParameters target_parameters = resolve_settings(c.target.experiment);
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const YAML::Node f = factors[i];
    const std::string key = fmt::format("factors[{}]", i);
    r.only(f, key, {"symbol", "parameter", "low", "high"});
    Factor factor;
    factor.symbol = r.text(f, key, "symbol");
    factor.parameter = r.text(f, key, "parameter");
    factor.low = r.number(f, key, "low");
    factor.high = r.number(f, key, "high");
    if (!(factor.low < factor.high)) r.fail(f["high"], key + ".high", fmt::format("must be above low ({})", factor.low));
    if (!has_parameter(target_parameters, factor.parameter))
      r.fail(f["parameter"], key + ".parameter",
             fmt::format("{} has no parameter '{}' (`tilth experiment {} --help` lists them)", c.target.experiment, factor.parameter,
                         c.target.experiment));
    // A factor's value replaces a fixed setting of the same key in every run, so both cannot hold.
    for (const auto& [experiment, fixed] : c.settings)
      for (const auto& [setting, value] : fixed)
        if (setting == factor.parameter)
          r.fail(f["parameter"], key + ".parameter",
                 fmt::format("{} is a factor and also fixed under settings.{} ({} = {}): remove one of them", factor.parameter, experiment,
                             setting, value));
    for (const auto& other : c.factors)
      if (other.symbol == factor.symbol || other.parameter == factor.parameter)
        r.fail(f, key, fmt::format("factor {} ({}) is listed twice", factor.symbol, factor.parameter));
    ex::ParameterKind kind = ex::ParameterKind::number;
    for (const char* level : {"low", "high"}) {
      try {
        const auto resolved = resolve_with(c.target.experiment, factor.parameter, std::string(level) == "low" ? factor.low : factor.high);
        std::tie(factor.valid_min, factor.valid_max) = valid_interval(resolved.spec(factor.parameter));
        kind = resolved.spec(factor.parameter).kind;
      } catch (const std::exception& e) {
        r.fail(f[level], key + "." + level, e.what());
      }
    }
    // Centre points, path steps and design points fall between the levels: a whole-number
    // parameter (a sphere count) would be refused at its first fractional run, hours in.
    if (kind == ex::ParameterKind::integer)
      r.fail(f["parameter"], key + ".parameter",
             fmt::format("{} takes whole numbers, and a campaign sets its factors between their levels (centre points, path "
                         "steps, design points); calibrate a continuous parameter instead",
                         factor.parameter));
    c.factors.push_back(factor);
  }
  // Symbols are the response models' term names (A, AB, A2): identifiers, checked now rather
  // than at the first fit, after the screening's runs.
  std::vector<FactorRange> ranges;
  for (const auto& f : c.factors) ranges.push_back({f.symbol, f.low, f.high});
  {
    try {
      validate_factors(ranges);
    } catch (const std::exception& e) {
      r.fail(factors, "factors", fmt::format("{} (a symbol names the factor in the models' terms: A, AB, A2)", e.what()));
    }
  }

  // The designs the later stages build, checked now rather than hours into the campaign (the
  // screening's size also without a `screening:` block: its default).
  const YAML::Node screening = root["screening"];
  if (screening) {
    r.only(screening, "screening", {"runs", "centre_points", "alpha", "max_factors", "factors"});
    c.screening_runs = r.integer_or(screening, "screening", "runs", c.screening_runs, 4, 48);
  }
  {
    const YAML::Node where = screening && screening["runs"] ? screening["runs"] : (screening ? screening : factors);
    const std::vector<int> sizes = plackett_burman_run_options();
    if (std::find(sizes.begin(), sizes.end(), c.screening_runs) == sizes.end())
      r.fail(where, "screening.runs", fmt::format("Plackett-Burman designs here have 12, 20 or 24 runs, not {}", c.screening_runs));
    if (c.screening_runs - 1 < static_cast<int>(c.factors.size()))
      r.fail(where, "screening.runs",
             fmt::format("a {}-run Plackett-Burman design has room for {} factors, and the campaign has {}{}", c.screening_runs,
                         c.screening_runs - 1, c.factors.size(), screening && screening["runs"] ? "" : " (set screening.runs: 20 or 24)"));
  }
  if (const YAML::Node s = screening) {
    c.screening_centre = r.integer_or(s, "screening", "centre_points", 3, 0, 20);
    c.screening_alpha = r.number_or(s, "screening", "alpha", 0.05);
    if (!(c.screening_alpha > 0.0 && c.screening_alpha < 1.0)) r.fail(s["alpha"], "screening.alpha", "must be a probability: 0 < alpha < 1");
    // A response surface needs two factors at least (a central composite), Box-Behnken 3 to 7.
    c.screening_max = r.integer_or(s, "screening", "max_factors", 4, 2, 7);
    if (const YAML::Node chosen = s["factors"]) {
      if (!chosen.IsSequence() || chosen.size() < 2 || chosen.size() > 7)
        r.fail(chosen, "screening.factors", "must be a list of 2 to 7 factor symbols");
      for (const auto& symbol : chosen) {
        if (!symbol.IsScalar()) r.fail(symbol, "screening.factors", "must be a list of factor symbols");
        const auto name = symbol.as<std::string>();
        if (std::none_of(c.factors.begin(), c.factors.end(), [&](const Factor& f) { return f.symbol == name; }))
          r.fail(symbol, "screening.factors", fmt::format("'{}' is not one of the factors", name));
        if (std::find(c.steepest_factors.begin(), c.steepest_factors.end(), name) != c.steepest_factors.end())
          r.fail(symbol, "screening.factors", fmt::format("'{}' is listed twice", name));
        c.steepest_factors.push_back(name);
      }
    }
  }
  // Every screening run, checked now: factors valid one at a time can still be refused together
  // by the experiment (a lump wider than half its plate), which would stop the campaign after
  // the screening's other runs. The design is the one the screening runs (centre points too).
  {
    const int centre = c.screening_centre > 0 ? 1 : 0;  // the centre runs are alike
    const Eigen::MatrixXd runs = coded_to_actual(plackett_burman(static_cast<int>(c.factors.size()), c.screening_runs, centre).coded, ranges);
    for (Eigen::Index i = 0; i < runs.rows(); ++i) {
      Settings s = c.settings_for(c.target.experiment);
      std::string where;
      for (std::size_t j = 0; j < c.factors.size(); ++j) {
        const std::string value = format_level(runs(i, static_cast<Eigen::Index>(j)));  // as the run is given it
        s.emplace_back(c.factors[j].parameter, value);
        where += fmt::format("{}{} = {}", where.empty() ? "" : ", ", c.factors[j].symbol, value);
      }
      try {
        (void)ex::resolve_parameters(c.target.experiment, parameter_set(s));
      } catch (const std::exception& e) {
        r.fail(factors, "factors",
               fmt::format("the screening's run {} ({}) is refused by {}: {}; narrow the factors' ranges so that every "
                           "combination of their levels is valid",
                           i + 1, where, c.target.experiment, e.what()));
      }
    }
  }
  if (const YAML::Node s = root["steepest"]) {
    r.only(s, "steepest", {"rule", "step", "runs", "start"});
    c.steepest_rule = r.text_or(s, "steepest", "rule", c.steepest_rule);
    if (c.steepest_rule != "sign" && c.steepest_rule != "proportional") r.fail(s["rule"], "steepest.rule", "must be sign or proportional");
    c.steepest_step = r.number_or(s, "steepest", "step", c.steepest_step);
    if (!(c.steepest_step > 0.0)) r.fail(s["step"], "steepest.step", "must be > 0");
    c.steepest_runs = r.integer_or(s, "steepest", "runs", c.steepest_runs, 2, 50);
    c.steepest_start = r.text_or(s, "steepest", "start", c.steepest_start);
    if (c.steepest_start != "corner" && c.steepest_start != "centre") r.fail(s["start"], "steepest.start", "must be corner or centre");
  }
  if (const YAML::Node s = root["box_behnken"]) {
    r.only(s, "box_behnken", {"centre_points", "model", "reduce", "centre_step"});
    c.bbd_centre = r.integer_or(s, "box_behnken", "centre_points", c.bbd_centre, 2, 20);
    c.bbd_model = r.text_or(s, "box_behnken", "model", c.bbd_model);
    // Its terms are checked against the factors carried on where screening.factors names them,
    // else against every factor (those carried on are known only after the screening).
    std::vector<std::string> symbols = c.steepest_factors;
    if (symbols.empty())
      for (const auto& f : c.factors) symbols.push_back(f.symbol);
    std::vector<Term> terms;
    try {
      terms = model_terms(c.bbd_model, symbols);
    } catch (const std::exception& e) {
      r.fail(s["model"], "box_behnken.model",
             c.steepest_factors.empty() ? std::string(e.what())
                                        : fmt::format("{} (its factors are those of screening.factors)", e.what()));
    }
    // Box-Behnken and face-centred designs set each factor at three levels: no power above two.
    for (const Term& term : terms)
      if (std::any_of(term.powers.begin(), term.powers.end(), [](int power) { return power > 2; }))
        r.fail(s["model"], "box_behnken.model",
               fmt::format("the design sets each factor at three levels, so it cannot estimate {}: at most quadratic terms (linear, "
                           "2fi, quadratic, or terms: up to squares)",
                           term_name(term, symbols)));
    c.bbd_reduce = r.boolean_or(s, "box_behnken", "reduce", c.bbd_reduce);
    c.bbd_centre_step = r.integer_or(s, "box_behnken", "centre_step", 0, 0, c.steepest_runs);
  }
  if (const YAML::Node v = root["verification"]) {
    if (!v.IsSequence()) r.fail(v, "verification", "must be a list");
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string key = fmt::format("verification[{}]", i);
      r.only(v[i], key, {"experiment", "observable", "replicates", "paper"});
      Verification check;
      check.experiment = r.text(v[i], key, "experiment");
      check_experiment(v[i]["experiment"], key + ".experiment", check.experiment);
      try {
        (void)resolve_settings(check.experiment);
      } catch (const std::exception& e) {
        r.fail(v[i], key, e.what());
      }
      const bool noted_before = check.experiment == c.target.experiment ||
                                std::any_of(c.verification.begin(), c.verification.end(),
                                            [&](const Verification& earlier) { return earlier.experiment == check.experiment; });
      if (c.settings_for(check.experiment).empty() && !noted_before)
        c.input_notes.push_back(fmt::format("{}: {} has no settings, so its verification runs at the experiment's defaults (the "
                                            "paper's scale: `tilth experiment {} --help`)",
                                            key, check.experiment, check.experiment));
      // A verification run takes every factor at the optimum, so each must be a parameter of
      // this experiment too, valid over the factor's range.
      for (const auto& f : c.factors)
        for (const double at : {f.low, f.high}) {
          try {
            (void)resolve_with(check.experiment, f.parameter, at);
          } catch (const std::exception& e) {
            r.fail(v[i], key, fmt::format("factor {} ({}) at {}: {}", f.symbol, f.parameter, at, e.what()));
          }
        }
      check.observable = r.text(v[i], key, "observable");
      const ex::Observable* m = check_observable(v[i]["observable"], key + ".observable", check.experiment, check.observable);
      if (m->estimate.lower_bound)
        r.fail(v[i]["observable"], key + ".observable",
               fmt::format("the measurement file {} gives only a lower bound for {} (bound: lower); a verification needs a value",
                           c.measurements.string(), check.observable));
      check.measured = m->estimate.value;
      const bool is_target = check.experiment == c.target.experiment && check.observable == c.target.observable;
      check.measured_sd = is_target ? c.target.sd : m->estimate.sd;
      check.measured_n = std::max(m->estimate.n, 1);
      check.unit = m->unit;
      check.replicates = r.integer_or(v[i], key, "replicates", 1, 1, 50);
      if (v[i]["paper"]) {
        check.paper_value = r.number(v[i], key, "paper");
        check.has_paper_value = true;
      }
      c.verification.push_back(check);
    }
  }
  if (root["paper_data"]) {
    const std::string p = r.text(root, "", "paper_data");
    c.paper_data = std::filesystem::path(p).is_absolute() ? std::filesystem::path(p) : base / p;
    if (!std::filesystem::exists(*c.paper_data / "table7_steepest_ascent.csv"))
      r.fail(root["paper_data"], "paper_data", fmt::format("'{}' holds no table7_steepest_ascent.csv", c.paper_data->string()));
    // The paper's tables are matched to the campaign's by factor symbol: a campaign of other
    // factors (a copy of the paper's file, edited) would be set beside numbers of other ones.
    const std::vector<std::pair<std::string, std::string>> paper_factors = {
        {"A", "soil_restitution"}, {"B", "soil_friction"},          {"C", "soil_rolling_friction"}, {"D", "steel_restitution"},
        {"E", "steel_friction"},   {"F", "steel_rolling_friction"}, {"G", "surface_energy"}};
    for (const auto& f : c.factors)
      if (std::find(paper_factors.begin(), paper_factors.end(), std::pair{f.symbol, f.parameter}) == paper_factors.end())
        r.fail(root["paper_data"], "paper_data",
               fmt::format("the paper's tables are compared factor by factor, and factor {} ({}) is not one of the paper's (A "
                           "soil_restitution, B soil_friction, C soil_rolling_friction, D steel_restitution, E steel_friction, F "
                           "steel_rolling_friction, G surface_energy); remove paper_data for a campaign of other factors",
                           f.symbol, f.parameter));
    if (c.target.experiment != "repose-funnel" || c.target.observable != "repose_angle")
      r.fail(root["paper_data"], "paper_data", "the paper's tables are of the repose angle; remove paper_data for another target");
  }
  return c;
}

std::filesystem::path write_embedded_campaign(const std::filesystem::path& directory, bool full_scale) {
  std::filesystem::create_directories(directory);
  const auto write = [&](const char* name, std::string_view text) {
    std::ofstream out(directory / name, std::ios::binary);
    out << text;
    if (!out) throw CampaignError(fmt::format("{}: cannot write the embedded campaign", (directory / name).string()));
  };
  write("paper_measurements.yaml", embedded::paper_measurements);
  const char* name = full_scale ? "paper_full.yaml" : "paper_small.yaml";
  std::string text(full_scale ? embedded::paper_full : embedded::paper_small);
  // The embedded copy points at the paper's tables where this build found them.
  const std::string marker = "paper_data: ../data/paper";
  if (const auto at = text.find(marker); at != std::string::npos)
    text.replace(at, marker.size(), std::string("paper_data: ") + embedded::paper_data_dir);
  write(name, text);
  return directory / name;
}

}  // namespace tilth::calibration::campaign
