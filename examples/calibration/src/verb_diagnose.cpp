// SPDX-License-Identifier: MIT
// tilth-calibrate diagnose MEASUREMENTS.yaml --out DIR [--simulator dem|analytic] [--suite SUITE.yaml] ...
// tilth-calibrate twin generate --cases N --seed S --out DIR [--simulator ...]
// tilth-calibrate twin diagnose DIR [--ablation]
// tilth-calibrate twin score DIR
//
// The sim-to-real gap diagnosis (stats/diagnosis.hpp) on physical measurements, and its proof
// on twins with a hidden truth (stats/twin.hpp). With --simulator dem (the default) every
// simulation goes through the campaign runner and its store (DIR/runs.sqlite, or the twin
// suite's), so runs are parallel (--jobs), reused by scene hash and seed, and resumed after a
// crash; --simulator analytic is the fast stand-in the method's tests use.

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include "cli.hpp"
#include "dem_simulator.hpp"
#include "runner.hpp"
#include "store.hpp"
#include "tilth/experiments/observable_file.hpp"
#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/diagnosis.hpp"
#include "tilth_calibrate/document.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/json.hpp"
#include "tilth_calibrate/plots.hpp"
#include "tilth_calibrate/standin_simulator.hpp"
#include "tilth_calibrate/twin.hpp"
#include "verbs.hpp"

