// SPDX-License-Identifier: MIT
#include "tilth/experiments/parameters.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace tilth::experiments {

namespace {

// Shortest decimal text that reads back as the same double; integers without a fraction.
std::string format_number(double x) {
  if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 1e15) return fmt::format("{}", static_cast<long long>(x));
  return fmt::format("{}", x);
}

// Levenshtein distance, for suggesting the key a typo meant.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<double> parse_number(const std::string& text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars does not take a leading '+'
  const auto [stop, error] = std::from_chars(begin, end, value);
  if (error != std::errc() || stop != end || begin == end) return std::nullopt;
  return value;
}

const char* kind_name(ParameterKind kind) {
  switch (kind) {
    case ParameterKind::number: return "a number";
    case ParameterKind::integer: return "a whole number";
    case ParameterKind::choice: return "one of the listed choices";
    case ParameterKind::text: return "a text";
  }
  return "a value";
}

}  // namespace

std::string format_value(const Value& value) {
  if (const double* number = std::get_if<double>(&value)) return format_number(*number);
  return std::get<std::string>(value);
}

std::string ParameterSpec::valid_range() const {
  switch (kind) {
    case ParameterKind::choice: {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
      return fmt::format("{} is one of: {}", key, list);
    }
    case ParameterKind::text: return fmt::format("{} is a text", key);
    case ParameterKind::integer: return fmt::format("{} is a whole number in {} .. {}", key, format_number(minimum), format_number(maximum));
    case ParameterKind::number: break;
  }
  const std::string u = unit.empty() || unit == "1" ? "" : " " + unit;
  const bool upper = std::isfinite(maximum);
  return fmt::format("{} {} {}{}{}", format_number(minimum), minimum_exclusive ? "<" : "<=", key,
                     upper ? fmt::format(" {} {}", maximum_exclusive ? "<" : "<=", format_number(maximum)) : "", u);
}

ParameterSpec positive_parameter(std::string key, std::string unit, double default_value, double maximum, std::string description) {
  ParameterSpec spec = number_parameter(std::move(key), std::move(unit), default_value, 0.0, maximum, std::move(description));
  spec.minimum_exclusive = true;
  return spec;
}

ParameterSpec number_parameter(std::string key, std::string unit, double default_value, double minimum, double maximum,
                               std::string description) {
  ParameterSpec spec;
  spec.key = std::move(key);
  spec.kind = ParameterKind::number;
  spec.unit = std::move(unit);
  spec.default_number = default_value;
  spec.minimum = minimum;
  spec.maximum = maximum;
  spec.description = std::move(description);
  return spec;
}

ParameterSpec integer_parameter(std::string key, double default_value, double minimum, double maximum, std::string description) {
  ParameterSpec spec = number_parameter(std::move(key), "1", default_value, minimum, maximum, std::move(description));
  spec.kind = ParameterKind::integer;
  return spec;
}

ParameterSpec choice_parameter(std::string key, std::string default_choice, std::vector<std::string> choices, std::string description) {
  ParameterSpec spec;
  spec.key = std::move(key);
  spec.kind = ParameterKind::choice;
  spec.default_text = std::move(default_choice);
  spec.choices = std::move(choices);
  spec.description = std::move(description);
  return spec;
}

ParameterSpec text_parameter(std::string key, std::string default_text, std::string description) {
  ParameterSpec spec;
  spec.key = std::move(key);
  spec.kind = ParameterKind::text;
  spec.default_text = std::move(default_text);
  spec.description = std::move(description);
  return spec;
}

ParameterSet& ParameterSet::set(const std::string& key, double value) {
  values_[key] = value;
  return *this;
}

ParameterSet& ParameterSet::set(const std::string& key, std::string value) {
  values_[key] = std::move(value);
  return *this;
}

ParameterSet& ParameterSet::assign(const std::string& assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0)
    throw ParameterError(fmt::format("'{}' is not a parameter assignment: expected key=value", assignment));
  const std::string key = assignment.substr(0, equals);
  // The later one would win without a word: most often a slip in a long command line.
  if (contains(key)) throw ParameterError(fmt::format("'{}': {} is given twice", assignment, key));
  return set(key, assignment.substr(equals + 1));
}

ResolvedParameters::ResolvedParameters(std::string experiment, std::vector<ParameterSpec> specs)
    : experiment_(std::move(experiment)), specs_(std::move(specs)) {}

const ParameterSpec& ResolvedParameters::spec(const std::string& key) const {
  for (const auto& s : specs_)
    if (s.key == key) return s;
  throw ParameterError(fmt::format("{}: no parameter '{}'", experiment_, key));
}

Value ResolvedParameters::checked(const ParameterSpec& spec, const Value& value, const std::string& context) const {
  const auto fail = [&](const std::string& what) {
    return ParameterError(fmt::format("{}: {}{}: {}; valid: {}", experiment_, spec.key, context, what, spec.valid_range()));
  };
  if (spec.kind == ParameterKind::choice || spec.kind == ParameterKind::text) {
    const std::string* text = std::get_if<std::string>(&value);
    if (!text) throw fail(fmt::format("expected {}, got the number {}", kind_name(spec.kind), format_value(value)));
    if (spec.kind == ParameterKind::choice && std::find(spec.choices.begin(), spec.choices.end(), *text) == spec.choices.end())
      throw fail(fmt::format("'{}' is not a valid choice", *text));
    return value;
  }
  double x = 0.0;
  if (const double* number = std::get_if<double>(&value)) {
    x = *number;
  } else {
    const auto parsed = parse_number(std::get<std::string>(value));
    if (!parsed) throw fail(fmt::format("expected {}{}, got '{}'", kind_name(spec.kind), spec.unit.empty() || spec.unit == "1" ? "" : " (" + spec.unit + ")", std::get<std::string>(value)));
    x = *parsed;
  }
  if (!std::isfinite(x)) throw fail(fmt::format("{} is not finite", format_number(x)));
  if (spec.kind == ParameterKind::integer && x != std::floor(x)) throw fail(fmt::format("{} is not a whole number", format_number(x)));
  const bool below = spec.minimum_exclusive ? !(x > spec.minimum) : !(x >= spec.minimum);
  const bool above = spec.maximum_exclusive ? !(x < spec.maximum) : !(x <= spec.maximum);
  if (below || above) throw fail(fmt::format("{} is out of range", format_number(x)));
  return x;
}

