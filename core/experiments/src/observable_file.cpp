// SPDX-License-Identifier: MIT
#include "tilth/experiments/observable_file.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace tilth::experiments {

namespace {

// ---- writing ----

// Shortest exact decimal form, with ".0" before a bare exponent ("1e-05" -> "1.0e-05"): YAML
// 1.1 readers (PyYAML) take an exponent without a point for a string.
std::string yaml_number(double x) {
  if (!std::isfinite(x)) throw Error(fmt::format("observable file: cannot write the non-finite number {}", x));
  std::string text = format_value(Value(x));
  const auto e = text.find_first_of("eE");
  if (e != std::string::npos && text.find('.') == std::string::npos) text.insert(e, ".0");
  return text;
}

bool plain_safe(const std::string& text) {
  if (text.empty()) return false;
  static const std::set<std::string> reserved = {"null", "Null", "NULL", "~", "true", "True", "TRUE", "false", "False", "FALSE",
                                                 "yes", "Yes", "no", "No", "on", "On", "off", "Off", "y", "n", "Y", "N"};
  if (reserved.count(text)) return false;
  double ignored = 0.0;
  const auto [stop, error] = std::from_chars(text.data(), text.data() + text.size(), ignored);
  if (error == std::errc() && stop == text.data() + text.size()) return false;  // would read back as a number
  if (text.front() == '-' || text.front() == '.' || text.front() == ' ' || text.back() == ' ') return false;
  for (char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.' ||
                    c == '/' || c == '^' || c == '+' || c == '(' || c == ')';
    if (!ok) return false;
  }
  return true;
}

std::string yaml_text(const std::string& text) {
  if (plain_safe(text)) return text;
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) out += fmt::format("\\x{:02x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        else out += c;
    }
  }
  return out + "\"";
}

std::string yaml_value(const Value& value) {
  if (const double* x = std::get_if<double>(&value)) return yaml_number(*x);
  return yaml_text(std::get<std::string>(value));
}

