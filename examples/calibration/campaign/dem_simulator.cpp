// SPDX-License-Identifier: MIT
#include "dem_simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "embedded_campaigns.hpp"
#include "tilth/experiments/experiments.hpp"
#include "tilth_calibrate/csv.hpp"
#include "yaml_reader.hpp"

namespace tilth::calibration::campaign {

namespace {

namespace dx = tilth::calibration::diagnosis;

std::string shortest(double x) { return fmt::format("{}", x); }

Settings map_settings(const Reader& r, const YAML::Node& node, const std::string& key) {
  Settings s;
  if (!node || node.IsNull()) return s;
  if (!node.IsMap()) r.fail(node, key, "must be a mapping of parameters");
  for (const auto& entry : node) {
    if (!entry.second.IsScalar()) r.fail(entry.second, key + "." + entry.first.as<std::string>(), "must be a single value");
    s.emplace_back(entry.first.as<std::string>(), entry.second.as<std::string>());
  }
  return s;
}

// Settings `over` replace the same keys of `base`.
Settings merged(Settings base, const Settings& over) {
  for (const auto& [key, value] : over) {
    const std::string& name = key;  // clang before 16 cannot capture a structured binding
    const auto at = std::find_if(base.begin(), base.end(), [&](const auto& kv) { return kv.first == name; });
    if (at != base.end()) at->second = value;
    else base.emplace_back(key, value);
  }
  return base;
}

std::string value_of(const Settings& s, const std::string& key, const std::string& fallback) {
  for (const auto& [k, v] : s)
    if (k == key) return v;
  return fallback;
}

}  // namespace

std::string DiagnosisSuite::Group::condition_text() const {
  Settings sorted = conditions;
  std::sort(sorted.begin(), sorted.end());
  std::string text;
  for (const auto& [key, value] : sorted) text += (text.empty() ? "" : ",") + key + "=" + value;
  return text;
}

Settings DiagnosisSuite::settings_for(const std::string& experiment) const {
  for (const auto& [experiment_name, s] : settings)
    if (experiment_name == experiment) return s;
  return {};
}

DiagnosisSuite load_diagnosis_suite(const std::filesystem::path& file) {
  const Reader r(file);
  const YAML::Node root = r.load("diagnosis suite");
  r.only(root, "", {"name", "description", "settings", "groups", "calibration", "design"});
  DiagnosisSuite suite;
  suite.file = file;
  suite.name = r.text(root, "", "name");
  suite.description = r.text_or(root, "", "description", "");
  suite.settings = read_experiment_settings(r, root["settings"], false);  // checked with each group's conditions below
  const YAML::Node groups = root["groups"];
  if (!groups || !groups.IsSequence() || groups.size() == 0) r.fail(groups ? groups : root, "groups", "must be a non-empty list");
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const YAML::Node node = groups[g];
    const std::string key = fmt::format("groups[{}]", g);
    r.only(node, key, {"experiment", "conditions", "observables"});
    const std::string experiment = r.text(node, key, "experiment");
    try {
      (void)ex::experiment_definition(experiment);
    } catch (const std::exception& e) {
      r.fail(node["experiment"], key + ".experiment", e.what());
    }
    const YAML::Node observables = node["observables"];
    if (!observables || !observables.IsSequence() || observables.size() == 0) r.fail(observables ? observables : node, key + ".observables", "must be a non-empty list");
    std::vector<std::string> names;
    for (const auto& o : observables) {
      const auto name = o.as<std::string>();
      // Twice would make two simulated observables of one measurement (blamed on the file).
      if (std::find(names.begin(), names.end(), name) != names.end()) r.fail(o, key + ".observables", fmt::format("'{}' is listed twice", name));
      names.push_back(name);
      try {
        (void)ex::observable_spec(experiment, names.back());
      } catch (const std::exception& e) {
        r.fail(o, key + ".observables", e.what());
      }
    }
    const YAML::Node conditions = node["conditions"];
    std::vector<Settings> list;
    if (!conditions) list.emplace_back();
    else if (!conditions.IsSequence()) r.fail(conditions, key + ".conditions", "must be a list of mappings ({} for the settings as they are)");
    else
      for (std::size_t c = 0; c < conditions.size(); ++c) list.push_back(map_settings(r, conditions[c], fmt::format("{}.conditions[{}]", key, c)));
    for (std::size_t c = 0; c < list.size(); ++c) {
      DiagnosisSuite::Group group{experiment, list[c], names};
      try {
        (void)ex::resolve_parameters(experiment, parameter_set(merged(suite.settings_for(experiment), list[c])));
      } catch (const std::exception& e) {
        r.fail(conditions ? conditions[c] : node, fmt::format("{}.conditions[{}]", key, c), e.what());
      }
      suite.groups.push_back(std::move(group));
    }
  }
  if (const YAML::Node calibration = root["calibration"]) {
    if (!calibration.IsSequence() || calibration.size() == 0) r.fail(calibration, "calibration", "must be a non-empty list");
    for (std::size_t k = 0; k < calibration.size(); ++k) {
      const std::string key = fmt::format("calibration[{}]", k);
      r.only(calibration[k], key, {"parameter", "low", "high"});
      dx::Parameter p{r.text(calibration[k], key, "parameter"), r.number(calibration[k], key, "low"), r.number(calibration[k], key, "high"), ""};
      if (!(p.low < p.high)) r.fail(calibration[k], key, fmt::format("low ({}) must be below high ({})", p.low, p.high));
      for (const auto& group : suite.groups) {
        const auto specs = ex::experiment_definition(group.experiment).parameters();
        const auto spec = std::find_if(specs.begin(), specs.end(), [&](const ex::ParameterSpec& s) { return s.key == p.name; });
        if (spec == specs.end())
          r.fail(calibration[k]["parameter"], key + ".parameter", fmt::format("'{}' is not a parameter of {}", p.name, group.experiment));
        const auto [lo, hi] = valid_interval(*spec);
        if (p.low < lo || p.high > hi)
          r.fail(calibration[k], key, fmt::format("{} .. {} leaves {}'s valid range {} .. {}", p.low, p.high, p.name, lo, hi));
        p.unit = spec->unit;
      }
      suite.calibration.push_back(p);
    }
  } else {
    suite.calibration = dx::paper_calibration_parameters();
  }
  for (std::size_t a = 0; a < suite.calibration.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (suite.calibration[a].name == suite.calibration[b].name)
        r.fail(root["calibration"][a], fmt::format("calibration[{}]", a), fmt::format("'{}' is listed twice", suite.calibration[a].name));
  for (std::size_t a = 0; a < suite.groups.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (suite.groups[a].experiment == suite.groups[b].experiment && suite.groups[a].condition_text() == suite.groups[b].condition_text())
        r.fail(root["groups"], "groups", fmt::format("{} at {} is given twice", suite.groups[a].experiment,
                                                     suite.groups[a].conditions.empty() ? "the settings" : suite.groups[a].condition_text()));
  // A setting or condition on a calibration parameter would be overwritten by theta in every
  // run; one on a key that a candidate effect sets would put the effect into the baseline's runs,
  // which every candidate reuses as its runs at "off".
  const auto why_not = [&](const std::string& key, const YAML::Node& value) -> std::string {
    for (const auto& p : suite.calibration)
      if (p.name == key) return "a calibration parameter: the diagnosis sets it in every run";
    static const std::vector<std::pair<std::string, std::string>> set_by_effect{
        {"size_distribution", "psd"},           {"sieve_classes", "psd"},         {"rolling_damping_ratio", "rolling-epsd"},
        {"liquid_bridge_volume_ratio", "capillary"}, {"plasticity_ratio", "plasticity"}, {"base_roughness", "base-roughness"}};
    for (const auto& [owned, effect] : set_by_effect)
      if (owned == key) return fmt::format("set by the {} candidate: the baseline's runs would have the effect", effect);
    if (key == "rolling_model" && value.IsScalar() && value.as<std::string>() == "epsd")
      return "epsd rolling is the rolling-epsd candidate: the baseline's runs would have the effect";
    return "";
  };
  const auto check_keys = [&](const YAML::Node& map, const std::string& where) {
    if (!map || !map.IsMap()) return;
    for (const auto& kv : map) {
      const auto key = kv.first.as<std::string>();
      if (const std::string why = why_not(key, kv.second); !why.empty()) r.fail(kv.first, where + "." + key, fmt::format("'{}' is {}", key, why));
    }
  };
  if (const YAML::Node settings = root["settings"]; settings && settings.IsMap())
    for (const auto& kv : settings) check_keys(kv.second, "settings." + kv.first.as<std::string>());
  for (std::size_t g = 0; g < groups.size(); ++g)
    if (const YAML::Node conditions = groups[g]["conditions"]; conditions && conditions.IsSequence())
      for (std::size_t c = 0; c < conditions.size(); ++c) check_keys(conditions[c], fmt::format("groups[{}].conditions[{}]", g, c));
  if (const YAML::Node design = root["design"]) {
    r.only(design, "design", {"runs_per_dimension", "min_runs"});
    suite.runs_per_dimension = r.integer_or(design, "design", "runs_per_dimension", 10, 1, 1000);
    suite.min_runs = r.integer_or(design, "design", "min_runs", 20, 3, 100000);
  }
  return suite;
}

std::filesystem::path write_embedded_suite(const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  const auto file = directory / "diagnosis_dem_small.yaml";
  write_text_file(file, embedded::diagnosis_dem_small);
  return file;
}

DemSimulator::DemSimulator(DiagnosisSuite suite, Runner& runner) : suite_(std::move(suite)), runner_(runner) {}

std::string DemSimulator::describe() const {
  return fmt::format("DEM suite {} ({}): {} runs per design point", suite_.name, suite_.file.filename().string(), suite_.groups.size());
}

std::vector<dx::ObservableId> DemSimulator::observables() const {
  std::vector<dx::ObservableId> ids;
  for (const auto& group : suite_.groups)
    for (const auto& name : group.observables) {
      ids.push_back({group.experiment, group.condition_text(), name, ex::observable_spec(group.experiment, name).unit});
    }
  return ids;
}

std::vector<dx::Effect> DemSimulator::effects() const { return dx::effect_catalog(); }

std::vector<dx::Effect> DemSimulator::truth_effects() const {
  auto all = dx::effect_catalog();
  all.push_back({"decoy-friction", "soil-soil friction off its assumed 0.6 (not a catalog effect: G and C may absorb it)",
                 {{"soil_friction_shift", 0.0, 0.4, "1", 0.0}}});
  return all;
}

Settings DemSimulator::settings_of(const dx::ModelSpec& model, const std::vector<double>& point, const DiagnosisSuite::Group& group) const {
  Settings s = merged(suite_.settings_for(group.experiment), group.conditions);
  std::size_t column = 0;
  for (const auto& p : suite_.calibration) s = merged(s, {{p.name, shortest(point.at(column++))}});
  const auto catalog = truth_effects();
  for (const auto& name : model.effects) {
    const dx::Effect& effect = dx::find_effect(catalog, name);
    const double phi = point.at(column);
    column += effect.parameters.size();
    if (name == "psd") {
      if (phi <= 0.0) continue;
      const double d0 = 2.0 * std::stod(value_of(s, "particle_radius", "0.0015"));
      s.erase(std::remove_if(s.begin(), s.end(), [](const auto& kv) { return kv.first == "particle_radius"; }), s.end());
      const auto d = [&](double f) { return shortest(d0 * f); };
      s = merged(s, {{"size_distribution", "sieve"},
                     {"sieve_classes", fmt::format("{}:{}:0.25;{}:{}:0.5;{}:{}:0.25", d(1 - phi), d(1 - phi / 3), d(1 - phi / 3), d(1 + phi / 3),
                                                   d(1 + phi / 3), d(1 + phi))}});
    } else if (name == "rolling-epsd") {
      s = merged(s, {{"rolling_model", "epsd"}, {"rolling_damping_ratio", shortest(phi)}});
    } else if (name == "capillary") {
      if (phi > 0.0) s = merged(s, {{"liquid_bridge_volume_ratio", shortest(phi)}});
    } else if (name == "plasticity") {
      if (phi > 0.0) s = merged(s, {{"plasticity_ratio", shortest(phi)}});
    } else if (name == "base-roughness") {
      if (phi > 0.0) s = merged(s, {{"base_roughness", shortest(phi)}});
    } else if (name == "stiffness") {
      const double modulus = std::stod(value_of(s, "soil_shear_modulus", "1.15e7"));
      if (phi > 0.0) s = merged(s, {{"soil_shear_modulus", shortest(modulus * std::pow(10.0, phi))}});
    } else if (name == "decoy-friction") {
      const double friction = std::stod(value_of(s, "soil_friction", "0.6"));
      if (phi > 0.0) s = merged(s, {{"soil_friction", shortest(friction + phi)}});
    } else {
      throw CampaignError(fmt::format("the DEM suite has no mapping for effect '{}'", name));
    }
  }
  return s;
}

dx::RunOutputs DemSimulator::simulate(const dx::ModelSpec& model, const Eigen::MatrixXd& points, std::uint64_t seed, const std::string& stage) {
  std::vector<RunRequest> requests;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    std::vector<double> point(static_cast<std::size_t>(points.cols()));
    for (Eigen::Index j = 0; j < points.cols(); ++j) point[static_cast<std::size_t>(j)] = points(i, j);
    for (const auto& group : suite_.groups) {
      RunRequest r;
      r.label = fmt::format("{} #{} {}{}", model.name(), i + 1, group.experiment, group.conditions.empty() ? std::string() : fmt::format("[{}]", group.condition_text()));
      r.experiment = group.experiment;
      r.parameters = settings_of(model, point, group);
      r.seed = seed + static_cast<std::uint64_t>(i);
      requests.push_back(std::move(r));
    }
  }
  std::vector<std::string> failures;
  const auto records = runner_.run_allowing_failures(stage, std::move(requests), failures);
  failures_.insert(failures_.end(), failures.begin(), failures.end());
  const auto ids = observables();
  dx::RunOutputs out(points.rows(), static_cast<Eigen::Index>(ids.size()));
  std::size_t at = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    Eigen::Index column = 0;
    for (const auto& group : suite_.groups) {
      const auto& record = records[at++];
      for (const auto& name : group.observables) {
        if (record)
          if (const auto* o = record->find(name); o && std::isfinite(o->estimate.value)) {
            out.value(i, column) = o->estimate.value;
            out.lower_bound(i, column) = o->estimate.lower_bound;
          }
        ++column;
      }
    }
  }
  return out;
}

}  // namespace tilth::calibration::campaign