void ResolvedParameters::assign_given(const std::string& key, const Value& value) {
  values_[key] = checked(spec(key), value, "");
  given_[key] = true;
}

void ResolvedParameters::assign_default(const ParameterSpec& s) {
  if (!s.derived_default.empty()) return;
  if (s.kind == ParameterKind::choice || s.kind == ParameterKind::text) values_[s.key] = s.default_text;
  else values_[s.key] = s.default_number;
  given_[s.key] = false;
}

void ResolvedParameters::derive(const std::string& key, const Value& value, const std::string& derived_from) {
  const ParameterSpec& s = spec(key);
  values_[key] = checked(s, value, derived_from.empty() ? "" : fmt::format(" (derived from {})", derived_from));
  if (!given_.count(key)) given_[key] = false;
}

const Value& ResolvedParameters::value(const std::string& key) const {
  const auto found = values_.find(key);
  if (found == values_.end()) {
    (void)spec(key);  // throws for an unknown key
    throw ParameterError(fmt::format("{}: parameter '{}' has no value yet (it is derived from other keys)", experiment_, key));
  }
  return found->second;
}

double ResolvedParameters::number(const std::string& key) const {
  const Value& v = value(key);
  if (const double* x = std::get_if<double>(&v)) return *x;
  throw ParameterError(fmt::format("{}: parameter '{}' is a text, not a number", experiment_, key));
}

std::int64_t ResolvedParameters::integer(const std::string& key) const {
  if (spec(key).kind != ParameterKind::integer)
    throw ParameterError(fmt::format("{}: parameter '{}' is not a whole number", experiment_, key));
  return static_cast<std::int64_t>(number(key));
}

const std::string& ResolvedParameters::text(const std::string& key) const {
  const Value& v = value(key);
  if (const std::string* t = std::get_if<std::string>(&v)) return *t;
  throw ParameterError(fmt::format("{}: parameter '{}' is a number, not a text", experiment_, key));
}

bool ResolvedParameters::given(const std::string& key) const {
  (void)spec(key);
  const auto found = given_.find(key);
  return found != given_.end() && found->second;
}

std::vector<std::pair<std::string, Value>> ResolvedParameters::all() const {
  std::vector<std::pair<std::string, Value>> out;
  for (const auto& s : specs_) out.emplace_back(s.key, value(s.key));
  return out;
}

std::vector<std::pair<std::string, Value>> ResolvedParameters::conditions() const {
  std::vector<std::pair<std::string, Value>> out;
  for (const auto& s : specs_)
    if (s.condition) out.emplace_back(s.key, value(s.key));
  return out;
}

ResolvedParameters resolve_against(const std::string& experiment, const std::vector<ParameterSpec>& specs, const ParameterSet& requested) {
  ResolvedParameters resolved(experiment, specs);
  for (const auto& [key, value] : requested.values()) {
    // A named copy to capture: clang 14 (clang-tidy's) cannot capture a structured binding.
    const std::string& name = key;
    const auto known = std::find_if(specs.begin(), specs.end(), [&](const ParameterSpec& s) { return s.key == name; });
    if (known == specs.end()) {
      std::string closest;
      std::size_t best = std::numeric_limits<std::size_t>::max();
      for (const auto& s : specs) {
        const std::size_t d = edit_distance(key, s.key);
        if (d < best) best = d, closest = s.key;
      }
      std::string keys;
      for (const auto& s : specs) keys += (keys.empty() ? "" : ", ") + s.key;
      const bool near = best <= std::max<std::size_t>(2, key.size() / 3);
      throw ParameterError(fmt::format("{}: unknown parameter '{}'{}; valid keys: {}", experiment, key,
                                       near ? fmt::format(" (did you mean '{}'?)", closest) : "", keys));
    }
  }
  for (const auto& s : specs) {
    const auto given = requested.values().find(s.key);
    if (given != requested.values().end()) resolved.assign_given(s.key, given->second);
    else resolved.assign_default(s);
  }
  return resolved;
}

std::string describe_parameters(const std::vector<ParameterSpec>& specs) {
  std::string out;
  for (const auto& s : specs) {
    std::string default_text;
    if (!s.derived_default.empty()) default_text = s.derived_default;
    else if (s.kind == ParameterKind::choice || s.kind == ParameterKind::text) default_text = s.default_text.empty() ? "(empty)" : s.default_text;
    else default_text = format_number(s.default_number);
    out += fmt::format("  {:<26} {}{}{}\n      default {}; valid: {}\n", s.key, s.description,
                       s.paper_symbol.empty() ? "" : fmt::format(" [paper factor {}]", s.paper_symbol), s.condition ? " [condition]" : "",
                       default_text + (s.unit.empty() || s.unit == "1" ? "" : " " + s.unit), s.valid_range());
  }
  return out;
}

}  // namespace tilth::experiments