bool snake_case(const std::string& name) {
  if (name.empty() || !(name[0] >= 'a' && name[0] <= 'z')) return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

std::string flow_map(const std::vector<std::pair<std::string, Value>>& entries, const char* what) {
  std::string out = "{";
  for (std::size_t k = 0; k < entries.size(); ++k) {
    if (!snake_case(entries[k].first)) throw Error(fmt::format("observable file: {} key '{}' is not snake_case", what, entries[k].first));
    out += fmt::format("{}{}: {}", k ? ", " : "", entries[k].first, yaml_value(entries[k].second));
  }
  return out + "}";
}

// ---- reading ----

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const { fail_at(node.Mark(), key, what); }
  // "FILE:LINE:COLUMN: KEY: what"; without the position where there is none (a null mark), and
  // "(top level)" for the key where it is the whole file's.
  [[noreturn]] void fail_at(const YAML::Mark& mark, const std::string& key, const std::string& what) const {
    const int line = mark.line >= 0 ? mark.line + 1 : 0;
    const std::string where = line > 0 ? fmt::format("{}:{}:{}", file_, line, mark.column + 1) : file_;
    throw ObservableFileError(fmt::format("{}: {}: {}", where, key.empty() ? "(top level)" : key, what), file_, line, key);
  }

  void require_map(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) fail(node, key, "expected a mapping");
  }
  // Checks that a mapping has only `allowed` keys, none twice, and every `required` key. A key
  // given twice is refused at its second occurrence: yaml-cpp keeps both entries but node[key]
  // reads only one of them, so the other value would be dropped without a word.
  void check_keys(const YAML::Node& node, const std::string& key, const std::set<std::string>& allowed,
                  const std::set<std::string>& required) const {
    require_map(node, key);
    std::set<std::string> seen;
    for (const auto& entry : node) {
      const std::string name = entry.first.as<std::string>();
      const std::string path = key.empty() ? name : key + "." + name;
      if (!allowed.count(name)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(entry.first, path, fmt::format("unknown key; expected one of: {}", list));
      }
      if (!seen.insert(name).second) fail(entry.first, path, "given twice; give each key once");
    }
    for (const auto& r : required)
      if (!seen.count(r)) fail(node, key.empty() ? r : key + "." + r, "missing (required)");
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a text");
    return node.Scalar();
  }
  std::optional<double> number_or_null(const YAML::Node& node, const std::string& key) const {
    if (node.IsNull()) return std::nullopt;
    return number(node, key);
  }
  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar() || node.Tag() == "!") fail(node, key, "expected a number");
    const auto parsed = parse_double(node.Scalar());
    if (!parsed) fail(node, key, fmt::format("expected a number, got '{}'", node.Scalar()));
    return *parsed;
  }
  // A whole number from `least`; below it (or not whole) the message states that bound.
  std::uint64_t whole(const YAML::Node& node, const std::string& key, std::uint64_t least = 0) const {
    if (!node.IsScalar() || node.Tag() == "!") fail(node, key, "expected a whole number");
    // The digits themselves first: a seed above 2^53 does not survive a double.
    const std::string& s = node.Scalar();
    std::uint64_t value = 0;
    const auto [stop, error] = std::from_chars(s.data(), s.data() + s.size(), value);
    const auto refused = [&] { fail(node, key, fmt::format("expected a whole number >= {}, got '{}'", least, s)); };
    if (!s.empty() && error == std::errc() && stop == s.data() + s.size()) {
      if (value < least) refused();
      return value;
    }
    const double x = number(node, key);  // "1e3" is a whole number too
    if (!(x >= static_cast<double>(least)) || x != std::floor(x) || !(x < 1.8e19)) refused();
    return static_cast<std::uint64_t>(x);
  }
  // A plain scalar that reads as a number is a number; anything else (or quoted) a text.
  Value value(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a number or a text");
    if (node.Tag() != "!")
      if (const auto parsed = parse_double(node.Scalar())) return *parsed;
    return node.Scalar();
  }
  std::vector<std::pair<std::string, Value>> value_map(const YAML::Node& node, const std::string& key) const {
    require_map(node, key);
    std::vector<std::pair<std::string, Value>> out;
    std::set<std::string> seen;
    for (const auto& entry : node) {
      const std::string name = entry.first.as<std::string>();
      const std::string path = key + "." + name;
      if (!snake_case(name)) fail(entry.first, path, "names must be snake_case (a-z, 0-9, _)");
      if (!seen.insert(name).second) fail(entry.first, path, "given twice");
      out.emplace_back(name, value(entry.second, path));
    }
    return out;
  }

  static std::optional<double> parse_double(const std::string& s) {
    std::string t = s;
    if (!t.empty() && t[0] == '+') t.erase(0, 1);
    double x = 0.0;
    const auto [stop, error] = std::from_chars(t.data(), t.data() + t.size(), x);
    if (t.empty() || error != std::errc() || stop != t.data() + t.size()) return std::nullopt;
    return x;
  }

  Observable observable(const std::string& name, const YAML::Node& node, const std::string& key) const {
    check_keys(node, key, {"value", "sd", "n", "unit", "bound"}, {"value", "sd", "n", "unit"});
    Observable o;
    o.name = name;
    o.estimate.value = number(node["value"], key + ".value");
    if (!std::isfinite(o.estimate.value)) fail(node["value"], key + ".value", "must be finite");
    const auto sd = number_or_null(node["sd"], key + ".sd");
    if (sd && !(*sd >= 0.0 && std::isfinite(*sd))) fail(node["sd"], key + ".sd", "must be a finite number >= 0 or null");
    o.estimate.sd = sd ? *sd : not_measured;
    const std::uint64_t n = whole(node["n"], key + ".n", 1);
    if (n > 1000000000) fail(node["n"], key + ".n", "must be a whole number from 1 to 1000000000 (repeats of the test)");
    o.estimate.n = static_cast<int>(n);
    o.unit = text(node["unit"], key + ".unit");
    if (o.unit.empty()) fail(node["unit"], key + ".unit", "must not be empty (use 1 for dimensionless)");
    if (node["bound"]) {
      const std::string bound = text(node["bound"], key + ".bound");
      if (bound != "lower") fail(node["bound"], key + ".bound", "must be 'lower' (the quantity exceeds value) or absent");
      o.estimate.lower_bound = true;
    }
    return o;
  }

  ModelDescription model(const YAML::Node& node, const std::string& key) const {
    check_keys(node, key, {"plugins", "parameters", "scene_hash", "seed", "repeats"}, {"plugins", "parameters", "scene_hash", "seed"});
    ModelDescription m;
    const YAML::Node plugins = node["plugins"];
    if (!plugins.IsSequence()) fail(plugins, key + ".plugins", "expected a sequence");
    for (std::size_t k = 0; k < plugins.size(); ++k) {
      const std::string path = fmt::format("{}.plugins[{}]", key, k);
      check_keys(plugins[k], path, {"materials", "model", "origin"}, {"materials", "model", "origin"});
      m.plugins.push_back({text(plugins[k]["materials"], path + ".materials"), text(plugins[k]["model"], path + ".model"),
                           text(plugins[k]["origin"], path + ".origin")});
    }
    m.parameters = value_map(node["parameters"], key + ".parameters");
    m.scene_hash = text(node["scene_hash"], key + ".scene_hash");
    if (m.scene_hash.empty()) fail(node["scene_hash"], key + ".scene_hash", "must not be empty");
    m.seed = whole(node["seed"], key + ".seed");
    if (node["repeats"]) {
      m.repeats = whole(node["repeats"], key + ".repeats", 1);
    }
    return m;
  }

  RunDescription run(const YAML::Node& node, const std::string& key) const {
    check_keys(node, key, {"stop_reason", "simulated_time", "steps", "time_step", "particles"}, {});
    RunDescription r;
    if (node["stop_reason"]) r.stop_reason = text(node["stop_reason"], key + ".stop_reason");
    if (node["simulated_time"]) r.simulated_time = number(node["simulated_time"], key + ".simulated_time");
    if (node["steps"]) r.steps = whole(node["steps"], key + ".steps");
    if (node["time_step"]) r.time_step = number(node["time_step"], key + ".time_step");
    if (node["particles"]) r.particles = whole(node["particles"], key + ".particles");
    return r;
  }

  ObservableFile file(const YAML::Node& root) const {
    if (!root || root.IsNull())
      throw ObservableFileError(fmt::format("{}: the file is empty (an observable file has source: and records:)", file_), file_, 0, "");
    check_keys(root, "", {"source", "description", "records"}, {"source", "records"});
    ObservableFile out;
    out.source = text(root["source"], "source");
    if (out.source != "physical" && out.source != "simulation")
      fail(root["source"], "source", fmt::format("expected physical or simulation, got '{}'", out.source));
    if (root["description"]) out.description = text(root["description"], "description");
    const YAML::Node records = root["records"];
    if (!records.IsSequence()) fail(records, "records", "expected a sequence of records");
    for (std::size_t k = 0; k < records.size(); ++k) {
      const std::string key = fmt::format("records[{}]", k);
      const YAML::Node r = records[k];
      check_keys(r, key, {"experiment", "conditions", "observables", "model", "run"}, {"experiment", "observables"});
      ObservableRecord record;
      record.line = r.Mark().line >= 0 ? r.Mark().line + 1 : 0;
      record.experiment = text(r["experiment"], key + ".experiment");
      if (record.experiment.empty()) fail(r["experiment"], key + ".experiment", "must not be empty");
      if (r["conditions"]) record.conditions = value_map(r["conditions"], key + ".conditions");
      const YAML::Node observables = r["observables"];
      require_map(observables, key + ".observables");
      if (observables.size() == 0) fail(observables, key + ".observables", "a record needs at least one observable");
      std::set<std::string> seen;
      for (const auto& entry : observables) {
        const std::string name = entry.first.as<std::string>();
        const std::string path = key + ".observables." + name;
        if (!snake_case(name)) fail(entry.first, path, "observable names must be snake_case (a-z, 0-9, _)");
        if (!seen.insert(name).second) fail(entry.first, path, "given twice");
        record.observables.push_back(observable(name, entry.second, path));
      }
      const bool simulated = out.source == "simulation";
      if (r["model"] && !simulated) fail(r["model"], key + ".model", "only simulation records have a model (source is physical)");
      if (r["run"] && !simulated) fail(r["run"], key + ".run", "only simulation records have a run (source is physical)");
      if (simulated && !r["model"]) fail(r, key + ".model", "missing: a simulation record says which model made it");
      if (r["model"]) record.model = model(r["model"], key + ".model");
      if (r["run"]) record.run = run(r["run"], key + ".run");
      out.records.push_back(std::move(record));
    }
    return out;
  }

 private:
  std::string file_;
};

}  // namespace