namespace tilth::calibration::verbs {

namespace {

namespace fs = std::filesystem;
namespace dx = tilth::calibration::diagnosis;
namespace ex = tilth::experiments;

// The simulator a command uses, with what it needs kept alive (store, runner, executor).
struct SimulatorSession {
  std::unique_ptr<campaign::RunStore> store;
  std::unique_ptr<campaign::Executor> executor;
  std::unique_ptr<campaign::ProgressDisplay> display;
  std::unique_ptr<campaign::Runner> runner;
  std::unique_ptr<dx::Simulator> simulator;
  campaign::DiagnosisSuite suite;
  std::string kind;
  fs::path suite_file;
};

// The simulator options that do not go together, refused before anything is written.
void check_simulator_options(const std::string& kind, const std::optional<std::string>& suite_file, double seed_noise) {
  if (kind == "analytic") {
    if (suite_file) throw cli::UsageError("--suite applies to --simulator dem");
    return;
  }
  if (kind != "dem") throw cli::UsageError(fmt::format("--simulator must be dem or analytic, not '{}'", kind));
  if (seed_noise != 1.0) throw cli::UsageError("--seed-noise applies to --simulator analytic (a DEM run's noise is its own)");
}

// `seed_noise`: the stand-in's seed-to-seed noise as a multiple of its own (analytic only).
// Makes `store_directory` (the verb's output folder) once the options and a given suite are checked.
SimulatorSession open_simulator(const std::string& kind, const std::optional<std::string>& suite_file, const fs::path& store_directory,
                                int jobs, bool quiet, double seed_noise = 1.0, bool retry_failed = false) {
  check_simulator_options(kind, suite_file, seed_noise);
  SimulatorSession s;
  s.kind = kind;
  if (kind == "analytic") {
    if (retry_failed) throw cli::UsageError("--retry-failed applies to DEM simulations (the analytic stand-in keeps no run store)");
    make_output_folder(store_directory);
    s.simulator = std::make_unique<dx::StandInSimulator>(seed_noise);
    s.suite.runs_per_dimension = 10;
    s.suite.min_runs = 20;
    return s;
  }
  // A suite of the user's is checked before the folder is made: an error leaves none.
  if (suite_file) s.suite = campaign::load_diagnosis_suite(*suite_file);
  make_output_folder(store_directory);
  s.suite_file = suite_file ? fs::path(*suite_file) : campaign::write_embedded_suite(store_directory / "suite");
  if (!suite_file) s.suite = campaign::load_diagnosis_suite(s.suite_file);
  s.store = std::make_unique<campaign::RunStore>(store_directory / "runs.sqlite", campaign::program_build());
  const int interrupted = s.store->requeue_interrupted();
  // A run stored as failed is otherwise final: its point counts as unmeasured in every later
  // diagnosis (a failure from outside the run, a full disk say, is worth another try).
  const int retried = retry_failed ? s.store->requeue_failed() : 0;
  s.display = std::make_unique<campaign::ProgressDisplay>(quiet);
  if (interrupted > 0) s.display->message(fmt::format("{} run(s) were in flight when the last command stopped; they are redone", interrupted));
  if (retried > 0) s.display->message(fmt::format("{} run(s) stored as failed are simulated again (--retry-failed)", retried));
  s.executor = std::make_unique<campaign::ProcessExecutor>(jobs, store_directory / "scratch");
  s.runner = std::make_unique<campaign::Runner>(*s.store, *s.executor, *s.display);
  s.simulator = std::make_unique<campaign::DemSimulator>(s.suite, *s.runner);
  return s;
}

// What the store saved: runs simulated now and runs reused from it (DEM only).
void print_run_counts(const SimulatorSession& session) {
  if (!session.runner) return;
  fmt::print("runs: {} simulated, {} from the store ({})\n", session.runner->simulated(), session.runner->reused(),
             session.store->file().string());
  if (const auto* dem = dynamic_cast<const campaign::DemSimulator*>(session.simulator.get()); dem && !dem->failures().empty()) {
    fmt::print("{} run(s) failed and count as unmeasured:\n", dem->failures().size());
    for (const auto& f : dem->failures()) fmt::print("  {}\n", f);
  }
}

// --candidates: effects of `catalog`, each once; checked before anything is simulated.
std::vector<std::string> effect_list(const std::string& list, const std::vector<dx::Effect>& catalog) {
  std::vector<std::string> names = cli::split_list(list);
  std::set<std::string> named;
  std::string known;
  for (const auto& effect : catalog) known += (known.empty() ? "" : ", ") + effect.name;
  for (const auto& name : names) {
    if (!named.insert(name).second) throw cli::UsageError(fmt::format("--candidates: '{}' is listed twice", name));
    if (std::none_of(catalog.begin(), catalog.end(), [&](const dx::Effect& e) { return e.name == name; }))
      throw cli::UsageError(fmt::format("--candidates: '{}' is not in this simulator's catalog ({})", name, known));
  }
  return names;
}

dx::DiagnosisOptions diagnosis_options(const cli::Arguments& args, const SimulatorSession& session) {
  dx::DiagnosisOptions o;
  o.seed = args.seed("seed", 1);
  o.runs_per_dimension = args.integer("runs-per-dimension", session.suite.runs_per_dimension, 1, 1000);
  o.min_runs = args.integer("min-runs", session.suite.min_runs, 3, 100000);
  o.bootstrap = args.integer("bootstrap", 200, 0, 100000);
  if (const auto list = args.value("candidates")) o.candidates = effect_list(*list, session.simulator->effects());
  if (!args.flag("quiet")) o.progress = [](const std::string& line) { fmt::print(stderr, "diagnose: {}\n", line); };
  return o;
}

// The options of every verb that simulates (diagnose, twin generate, twin diagnose).
std::vector<cli::OptionSpec> simulator_options() {
  return {{"simulator", true, "dem (the DEM experiments, default) or analytic (the fast stand-in)"},
          {"suite", true, "DEM diagnosis suite (YAML; default: the embedded small suite)"},
          {"jobs", true, "simulations at once (default: the number of cores)"},
          {"retry-failed", false, "simulate again the runs the store holds as failed (otherwise they count as unmeasured)"},
          {"seed-noise", true, "analytic only: the stand-in's seed-to-seed noise as a multiple of its own (default 1)"},
          {"quiet", false, "no progress lines"}};
}

// The options of the verbs that diagnose (diagnose, twin diagnose).
std::vector<cli::OptionSpec> diagnosis_option_specs() {
  auto spec = simulator_options();
  spec.insert(spec.end(), {{"seed", true, "seed of the designs and fits (default 1)"},
                           {"runs-per-dimension", true, "emulator design runs per model parameter (default: the suite's)"},
                           {"min-runs", true, "fewest design runs per model (default: the suite's)"},
                           {"bootstrap", true, "bootstrap replicates of the measurement noise (default 200)"},
                           {"candidates", true, "comma-separated effects to consider (default: the whole catalog)"}});
  return spec;
}

// --seed-noise (default 1), refused outside [0, 1e6].
double seed_noise_option(const cli::Arguments& args) {
  const double scale = args.number("seed-noise", 1.0);
  // Far above the stand-in's own noise every effect drowns, and the squares overflow.
  if (!(scale >= 0.0 && scale <= 1e6)) throw cli::UsageError(fmt::format("--seed-noise must be between 0 and 1e6, got {}", scale));
  return scale;
}

int default_jobs() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

// "key=value,..." of a record's conditions, restricted to `keys`.
bool conditions_match(const ex::ObservableRecord& record, const std::string& condition) {
  for (const auto& item : cli::split_list(condition)) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    const auto* v = record.condition(key);
    if (!v) return false;
    if (ex::format_value(*v) != value) {
      // Numbers written differently ("0.10" vs "0.1") are the same condition.
      try {
        if (std::stod(ex::format_value(*v)) != std::stod(value)) return false;
      } catch (const std::exception&) {
        return false;
      }
    }
  }
  return true;
}

// Measurements from an observable file (`observed`, read from `file`, which messages name),
// matched to the simulator's observables: same experiment and observable, and every condition of
// the simulator's group stated alike in the record (conditions the group does not name are fixed
// by the suite's settings).
std::vector<dx::Measurement> match_measurements(const ex::ObservableFile& observed, const fs::path& file,
                                                const std::vector<dx::ObservableId>& ids,
                                                const std::vector<std::pair<std::string, double>>& assumed_sd,
                                                const std::vector<std::string>& only, std::vector<std::string>& notes,
                                                bool sd_of_repeats = true) {
  std::vector<dx::Measurement> measurements;
  int from_repeats = 0;
  std::vector<bool> sd_used(assumed_sd.size(), false);  // an --sd that names no measurement is a typo
  for (const auto& record : observed.records)
    for (const auto& o : record.observables) {
      const std::string at_record = record.line > 0 ? fmt::format("{}:{}", file.string(), record.line) : file.string();
      std::vector<const dx::ObservableId*> matches;
      for (const auto& id : ids)
        if (id.experiment == record.experiment && id.observable == o.name && conditions_match(record, id.condition)) matches.push_back(&id);
      const std::string measured_at = campaign::conditions_text(record);
      if (matches.empty()) {
        std::string simulated;
        for (const auto& id : ids)
          if (id.experiment == record.experiment && id.observable == o.name) simulated += (simulated.empty() ? "" : ", ") + id.label();
        notes.push_back(simulated.empty()
                            ? fmt::format("{}: {} of {} is not an observable of the simulator: not used", at_record, o.name, record.experiment)
                            : fmt::format("{}: {} of {} measured at {} matches none of the simulator's conditions ({}): not used",
                                          at_record, o.name, record.experiment, measured_at.empty() ? "no stated conditions" : measured_at,
                                          simulated));
        continue;
      }
      if (matches.size() > 1)
        throw InputError(fmt::format("{}: {} of {} matches {} observables of the simulator ({}, {}, ...); state its conditions", at_record,
                                     o.name, record.experiment, matches.size(), matches[0]->label(), matches[1]->label()));
      dx::Measurement m{*matches[0], o.estimate.value, o.estimate.sd, std::max(1, o.estimate.n), o.estimate.lower_bound};
      const auto names_this = [&](const std::string& name) { return name == m.id.observable || name == m.id.label(); };
      for (std::size_t a = 0; a < assumed_sd.size(); ++a) sd_used[a] = sd_used[a] || names_this(assumed_sd[a].first);
      if (!only.empty() && std::find(only.begin(), only.end(), m.id.label()) == only.end() &&
          std::find(only.begin(), only.end(), m.id.observable) == only.end())
        continue;
      // Two records of one simulated observable (measured at conditions the simulator does not
      // tell apart) would count one observable twice.
      for (const auto& earlier : measurements)
        if (earlier.id.label() == m.id.label())
          throw InputError(fmt::format("{}: {} is measured by two records (the second at {}); the simulator has one {}: keep one record, "
                                       "or use a suite whose groups tell their conditions apart",
                                       at_record, m.id.label(), measured_at.empty() ? "no stated conditions" : measured_at, m.id.label()));
      // Conditions the simulated group does not set are fixed by the simulator's settings: said,
      // so that a measurement at another condition is not compared silently.
      for (const auto& [key, value] : record.conditions) {
        bool set_by_group = false;
        for (const auto& item : cli::split_list(m.id.condition))
          if (item.substr(0, item.find('=')) == key) set_by_group = true;
        if (!set_by_group)
          notes.push_back(fmt::format("{} was measured at {} = {}, which the simulator's {} does not take as a condition (the suite's "
                                      "settings fix it, or it is no parameter of the experiment): check that they agree",
                                      m.id.label(), key, ex::format_value(value), m.id.label()));
      }
      if (!m.id.unit.empty() && o.unit != m.id.unit)
        throw InputError(fmt::format("{}: {}/{}: the file gives it in '{}', the simulator reports it in '{}': convert the measurement",
                                     at_record, record.experiment, o.name, o.unit, m.id.unit));
      m.id.unit = o.unit;
      const bool file_sd = m.sd > 0.0;
      const std::string* assumed_by = nullptr;  // the --sd that set it: a second one for it is refused
      for (std::size_t a = 0; a < assumed_sd.size(); ++a) {
        const auto& [name, sd] = assumed_sd[a];
        if (!names_this(name)) continue;
        if (assumed_by)
          throw cli::UsageError(fmt::format("--sd {} and --sd {} both give the sd of {}: give one", *assumed_by, name, m.id.label()));
        assumed_by = &name;
        if (file_sd) {
          notes.push_back(fmt::format("{}: the measurement file gives its sd ({} {}): --sd {}={} is not used", m.id.label(), m.sd, o.unit, name, sd));
          continue;
        }
        m.sd = sd;
        notes.push_back(fmt::format("{}: the measurement file gives no sd; sd {} {} is assumed (--sd), not measured", m.id.label(), sd, o.unit));
      }
      if (!(m.sd > 0.0))
        throw InputError(fmt::format("{}: {}/{}: no sd; the diagnosis needs one: give it with --sd {}=VALUE", at_record, record.experiment,
                                     o.name, o.name));
      if (m.repeats > 1 && std::isfinite(o.estimate.sd) && o.estimate.sd > 0.0) {
        // The file's sd is that of the repeats (experiments.md), the reported value their mean;
        // the repeats' scatter holds the test's own, so the seed noise is not added to it (only
        // a floor of it, Measurement::reported_variance).
        m.sd = o.estimate.sd / std::sqrt(static_cast<double>(m.repeats));
        m.sd_from_repeats = sd_of_repeats;
        ++from_repeats;
      }
      measurements.push_back(m);
    }
  for (std::size_t a = 0; a < assumed_sd.size(); ++a)
    if (!sd_used[a])
      throw cli::UsageError(fmt::format("--sd {}: no measurement in {} is of that observable (give a name or a label of a measured one)",
                                        assumed_sd[a].first, file.string()));
  if (from_repeats > 0)
    notes.push_back(sd_of_repeats ? fmt::format("{}: {} measurement(s) give the sd of their n > 1 repeats: that spread holds the test's own "
                                                "scatter, so the simulator's seed noise is not added to their variance, only a floor of it "
                                                "over n (an instrument's sd, with n = 1 or --sd, has it added)",
                                                file.string(), from_repeats)
                                  : fmt::format("{}: {} measurement(s) of n > 1 repeats give an instrument's sd (a twin folder of the "
                                                "seventeenth session or before): the simulator's seed noise / n is added to their variance",
                                                file.string(), from_repeats));
  return measurements;
}

ex::ObservableFile measurement_file(const std::vector<dx::Measurement>& measurements, const std::string& description) {
  ex::ObservableFile file;
  file.source = "physical";
  file.description = description;
  for (const auto& m : measurements) {
    ex::ObservableRecord* record = nullptr;
    for (auto& r : file.records) {
      std::string text;
      for (const auto& [k, v] : r.conditions) text += (text.empty() ? "" : ",") + k + "=" + ex::format_value(v);
      if (r.experiment == m.id.experiment && text == m.id.condition) record = &r;
    }
    if (!record) {
      file.records.emplace_back();
      record = &file.records.back();
      record->experiment = m.id.experiment;
      for (const auto& item : cli::split_list(m.id.condition)) {
        if (item.empty()) continue;
        const auto eq = item.find('=');
        const std::string value = item.substr(eq + 1);
        try {
          std::size_t used = 0;
          const double x = std::stod(value, &used);
          if (used == value.size()) {
            record->conditions.emplace_back(item.substr(0, eq), ex::Value(x));
            continue;
          }
        } catch (const std::exception&) {
        }
        record->conditions.emplace_back(item.substr(0, eq), ex::Value(value));
      }
    }
    // The file states the sd of the repeats (match_measurements divides it by sqrt(n) again), so a
    // measurement of several repeats is written only with an sd that came from them.
    if (m.repeats > 1 && !m.sd_from_repeats)
      throw InputError(fmt::format("{}: the mean of {} repeats with an instrument's sd cannot be written as an observable file's sd of the repeats",
                                   m.id.label(), m.repeats));
    const double repeat_sd = m.repeats > 1 ? m.sd * std::sqrt(static_cast<double>(m.repeats)) : m.sd;
    record->observables.push_back({m.id.observable, {m.value, repeat_sd, m.repeats, m.lower_bound}, m.id.unit.empty() ? "1" : m.id.unit});
  }
  return file;
}

std::string case_name(int index) { return fmt::format("case-{:03d}", index); }

// A figure for the score's tables and JSON: "-" and null where it was not computed (NaN).
std::string percent_or_dash(double share) { return std::isfinite(share) ? fmt::format("{:.0f} %", 100 * share) : std::string("-"); }
std::string number_or_dash(double x) { return std::isfinite(x) ? fmt::format("{:.2f}", x) : std::string("-"); }
json::Value finite_or_null(double x) { return std::isfinite(x) ? json::Value(x) : json::Value(); }

json::Value answer_json(const dx::TwinAnswer& a, const std::vector<dx::Parameter>& parameters) {
  json::Value x = json::Value::object();
  x.set("case", json::Value(case_name(a.index)));
  x.set("seed", json::Value(static_cast<double>(a.seed)));
  x.set("category", json::Value(a.category));
  json::Value effects = json::Value::array();
  for (const auto& e : a.truth.effects) effects.push_back(json::Value(e));
  x.set("effects", effects);
  json::Value p = json::Value::object();
  for (std::size_t j = 0; j < a.parameters.size() && j < parameters.size(); ++j) p.set(parameters[j].name, json::Value(a.parameters[j]));
  x.set("parameters", p);
  x.set("magnitude", json::Value(a.magnitude));
  json::Value accepted = json::Value::array();
  for (const auto& s : a.accepted) accepted.push_back(json::Value(s));
  x.set("accepted", accepted);
  return x;
}

dx::TwinAnswer answer_from_json(const json::Value& x) {
  dx::TwinAnswer a;
  const std::string name = x.at("case").as_string("case");
  a.index = std::stoi(name.substr(5));
  a.seed = static_cast<std::uint64_t>(x.at("seed").as_number("seed"));
  a.category = x.at("category").as_string("category");
  for (const auto& e : x.at("effects").items("effects")) a.truth.effects.push_back(e.as_string("effects"));
  for (const auto& [key, value] : x.at("parameters").members("parameters")) a.parameters.push_back(value.as_number(key));
  a.magnitude = x.at("magnitude").as_number("magnitude");
  for (const auto& s : x.at("accepted").items("accepted")) a.accepted.push_back(s.as_string("accepted"));
  return a;
}

// The twin folder's own record of how it was made, so `twin diagnose` uses the same simulator.
struct TwinSetup {
  std::string simulator;
  std::string suite;  // path, for dem
  double seed_noise = 1.0;  // the stand-in's noise multiple, for analytic
  // Whether the cases' sd of n > 1 repeats is the repeats' own (from the eighteenth session on);
  // an older folder wrote the instrument's sd there.
  bool sd_of_repeats = true;
  int cases = 0;  // case-001 ... case-NNN: the suite's cases (other case folders are not its)
};

// `read` of a file's content, its InputErrors ("missing member 'x'") prefixed with the file.
template <class Read>
auto naming_file(const fs::path& file, Read&& read) {
  try {
    return read();
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.starts_with(file.string())) throw;
    throw InputError(fmt::format("{}: {}", file.string(), what));
  }
}

