// SPDX-License-Identifier: MIT
#pragma once
// Reading the example's YAML inputs (campaigns, diagnosis suites) with errors that name the
// file, line, column and key, and the bridge from key=value settings to experiment parameters.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "campaign.hpp"
#include "tilth/experiments/experiments.hpp"
#include "tilth/experiments/parameters.hpp"

namespace tilth::calibration::campaign {

namespace ex = tilth::experiments;

// Messages as "FILE:LINE:COLUMN: KEY: what", the observable-file reader's convention.
class Reader {
 public:
  explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

  // The file's top-level mapping (`what` names the file's kind in messages). A key given twice
  // in any mapping is refused: YAML's parser keeps both and a lookup takes the first, so the
  // second would be silently ignored. So is a second document (after `---`), for the same reason.
  [[nodiscard]] YAML::Node load(const std::string& what) const {
    // A folder opens as a stream and fails on reading, in the standard library's words.
    std::error_code ec;
    if (std::filesystem::is_directory(file_, ec)) throw CampaignError(fmt::format("{}: is a folder, not a {}", file_.string(), what));
    std::vector<YAML::Node> documents;
    try {
      documents = YAML::LoadAllFromFile(file_.string());
    } catch (const YAML::BadFile&) {
      throw CampaignError(fmt::format("{}: cannot read the {}", file_.string(), what));
    } catch (const YAML::Exception& e) {
      throw CampaignError(fmt::format("{}:{}:{}: {}", file_.string(), e.mark.line + 1, e.mark.column + 1, e.msg));
    } catch (const std::ios_base::failure&) {
      throw CampaignError(fmt::format("{}: cannot read the {}", file_.string(), what));
    }
    if (documents.size() > 1)
      throw CampaignError(fmt::format("{}:{}:1: a second YAML document ('---'); a {} is one document, and the rest would be ignored",
                                      file_.string(), document_start_line(documents[1]), what));
    const YAML::Node root = documents.empty() ? YAML::Node() : documents.front();
    if (!root.IsMap()) throw CampaignError(fmt::format("{}: the {} must be a mapping of keys (is the file empty?)", file_.string(), what));
    refuse_repeated_keys(root, "");
    return root;
  }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0)
      throw CampaignError(fmt::format("{}:{}:{}: {}: {}", file_.string(), mark.line + 1, mark.column + 1, key, what));
    throw CampaignError(fmt::format("{}: {}: {}", file_.string(), key, what));
  }

  // Rejects keys other than `allowed`: a misspelt key would otherwise silently take a default.
  void only(const YAML::Node& map, const std::string& key, std::initializer_list<const char*> allowed) const {
    if (!map.IsMap()) fail(map, key, "must be a mapping");
    for (const auto& entry : map) {
      const auto name = entry.first.as<std::string>();
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; })) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(entry.first, join(key, name), fmt::format("unknown key (valid: {})", list));
      }
    }
  }

  std::string text(const YAML::Node& map, const std::string& parent, const char* key) const {
    const YAML::Node node = map[key];
    if (!node) fail(map, join(parent, key), "missing");
    if (!node.IsScalar()) fail(node, join(parent, key), "must be a single value");
    return node.as<std::string>();
  }
  std::string text_or(const YAML::Node& map, const std::string& parent, const char* key, std::string fallback) const {
    return map[key] ? text(map, parent, key) : fallback;
  }
  double number(const YAML::Node& map, const std::string& parent, const char* key) const {
    const std::string value = text(map, parent, key);
    try {
      std::size_t used = 0;
      const double x = std::stod(value, &used);
      if (used == value.size() && std::isfinite(x)) return x;
    } catch (const std::exception&) {
    }
    fail(map[key], join(parent, key), fmt::format("'{}' is not a number", value));
  }
  double number_or(const YAML::Node& map, const std::string& parent, const char* key, double fallback) const {
    return map[key] && !map[key].IsNull() ? number(map, parent, key) : fallback;
  }
  int integer_or(const YAML::Node& map, const std::string& parent, const char* key, int fallback, int min, int max) const {
    if (!map[key]) return fallback;
    const double x = number(map, parent, key);
    if (x != std::floor(x) || x < min || x > max)
      fail(map[key], join(parent, key), fmt::format("must be a whole number in {} .. {}", min, max));
    return static_cast<int>(x);
  }
  bool boolean_or(const YAML::Node& map, const std::string& parent, const char* key, bool fallback) const {
    if (!map[key]) return fallback;
    const std::string v = text(map, parent, key);
    if (v == "true") return true;
    if (v == "false") return false;
    fail(map[key], join(parent, key), "must be true or false");
  }

  // Also refuses keys that are not single values, and nesting deeper than any input of ours
  // (an alias inside its own anchor, `a: &x [*x]`, nests without end).
  void refuse_repeated_keys(const YAML::Node& node, const std::string& key, int depth = 0) const {
    constexpr int deepest = 32;
    if (depth > deepest) fail(node, key, fmt::format("nested more than {} levels deep (an alias inside its own anchor?)", deepest));
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) refuse_repeated_keys(node[i], fmt::format("{}[{}]", key, i), depth + 1);
    } else if (node.IsMap()) {
      std::vector<std::string> seen;
      for (const auto& entry : node) {
        if (!entry.first.IsScalar()) fail(entry.first, key, "a key must be a single value");
        const auto& name = entry.first.Scalar();
        if (std::find(seen.begin(), seen.end(), name) != seen.end())
          fail(entry.first, join(key, name), "given twice in the same mapping (only one value can hold)");
        seen.push_back(name);
        refuse_repeated_keys(entry.second, join(key, name), depth + 1);
      }
    }
  }

  // The 1-based line of the `---` that starts `document`: its node's mark is where its content
  // starts (or the end of the file, for an empty one), so the marker is the last `---` line at
  // or before it.
  [[nodiscard]] int document_start_line(const YAML::Node& document) const {
    const int content = document.Mark().line;
    std::ifstream in(file_);
    std::string line;
    int marker = -1;
    for (int at = 0; std::getline(in, line) && (content < 0 || at <= content); ++at)
      if (line.rfind("---", 0) == 0 && (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r')) marker = at;
    return (marker >= 0 ? marker : std::max(content, 0)) + 1;
  }

  static std::string join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

inline ex::ParameterSet parameter_set(const Settings& settings) {
  ex::ParameterSet set;
  for (const auto& [key, value] : settings) set.assign(key + "=" + value);
  return set;
}

// The interval a factor may be moved in: the spec's range, pulled in by a millionth of its
// width at an exclusive bound (restitution > 0).
inline std::pair<double, double> valid_interval(const ex::ParameterSpec& spec) {
  const double width = spec.maximum - spec.minimum;
  return {spec.minimum + (spec.minimum_exclusive ? 1e-6 * width : 0.0),
          spec.maximum - (spec.maximum_exclusive ? 1e-6 * width : 0.0)};
}

// The `settings:` mapping of a campaign or suite: experiment name -> fixed parameters, each
// experiment known and each set resolving (checked here, so errors name the file and line).
// `resolve_alone`: each experiment's settings must resolve by themselves (a campaign's, which
// its runs take as they are); a diagnosis suite's are checked with each group's conditions
// instead (max_time against the condition's particle count, say).
inline std::vector<std::pair<std::string, Settings>> read_experiment_settings(const Reader& r, const YAML::Node& settings,
                                                                              bool resolve_alone = true) {
  std::vector<std::pair<std::string, Settings>> all;
  if (!settings) return all;
  if (!settings.IsMap()) r.fail(settings, "settings", "must map experiment names to their parameters");
  for (const auto& entry : settings) {
    const auto experiment = entry.first.as<std::string>();
    try {
      (void)ex::experiment_definition(experiment);
    } catch (const std::exception& e) {
      r.fail(entry.first, "settings." + experiment, e.what());
    }
    Settings s;
    if (!entry.second.IsNull()) {
      if (!entry.second.IsMap()) r.fail(entry.second, "settings." + experiment, "must be a mapping of parameters");
      for (const auto& kv : entry.second) {
        if (!kv.second.IsScalar()) r.fail(kv.second, "settings." + experiment + "." + kv.first.as<std::string>(), "must be a single value");
        s.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
      }
    }
    if (resolve_alone) {
      try {
        (void)ex::resolve_parameters(experiment, parameter_set(s));
      } catch (const std::exception& e) {
        r.fail(entry.second, "settings." + experiment, e.what());
      }
    }
    all.emplace_back(experiment, std::move(s));
  }
  return all;
}

}  // namespace tilth::calibration::campaign