const Observable* ObservableRecord::find(std::string_view name) const {
  for (const auto& o : observables)
    if (o.name == name) return &o;
  return nullptr;
}

const Value* ObservableRecord::condition(std::string_view key) const {
  for (const auto& [k, v] : conditions)
    if (k == key) return &v;
  return nullptr;
}

ObservableFile parse_observable_file(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    std::vector<YAML::Node> documents = YAML::LoadAll(text);
    // A second document (after `---`) would be ignored without a word.
    if (documents.size() > 1) {
      const int line = documents[1].Mark().line >= 0 ? documents[1].Mark().line + 1 : 0;
      throw ObservableFileError(fmt::format("{}:{}: (structure): a second YAML document (after '---'): an observable file holds one", name, line),
                                name, line, "");
    }
    if (!documents.empty()) root = documents.front();
  } catch (const YAML::Exception& error) {
    const int line = error.mark.line >= 0 ? error.mark.line + 1 : 0;
    throw ObservableFileError(fmt::format("{}:{}:{}: (syntax): {}", name, line, error.mark.column + 1, error.msg), name, line, "");
  }
  try {
    return Reader(name).file(root);
  } catch (const YAML::Exception& error) {  // e.g. a key that is not a scalar
    const int line = error.mark.line >= 0 ? error.mark.line + 1 : 0;
    throw ObservableFileError(fmt::format("{}:{}:{}: (structure): {}", name, line, error.mark.column + 1, error.msg), name, line, "");
  }
}