json::Value read_json(const fs::path& file) { return json::parse(read_text_file(file), file.string()); }

// What a diagnosis.json records of the measurement file it diagnosed: FNV-1a (64 bits) of its
// text, enough to tell another case's or suite's measurements apart (no defence against forgery).
std::string measurements_digest(const fs::path& file) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : read_text_file(file)) h = (h ^ c) * 1099511628211ull;
  return fmt::format("fnv1a64:{:016x}", h);
}

// For a diagnosis.json written before measurements_digest was recorded (every committed
// suite's): whether each measurement it records is in the case's file, of the same experiment,
// observable and value (written with all their digits, so another case's or suite's differ).
bool records_these_measurements(const json::Value& root, const fs::path& measurements_file) {
  const ex::ObservableFile file = ex::read_observable_file(measurements_file);
  for (const auto& m : root.at("measurements").items("measurements")) {
    const std::string label = m.at("observable").as_string("observable");
    const std::string experiment = label.substr(0, label.find_first_of("[/"));
    const std::string name = label.substr(label.rfind('/') + 1);
    const double value = m.at("value").as_number("value");
    bool found = false;
    for (const auto& record : file.records)
      for (const auto& o : record.observables) found = found || (record.experiment == experiment && o.name == name && o.estimate.value == value);
    if (!found) return false;
  }
  return true;
}