ObservableFile read_observable_file(const std::filesystem::path& file) {
  std::error_code error;
  if (std::filesystem::is_directory(file, error)) throw Error(fmt::format("{}: is a folder, not an observable file", file.string()));
  std::ifstream in(file);
  if (!in) throw Error(fmt::format("cannot read observable file '{}'", file.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_observable_file(text.str(), file.string());
}

std::string format_observable_file(const ObservableFile& file) {
  if (file.source != "physical" && file.source != "simulation")
    throw Error(fmt::format("observable file: source must be physical or simulation, not '{}'", file.source));
  std::string out = fmt::format("source: {}\n", file.source);
  if (!file.description.empty()) out += fmt::format("description: {}\n", yaml_text(file.description));
  out += file.records.empty() ? "records: []\n" : "records:\n";
  for (const auto& r : file.records) {
    if (r.experiment.empty()) throw Error("observable file: a record has no experiment name");
    out += fmt::format("  - experiment: {}\n", yaml_text(r.experiment));
    out += fmt::format("    conditions: {}\n", flow_map(r.conditions, "condition"));
    if (r.observables.empty()) throw Error(fmt::format("observable file: the {} record has no observables", r.experiment));
    out += "    observables:\n";
    for (const auto& o : r.observables) {
      if (!snake_case(o.name)) throw Error(fmt::format("observable file: observable name '{}' is not snake_case", o.name));
      if (o.estimate.n < 1) throw Error(fmt::format("observable file: {} has n = {} (must be >= 1)", o.name, o.estimate.n));
      if (o.unit.empty()) throw Error(fmt::format("observable file: {} has no unit", o.name));
      const std::string sd = std::isfinite(o.estimate.sd) ? yaml_number(o.estimate.sd) : "null";
      out += fmt::format("      {}: {{value: {}, sd: {}, n: {}, unit: {}{}}}\n", o.name, yaml_number(o.estimate.value), sd, o.estimate.n,
                         yaml_text(o.unit), o.estimate.lower_bound ? ", bound: lower" : "");
    }
    if (file.source == "simulation" && !r.model) throw Error(fmt::format("observable file: the simulated {} record has no model", r.experiment));
    if (file.source == "physical" && (r.model || r.run)) throw Error("observable file: a physical record cannot have a model or run");
    if (r.model) {
      out += "    model:\n      plugins:\n";
      if (r.model->plugins.empty()) out.replace(out.size() - 1, 1, " []\n");
      for (const auto& p : r.model->plugins)
        out += fmt::format("        - {{materials: {}, model: {}, origin: {}}}\n", yaml_text(p.materials), yaml_text(p.model), yaml_text(p.origin));
      out += fmt::format("      parameters: {}\n", flow_map(r.model->parameters, "parameter"));
      out += fmt::format("      scene_hash: {}\n      seed: {}\n", yaml_text(r.model->scene_hash), r.model->seed);
      if (r.model->repeats < 1) throw Error("observable file: model repeats must be >= 1");
      if (r.model->repeats > 1) out += fmt::format("      repeats: {}\n", r.model->repeats);
    }
    if (r.run)
      out += fmt::format("    run: {{stop_reason: {}, simulated_time: {}, steps: {}, time_step: {}, particles: {}}}\n", yaml_text(r.run->stop_reason),
                         yaml_number(r.run->simulated_time), r.run->steps, yaml_number(r.run->time_step), r.run->particles);
  }
  return out;
}

void write_observable_file(const ObservableFile& file, const std::filesystem::path& path) {
  const std::string text = format_observable_file(file);
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw Error(fmt::format("cannot write observable file '{}'", path.string()));
}

std::string fnv1a64_hex(std::string_view bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;  // FNV-1a 64-bit offset basis
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ULL;  // FNV prime
  }
  return fmt::format("{:016x}", hash);
}

}  // namespace tilth::experiments