// Whether a twin.json's measurement files give the sd of their repeats (the eighteenth session
// on) or, written before, the instrument's sd; without repeats the two are the same.
bool holds_sd_of_repeats(const json::Value& twin) {
  const json::Value* repeats = twin.find("repeats");
  if (!repeats || repeats->as_number("repeats") <= 1) return true;
  const json::Value* flag = twin.find("sd_of_repeats");
  return flag && flag->as_bool("sd_of_repeats");
}

// Why `folder/report/diagnosis.json` is no current diagnosis of the case's measurements, or
// empty when it is one: missing, of other measurements (drawn again since, or copied from
// another case or suite), of another method revision, or (given `settings`) made with other
// options. By content, not by file times: a git checkout gives every file the time it was
// written out, so a committed suite's diagnoses may look older than its measurements.
std::string stale_because(const fs::path& folder, const fs::path& report, const json::Value* settings) {
  const fs::path file = folder / report / "diagnosis.json";
  if (!fs::exists(file)) return "not diagnosed";
  try {
    const json::Value root = read_json(file);
    const json::Value* revision = root.find("method_revision");
    if (!revision || revision->kind() != json::Value::Kind::number || revision->as_number("method_revision") != dx::method_revision)
      return fmt::format("not of method revision {}", dx::method_revision);
    // The record says whose measurements it diagnosed.
    const fs::path measured = folder / "measurements.yaml";
    const json::Value* digest = root.find("measurements_digest");
    if (digest ? digest->kind() != json::Value::Kind::string || digest->as_string("measurements_digest") != measurements_digest(measured)
               : !records_these_measurements(root, measured))
      return "a diagnosis of other measurements than the case's (copied from another case or suite?)";
    const json::Value* then = root.find("settings");
    if (settings && !(then && *then == *settings)) return "made with other options";
  } catch (const std::exception& e) {
    return fmt::format("unreadable ({})", e.what());
  }
  return "";
}

// A diagnosis of other measurements in `out` is about to be replaced: said before the work, so
// that it is not lost unawares (the run store beside it is kept and reused either way).
void warn_if_replacing(const fs::path& out, const fs::path& measurements_file) {
  const fs::path earlier = out / "diagnosis.json";
  if (!fs::is_regular_file(earlier)) return;
  std::string recorded;
  try {
    const json::Value root = read_json(earlier);
    const json::Value* digest = root.find("measurements_digest");
    if (digest && digest->kind() == json::Value::Kind::string) recorded = digest->as_string("measurements_digest");
  } catch (const std::exception&) {
    // unreadable: replaced like any other
  }
  if (recorded == measurements_digest(measurements_file)) return;  // the same measurements diagnosed again
  fmt::print(stderr, "diagnose: warning: {} holds a diagnosis of other measurements than {}; its report is replaced (give another --out to keep it)\n",
             out.string(), measurements_file.string());
}

// The settings a diagnosis.json records for these options (stale_because compares them).
json::Value recorded_settings(const dx::DiagnosisOptions& options, bool confirm) {
  json::Value settings = dx::settings_json(options);
  settings.set("confirm", json::Value(confirm));
  return settings;
}

TwinSetup read_setup(const fs::path& directory) {
  const auto file = directory / "twin.json";
  if (!fs::exists(file)) throw InputError(fmt::format("{}: not a twin folder (no twin.json; make one with twin generate)", directory.string()));
  const json::Value root = read_json(file);
  return naming_file(file, [&] {
    std::string suite = root.find("suite") ? root.at("suite").as_string("suite") : "";
    // A suite inside the twin folder is stored relative to it, so the folder can move (a clone).
    if (!suite.empty() && fs::path(suite).is_relative()) suite = (directory / suite).string();
    const double seed_noise = root.find("seed_noise") ? root.at("seed_noise").as_number("seed_noise") : 1.0;
    const double cases = root.at("cases").as_number("cases");
    if (!(cases >= 1 && cases <= 100000 && cases == std::floor(cases)))
      throw InputError(fmt::format("cases: expected a whole number of cases from 1 to 100000, got {}", cases));
    return TwinSetup{root.at("simulator").as_string("simulator"), suite, seed_noise, holds_sd_of_repeats(root), static_cast<int>(cases)};
  });
}

// The suite's case folders, case-001 to its last, each required; another case-* folder (left by
// an earlier draw of more cases) is named and left alone.
std::vector<fs::path> suite_case_folders(const fs::path& directory, const TwinSetup& setup, std::string_view verb) {
  std::vector<fs::path> folders;
  for (int k = 1; k <= setup.cases; ++k) {
    const fs::path folder = directory / case_name(k);
    if (!fs::is_directory(folder))
      throw InputError(fmt::format("{}: missing: twin.json holds {} cases (draw them again with twin generate)", folder.string(), setup.cases));
    folders.push_back(folder);
  }
  for (const auto& entry : fs::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && name.starts_with("case-") && std::find(folders.begin(), folders.end(), entry.path()) == folders.end())
      fmt::print(stderr, "{}: warning: {} is not one of the suite's {} cases (twin.json): left out\n", verb, entry.path().string(), setup.cases);
  }
  return folders;
}

int twin_generate(std::span<const std::string> raw) {
  auto spec = simulator_options();
  spec.push_back({"seed", true, "seed of the draw: truths, noise, repeats (default 1)"});
  spec.push_back({"candidates", true, "comma-separated effects the hidden truths may use (default: the whole catalog)"});
  spec.push_back({"cases", true, "twin cases to draw (default 20)"});
  spec.push_back({"out", true, "twin folder to write (required)"});
  spec.push_back({"noise", true, "measurement sd as a fraction of each observable's spread over the box (default 0.08)"});
  spec.push_back({"noise-runs", true, "baseline runs that measure that spread (default 16)"});
  spec.push_back({"repeats", true, "repeats of each truth averaged into a measurement, as a laboratory repeats a test (default 1)"});
  const cli::Arguments args("twin generate", raw, spec);
  if (args.help_requested()) {
    fmt::print("usage: tilth-calibrate twin generate --cases N --seed S --out DIR [--repeats R] [--simulator dem|analytic [--seed-noise X]] [--suite FILE] [--jobs N]\n{}",
               args.option_help());
    return 0;
  }
  const fs::path out = args.required("out");
  dx::TwinOptions options;
  options.cases = args.integer("cases", 20, 1, 100000);
  options.seed = args.seed("seed", 1);
  options.noise_fraction = args.number("noise", 0.08);
  // Without noise a measurement has no sd, and the diagnosis none to weigh it by.
  if (!(options.noise_fraction > 0.0)) throw cli::UsageError("twin generate: --noise must be > 0 (a fraction of each observable's spread)");
  options.noise_reference_runs = args.integer("noise-runs", 16, 2, 100000);
  options.repeats = args.integer("repeats", 1, 1, 1000);
  const std::string simulator_kind = args.value("simulator").value_or("dem");
  // A folder that holds another draw keeps its cases and diagnoses, which a later score would
  // read against the new answers: refused (the same draw again, e.g. after a kill, goes on,
  // with the suite the folder holds, not this build's embedded one).
  std::optional<std::string> suite_file = args.value("suite");
  if (fs::exists(out / "twin.json")) {
    const json::Value earlier = read_json(out / "twin.json");
    // A key an older twin.json lacks had its default then (repeats came later).
    const auto same = [&](const char* key, double value, double if_absent) {
      const json::Value* x = earlier.find(key);
      if (!x) return value == if_absent;
      return x->kind() == json::Value::Kind::number && x->as_number(key) == value;
    };
    // The suite as twin.json names it (inside the folder: relative to it); without --suite the
    // embedded one, whose copy lies at the same place in every folder.
    const json::Value* earlier_suite = earlier.find("suite");
    const std::string suite_then = earlier_suite ? fs::weakly_canonical(out / earlier_suite->as_string("suite")).string() : "";
    const std::optional<std::string> suite_now = args.value("suite");
    const bool same_suite = simulator_kind != "dem" || !suite_now || (!suite_then.empty() && fs::weakly_canonical(*suite_now).string() == suite_then);
    std::string differs;
    const auto check = [&](bool agrees, const char* key) {
      if (!agrees) differs += (differs.empty() ? "" : ", ") + std::string(key);
    };
    check(earlier.at("simulator").as_string("simulator") == simulator_kind, "simulator");
    check(same_suite, "suite");
    check(same("cases", options.cases, 20), "cases");
    check(same("seed", static_cast<double>(options.seed), 1), "seed");
    check(same("noise_fraction", options.noise_fraction, 0.08), "noise");
    check(same("noise_runs", options.noise_reference_runs, 16), "noise-runs");
    check(same("repeats", options.repeats, 1), "repeats");
    // The effects the truths may use: none recorded is the whole catalog.
    std::vector<std::string> effects_then;
    if (const json::Value* e = earlier.find("effects"))
      for (const auto& item : e->items("effects")) effects_then.push_back(item.as_string("effects"));
    check(effects_then == (args.value("candidates") ? cli::split_list(*args.value("candidates")) : std::vector<std::string>{}), "candidates");
    // With repeats, an older folder's files hold the instrument's sd, a new one's the repeats' own.
    check(options.repeats <= 1 || holds_sd_of_repeats(earlier), "sd_of_repeats");
    check(simulator_kind != "analytic" || same("seed_noise", seed_noise_option(args), 1.0), "seed-noise");
    if (!differs.empty())
      throw InputError(fmt::format("{}: this folder holds another twin suite (its twin.json differs in: {}); generate into a new folder "
                                   "(copy runs.sqlite there to reuse its simulations)",
                                   out.string(), differs));
    if (!suite_file && !suite_then.empty()) suite_file = suite_then;
  }
  // Every argument checked before the folder is made: a refused command leaves none behind.
  const double seed_noise = seed_noise_option(args);
  check_simulator_options(simulator_kind, suite_file, seed_noise);
  const int jobs = args.integer("jobs", default_jobs(), 1, 4096);
  // Both simulators' catalog (StandInSimulator::effects, DemSimulator::effects).
  if (const auto list = args.value("candidates")) options.effects = effect_list(*list, dx::effect_catalog());
  SimulatorSession session = open_simulator(simulator_kind, suite_file, out, jobs, args.flag("quiet"), seed_noise, args.flag("retry-failed"));
  // DEM truths go to a run store of their own under sealed/, beside the answers: the folder's
  // runs.sqlite, which twin diagnose opens, then holds design runs only.
  std::optional<SimulatorSession> truths;
  if (session.runner)
    truths.emplace(open_simulator(simulator_kind, session.suite_file.string(), out / "sealed", jobs, args.flag("quiet"), seed_noise,
                                  args.flag("retry-failed")));
  const auto cases = dx::generate_twins(*session.simulator, options, truths ? truths->simulator.get() : nullptr);
  const auto sd = dx::twin_measurement_sd(*session.simulator, options);
  json::Value answers = json::Value::array();
  for (const auto& c : cases) {
    const auto parameters = dx::model_parameters(*session.simulator, c.answer.truth);
    answers.push_back(answer_json(c.answer, parameters));
    const fs::path folder = out / case_name(c.answer.index);
    fs::create_directories(folder);
    const ex::ObservableFile file = measurement_file(c.measurements, fmt::format("twin {} of seed {}: measurements with noise (sd = {} x the spread over the box){}",
                                                                             case_name(c.answer.index), options.seed, options.noise_fraction,
                                                                             options.repeats > 1 ? fmt::format(", each the mean of {} repeats", options.repeats) : ""));
    // The same draw again (after a kill) leaves an unchanged file alone: its diagnosis, newer
    // than it, stays current.
    const fs::path measurements_path = folder / "measurements.yaml";
    const std::string text = ex::format_observable_file(file);
    if (!fs::exists(measurements_path) || read_text_file(measurements_path) != text) write_text_file(measurements_path, text);
  }
  fs::create_directories(out / "sealed");
  json::write_file(out / "sealed" / "answers.json", answers);
  json::Value setup = json::Value::object();
  setup.set("simulator", json::Value(session.kind));
  if (!session.suite_file.empty()) {
    // Relative to the twin folder when it lies inside it (the embedded suite's copy), so the
    // folder, its store and its suite move together; absolute otherwise.
    const fs::path suite = fs::absolute(session.suite_file).lexically_normal();
    const fs::path inside = suite.lexically_relative(fs::absolute(out).lexically_normal());
    const bool within = !inside.empty() && *inside.begin() != "..";
    setup.set("suite", json::Value((within ? inside : suite).generic_string()));
  }
  setup.set("cases", json::Value(options.cases));
  setup.set("seed", json::Value(static_cast<double>(options.seed)));
  setup.set("noise_fraction", json::Value(options.noise_fraction));
  setup.set("repeats", json::Value(options.repeats));
  setup.set("noise_runs", json::Value(options.noise_reference_runs));
  setup.set("sd_of_repeats", json::Value(true));
  if (!options.effects.empty()) {
    json::Value effects = json::Value::array();
    for (const auto& e : options.effects) effects.push_back(json::Value(e));
    setup.set("effects", effects);
  }
  json::Value noise = json::Value::object();
  const auto ids = session.simulator->observables();
  for (std::size_t k = 0; k < ids.size(); ++k) noise.set(ids[k].label(), json::Value(sd[k]));
  setup.set("measurement_sd", noise);
  if (const auto* stand_in = dynamic_cast<const dx::StandInSimulator*>(session.simulator.get())) {
    // Known exactly for the stand-in (a DEM run's is measured from replicates): with the
    // spread over the box (measurement_sd / noise_fraction) it says how noisy its runs are.
    setup.set("seed_noise", json::Value(seed_noise));
    json::Value run_noise = json::Value::object();
    const auto run_sd = stand_in->seed_noise_sd();
    for (std::size_t k = 0; k < ids.size(); ++k) run_noise.set(ids[k].label(), json::Value(run_sd[k]));
    setup.set("seed_noise_sd", run_noise);
  }
  json::write_file(out / "twin.json", setup);
  fmt::print("wrote {} twin cases under {} (answers sealed in {})\n", cases.size(), out.string(), (out / "sealed" / "answers.json").string());
  print_run_counts(session);
  if (truths) print_run_counts(*truths);
  return 0;
}

// `measured`: the measurement file, whose digest the diagnosis.json records.
dx::Diagnosis run_diagnosis(dx::EmulatorSet& emulators, const std::vector<dx::Measurement>& measurements, const dx::DiagnosisOptions& options,
                            bool confirm, const fs::path& out, std::uint64_t seed, const std::vector<std::string>& input_notes,
                            const fs::path& measured) {
  dx::Diagnosis d = dx::diagnose(emulators, measurements, options);
  d.input_notes = input_notes;
  d.measurements_digest = measurements_digest(measured);
  d.settings.set("confirm", json::Value(confirm));
  if (confirm) dx::confirm(emulators, d, seed + 424242);
  if (!dx::confirmation_agrees(d))
    fmt::print("warning: not confirmed: a real run at the {}'s optimum gives G = {:.3g}, the emulators {:.3g} (report.md says more)\n",
               d.chosen.model.name(), d.confirmed.gap_after, d.chosen.gap);
  dx::write_report(d, out, default_gnuplot());
  return d;
}

int twin_diagnose(std::span<const std::string> raw) {
  // The simulator, its suite and seed noise are twin generate's (twin.json): not options here.
  auto spec = diagnosis_option_specs();
  std::erase_if(spec, [](const cli::OptionSpec& o) { return o.name == "simulator" || o.name == "suite" || o.name == "seed-noise"; });
  spec.push_back({"ablation", false, "also diagnose each case from its repose-angle measurements alone"});
  spec.push_back({"no-confirm", false, "skip the confirmatory simulations"});
  spec.push_back({"resume", false, "keep the cases already diagnosed (their diagnosis.json written after measurements.yaml)"});
  const cli::Arguments args("twin diagnose", raw, spec, {1, "one twin folder"});
  if (args.help_requested()) {
    fmt::print("usage: tilth-calibrate twin diagnose DIR [--ablation] [--resume] [--jobs N]\n"
               "(the simulator, suite and seed noise are the ones twin generate used, from DIR/twin.json)\n{}",
               args.option_help());
    return 0;
  }
  if (args.positional().size() != 1) throw cli::UsageError("twin diagnose: give the twin folder");
  const fs::path directory = args.positional()[0];
  const TwinSetup setup = read_setup(directory);
  SimulatorSession session = open_simulator(setup.simulator, setup.suite.empty() ? std::nullopt : std::optional<std::string>(setup.suite), directory,
                                            args.integer("jobs", default_jobs(), 1, 4096), args.flag("quiet"), setup.seed_noise,
                                            args.flag("retry-failed"));
  const dx::DiagnosisOptions options = diagnosis_options(args, session);
  dx::EmulatorSet emulators(*session.simulator, options);
  const auto ids = session.simulator->observables();
  const std::vector<fs::path> folders = suite_case_folders(directory, setup, "twin diagnose");
  // Every case's measurements read before any is diagnosed: a bad file stops the suite at once,
  // not after hours of the cases before it.
  std::vector<std::vector<dx::Measurement>> case_measurements;
  std::vector<std::vector<std::string>> case_notes(folders.size());
  for (std::size_t k = 0; k < folders.size(); ++k) {
    const fs::path file = folders[k] / "measurements.yaml";
    case_measurements.push_back(match_measurements(ex::read_observable_file(file), file, ids, {}, {}, case_notes[k], setup.sd_of_repeats));
    for (const auto& m : case_measurements.back()) naming_file(file, [&] { dx::require_usable(m); });
  }
  dx::DiagnosisOptions ablation = options;
  ablation.bootstrap = 0;
  // A report is written whole at its case's end, so a diagnosis.json newer than the case's
  // measurements is a finished diagnosis of them; one of another method revision or other
  // options (or none, or unreadable) is redone, so a suite's cases are all diagnosed alike.
  const json::Value settings = recorded_settings(options, !args.flag("no-confirm")), ablation_settings = recorded_settings(ablation, false);
  for (std::size_t k = 0; k < folders.size(); ++k) {
    const fs::path& folder = folders[k];
    // An ablation not current, not redone without --ablation, would be scored beside this
    // diagnosis.
    const std::string ablation_stale = stale_because(folder, "ablation", &ablation_settings);
    if (!args.flag("ablation") && fs::exists(folder / "ablation") && !ablation_stale.empty()) {
      fs::remove_all(folder / "ablation");
      fmt::print("{}: its ablation was {}: removed (diagnose with --ablation to redo it)\n", folder.filename().string(), ablation_stale);
    }
    if (args.flag("resume") && stale_because(folder, "diagnosis", &settings).empty() && (!args.flag("ablation") || ablation_stale.empty())) {
      fmt::print("{}: diagnosed before (kept)\n", folder.filename().string());
      continue;
    }
    std::vector<std::string>& notes = case_notes[k];
    const auto& measurements = case_measurements[k];
    const auto t0 = std::chrono::steady_clock::now();
    const auto d = run_diagnosis(emulators, measurements, options, !args.flag("no-confirm"), folder / "diagnosis", options.seed, notes,
                                 folder / "measurements.yaml");
    fmt::print("{}: {} ({:.1f} s)\n", folder.filename().string(), dx::verdict_label(d.verdict),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (args.flag("ablation")) {
      std::vector<dx::Measurement> repose;
      for (const auto& m : measurements)
        if (m.id.observable == "repose_angle") repose.push_back(m);
      if (repose.empty()) throw InputError(fmt::format("{}: no repose_angle measurement for the ablation", folder.string()));
      const auto a = run_diagnosis(emulators, repose, ablation, false, folder / "ablation", options.seed, notes, folder / "measurements.yaml");
      fmt::print("{}: repose angle alone: {}\n", folder.filename().string(), dx::verdict_label(a.verdict));
    }
  }
  print_run_counts(session);
  return 0;
}

int twin_score(std::span<const std::string> raw) {
  const cli::Arguments args("twin score", raw, {{"out", true, "where the score goes (default DIR/score)"}}, {1, "one twin folder"});
  if (args.help_requested()) {
    fmt::print("usage: tilth-calibrate twin score DIR [--out DIR]\n{}", args.option_help());
    return 0;
  }
  if (args.positional().size() != 1) throw cli::UsageError("twin score: give the twin folder");
  const fs::path directory = args.positional()[0];
  const TwinSetup setup = read_setup(directory);  // "not a twin folder", as twin diagnose says, rather than a missing answers.json
  const fs::path out = args.value("out").value_or((directory / "score").string());
  const fs::path answers_file = directory / "sealed" / "answers.json";
  const json::Value answers_json = read_json(answers_file);
  const std::vector<dx::TwinAnswer> answers = naming_file(answers_file, [&] {
    std::vector<dx::TwinAnswer> all;
    for (const auto& item : answers_json.items("answers")) all.push_back(answer_from_json(item));
    return all;
  });
  // One answer for each of the suite's cases, in order: a figure over fewer would pass for the suite's.
  (void)suite_case_folders(directory, setup, "twin score");
  for (std::size_t k = 0; k < answers.size() || k < static_cast<std::size_t>(setup.cases); ++k)
    if (k >= answers.size() || k >= static_cast<std::size_t>(setup.cases) || answers[k].index != static_cast<int>(k) + 1)
      throw InputError(fmt::format("{}: holds {} answers for the suite's {} cases (twin.json), or not in case order: the answers are not this "
                                   "suite's (draw it again with twin generate)",
                                   answers_file.string(), answers.size(), setup.cases));
  std::vector<dx::TwinOutcome> outcomes;
  std::vector<std::vector<std::string>> rows;
  // Figures over cases diagnosed differently (another revision, other options, or before their
  // measurements were drawn again) would describe no one method: refused.
  std::optional<std::pair<std::string, json::Value>> first_settings;
  for (const dx::TwinAnswer& answer : answers) {
    const fs::path folder = directory / case_name(answer.index);
    const fs::path file = folder / "diagnosis" / "diagnosis.json";
    for (const char* report : {"diagnosis", "ablation"}) {
      if (std::string(report) == "ablation" && !fs::exists(folder / report)) continue;
      if (const std::string stale = stale_because(folder, report, nullptr); !stale.empty())
        throw InputError(fmt::format("{}: {} (run: tilth-calibrate twin diagnose {} --resume)", (folder / report / "diagnosis.json").string(), stale,
                                     directory.string()));
    }
    const json::Value diagnosis_json = read_json(file);
    const json::Value* settings = diagnosis_json.find("settings");
    const json::Value these = settings ? *settings : json::Value();
    if (!first_settings) first_settings.emplace(case_name(answer.index), these);
    else if (!(first_settings->second == these))
      throw InputError(fmt::format("{}: diagnosed with other options than {} (run twin diagnose {} --resume with one set of options)", file.string(),
                                   first_settings->first, directory.string()));
    // The scorer needs the verdict, the gap and the fitted parameters: rebuilt from the JSON.
    const dx::Diagnosis d = naming_file(file, [&] {
      dx::Diagnosis read;
      read.verdict = dx::verdict_from_json(diagnosis_json);
      const json::Value& gap = diagnosis_json.at("gap");
      const auto number = [](const json::Value& v, const char* key) {
        const json::Value* x = v.find(key);
        return x && x->kind() == json::Value::Kind::number ? x->as_number(key) : dx::not_a_number;
      };
      read.gap.held_out_before = number(gap, "held_out_before");
      read.gap.held_out_after = number(gap, "held_out_after");
      read.gap.shrinkage = number(gap, "shrinkage");
      for (const auto& [key, value] : diagnosis_json.at("baseline").at("parameters").members("baseline.parameters"))
        read.baseline.parameters.push_back(value.as_number(key));
      for (const auto& [key, value] : diagnosis_json.at("chosen").at("parameters").members("chosen.parameters"))
        read.chosen.parameters.push_back(value.as_number(key));
      return read;
    });
    std::optional<dx::Diagnosis> ablation;
    if (const fs::path ablation_file = folder / "ablation" / "diagnosis.json"; fs::exists(ablation_file)) {
      const json::Value ablation_json = read_json(ablation_file);
      ablation.emplace();
      ablation->verdict = naming_file(ablation_file, [&] { return dx::verdict_from_json(ablation_json); });
    }
    outcomes.push_back(dx::score_case(answer, d, ablation ? &*ablation : nullptr));
    const auto& o = outcomes.back();
    std::string truth_phi, recovered;
    for (std::size_t j = d.baseline.parameters.size(); j < answer.parameters.size(); ++j) truth_phi += (truth_phi.empty() ? "" : " ") + fmt::format("{:.4g}", answer.parameters[j]);
    for (const double x : o.recovered) recovered += (recovered.empty() ? "" : " ") + fmt::format("{:.4g}", x);
    rows.push_back({case_name(answer.index), dx::truth_label(answer), fmt::format("{:.2f}", answer.magnitude), o.verdict, o.top1 ? "yes" : "no",
                    o.top2 ? "yes" : "no", number_or_dash(o.held_out_before), number_or_dash(o.held_out_after),
                    percent_or_dash(o.shrinkage), truth_phi, recovered,
                    o.ablation_verdict});
  }
  const dx::TwinSummary s = dx::summarise(outcomes);
  // The ablation's figure over the cases that have one, said when that is not all of them.
  const std::string ablation_figure =
      s.ablation_top1 < 0 ? std::string("not run")
                          : fmt::format("{:.0f} %{}", 100 * s.ablation_top1,
                                        s.ablation_cases < s.cases ? fmt::format(" (of the {} of {} cases with an ablation)", s.ablation_cases, s.cases) : "");
  if (s.ablation_top1 >= 0 && s.ablation_cases < s.cases)
    fmt::print(stderr, "twin score: warning: {} of {} cases have no ablation (run twin diagnose {} --ablation --resume); its figure is over the {}\n",
               s.cases - s.ablation_cases, s.cases, directory.string(), s.ablation_cases);
  make_output_folder(out);
  write_csv(out / "cases.csv", {"case", "truth", "magnitude", "verdict", "top1", "top2", "held_out_before", "held_out_after", "shrinkage",
                                 "truth_phi", "recovered_phi", "ablation_verdict"},
            rows);
  ReportDocument report;
  report.heading(2, "Summary");
  report.table({"figure", "value"},
               {{"cases", std::to_string(s.cases)},
                {"top-1 accuracy", fmt::format("{:.0f} %", 100 * s.top1)},
                {"top-2 accuracy", fmt::format("{:.0f} %", 100 * s.top2)},
                {"false alarms on 'none'", fmt::format("{} of {}", percent_or_dash(s.false_alarm), s.none_cases)},
                {"median held-out gap shrinkage (effect cases)", fmt::format("{} over {}", percent_or_dash(s.median_shrinkage), s.shrinkage_cases)},
                {"effect cases with the gap at least halved", fmt::format("{:.0f} %", 100 * s.share_halved)},
                {fmt::format("effect cases the experiments show (held-out G before >= {:g})", dx::visible_gap),
                 fmt::format("{} of {}", s.visible_cases, s.effect_cases)},
                {"top-1 over those", s.visible_cases ? fmt::format("{:.0f} %", 100 * s.visible_top1) : "-"},
                {"median held-out gap shrinkage over those", percent_or_dash(s.visible_median_shrinkage)},
                {"top-1 with repose angle alone (ablation)", ablation_figure}});
  report.heading(2, "Confusion matrix (rows: truth, columns: verdict)");
  std::vector<std::string> header{"truth \\ verdict"};
  header.insert(header.end(), s.verdict_labels.begin(), s.verdict_labels.end());
  std::vector<std::vector<std::string>> confusion;
  std::string heat = "truth verdict count\n";
  for (std::size_t t = 0; t < s.truth_labels.size(); ++t) {
    std::vector<std::string> row{s.truth_labels[t]};
    for (std::size_t v = 0; v < s.verdict_labels.size(); ++v) {
      row.push_back(std::to_string(s.confusion[t][v]));
      heat += fmt::format("{} {} {}\n", t, v, s.confusion[t][v]);
    }
    confusion.push_back(row);
  }
  report.table(header, confusion);
  report.heading(2, "Detection power by effect magnitude");
  std::vector<std::vector<std::string>> power;
  for (const auto& [bin, counts] : s.power) power.push_back({bin, fmt::format("{} of {}", counts.first, counts.second)});
  report.table({"magnitude (share of the range from off)", "named at top 1"}, power);
  power.clear();
  for (const auto& [bin, counts] : s.power_by_gap) power.push_back({bin, fmt::format("{} of {}", counts.first, counts.second)});
  report.table({"held-out G before (the gap the effect leaves the baseline)", "named at top 1"}, power);
  report.paragraph(fmt::format("An effect whose calibrated baseline still fits the held-out experiments within their noise (G before "
                               "below {:g}) is one these experiments barely show: it has little gap to shrink, and \"no effect "
                               "needed\" is then what the data support.",
                               dx::visible_gap));
  report.heading(2, "Cases");
  report.table({"case", "truth", "magnitude", "verdict", "top 1", "top 2", "held-out G before", "after", "shrinkage", "true phi", "recovered phi",
                "repose angle alone"},
               rows);
  // The confusion matrix as a picture.
  write_text_file(out / "confusion.dat", heat);
  std::string xtics, ytics;
  for (std::size_t v = 0; v < s.verdict_labels.size(); ++v) xtics += fmt::format("{}\"{}\" {}", v ? ", " : "", s.verdict_labels[v], v);
  for (std::size_t t = 0; t < s.truth_labels.size(); ++t) ytics += fmt::format("{}\"{}\" {}", t ? ", " : "", s.truth_labels[t], t);
  write_text_file(out / "confusion.gp", fmt::format(R"gp(set terminal svg size 900,600 noenhanced font "sans,11"
set output "confusion.svg"
set title "Twin suite: truth against verdict"
set xtics ({}) rotate by -35 left
set ytics ({})
set xrange [-0.5:{}]
set yrange [-0.5:{}] reverse
set palette defined (0 "white", 1 "#2471a3")
set cblabel "cases"
plot "confusion.dat" using 2:1:3 with image notitle, "" using 2:1:(stringcolumn(3) eq "0" ? "" : stringcolumn(3)) with labels notitle
)gp",
                                                    xtics, ytics, s.verdict_labels.size() - 0.5, s.truth_labels.size() - 0.5));
  std::string message;
  if (run_gnuplot(default_gnuplot(), out / "confusion.gp", out, message)) report.figure("confusion.svg", "Confusion matrix");
  report.write(out, "Twin suite score");
  json::Value summary = json::Value::object();
  summary.set("cases", json::Value(s.cases));
  summary.set("top1", json::Value(s.top1));
  summary.set("top2", json::Value(s.top2));
  summary.set("false_alarm", finite_or_null(s.false_alarm));
  summary.set("none_cases", json::Value(s.none_cases));
  summary.set("effect_cases", json::Value(s.effect_cases));
  summary.set("median_shrinkage", finite_or_null(s.median_shrinkage));
  summary.set("share_halved", json::Value(s.share_halved));
  summary.set("visible_gap", json::Value(dx::visible_gap));
  summary.set("visible_cases", json::Value(s.visible_cases));
  summary.set("visible_top1", s.visible_cases ? json::Value(s.visible_top1) : json::Value());
  summary.set("visible_median_shrinkage", finite_or_null(s.visible_median_shrinkage));
  summary.set("ablation_top1", s.ablation_top1 < 0 ? json::Value() : json::Value(s.ablation_top1));
  summary.set("ablation_cases", json::Value(s.ablation_cases));
  json::write_file(out / "summary.json", summary);
  fmt::print("{} cases: top-1 {:.0f} %, top-2 {:.0f} %, false alarms {} of {} none, median held-out shrinkage {}{}\nreport: {}\n", s.cases,
             100 * s.top1, 100 * s.top2, percent_or_dash(s.false_alarm), s.none_cases, percent_or_dash(s.median_shrinkage),
             s.ablation_top1 < 0 ? "" : ", repose angle alone top-1 " + ablation_figure, (out / "report.md").string());
  return 0;
}

}  // namespace

int diagnose(Arguments raw) {
  auto spec = diagnosis_option_specs();
  spec.push_back({"out", true, "output folder: report.md/html, diagnosis.json, figures, the run store (required)"});
  spec.push_back({"only", true, "comma-separated observables (names or labels) to use; default all measured"});
  spec.push_back({"no-confirm", false, "skip the confirmatory simulations at the optima"});
  spec.push_back({"sd", true, "OBSERVABLE=VALUE: the sd to assume where the file gives none (name or label)", true});
  const cli::Arguments args("diagnose", raw, spec, {1, "one measurement file"});
  if (args.help_requested()) {
    fmt::print("usage: tilth-calibrate diagnose MEASUREMENTS.yaml --out DIR [--simulator dem|analytic] [--suite FILE] [--sd OBSERVABLE=VALUE]...\n{}",
               args.option_help());
    return 0;
  }
  if (args.positional().size() != 1) throw cli::UsageError("diagnose: give one measurement file (observable-file format)");
  std::vector<std::pair<std::string, double>> assumed_sd;
  for (const auto& kv : args.all_values("sd")) {
    // The last '=': a label holds its conditions' (repose-funnel[particles=1500]/repose_angle).
    const auto eq = kv.rfind('=');
    if (eq == std::string::npos) throw cli::UsageError(fmt::format("diagnose: --sd '{}' is not OBSERVABLE=VALUE", kv));
    const auto value = parse_number(kv.substr(eq + 1));
    if (!value || !(*value > 0.0) || !std::isfinite(*value))
      throw cli::UsageError(fmt::format("diagnose: --sd '{}': give one sd > 0 (a finite number, in the observable's unit)", kv));
    const std::string name = kv.substr(0, eq);
    if (std::any_of(assumed_sd.begin(), assumed_sd.end(), [&](const auto& given) { return given.first == name; }))
      throw cli::UsageError(fmt::format("diagnose: --sd {} is given twice", name));
    assumed_sd.emplace_back(name, *value);
  }
  const fs::path out = args.required("out");
  const fs::path measurements_file = args.positional()[0];
  const ex::ObservableFile observed = ex::read_observable_file(measurements_file);  // a malformed file is refused before --out is made
  warn_if_replacing(out, measurements_file);
  SimulatorSession session = open_simulator(args.value("simulator").value_or("dem"), args.value("suite"), out, args.integer("jobs", default_jobs(), 1, 4096),
                                            args.flag("quiet"), seed_noise_option(args), args.flag("retry-failed"));
  std::vector<std::string> notes;
  const auto only = args.value("only") ? cli::split_list(*args.value("only")) : std::vector<std::string>{};
  const auto measurements = match_measurements(observed, measurements_file, session.simulator->observables(), assumed_sd, only, notes);
  for (const auto& n : notes) fmt::print(stderr, "diagnose: {}\n", n);
  // Before the file is blamed for matching nothing: an --only name that matches nothing.
  for (const auto& name : only)
    if (std::none_of(measurements.begin(), measurements.end(),
                     [&](const dx::Measurement& m) { return m.id.label() == name || m.id.observable == name; }))
      throw cli::UsageError(fmt::format("--only: '{}' is none of the measured observables (names or labels)", name));
  if (measurements.empty()) throw InputError(fmt::format("{}: no measurement matches the simulator's observables", measurements_file.string()));
  const dx::DiagnosisOptions options = diagnosis_options(args, session);
  dx::EmulatorSet emulators(*session.simulator, options);
  const auto d = run_diagnosis(emulators, measurements, options, !args.flag("no-confirm"), out, options.seed, notes, measurements_file);
  fmt::print("{}: {}\nreport: {}\n", dx::verdict_label(d.verdict), d.verdict.explanation, (out / "report.md").string());
  print_run_counts(session);
  return 0;
}

int twin(Arguments raw) {
  if (raw.empty() || raw[0] == "--help") {
    fmt::print("usage: tilth-calibrate twin generate|diagnose|score ...\n"
               "  generate --cases N --seed S --out DIR   draw hidden truths, simulate, write measurements and sealed answers\n"
               "  diagnose DIR [--ablation]               diagnose every case (emulators shared across cases)\n"
               "  score DIR                               score the diagnoses against the sealed answers\n");
    return raw.empty() ? 2 : 0;
  }
  const auto rest = raw.subspan(1);
  if (raw[0] == "generate") return twin_generate(rest);
  if (raw[0] == "diagnose") return twin_diagnose(rest);
  if (raw[0] == "score") return twin_score(rest);
  throw cli::UsageError(fmt::format("twin: unknown step '{}' (generate, diagnose or score)", raw[0]));
}

}  // namespace tilth::calibration::verbs
