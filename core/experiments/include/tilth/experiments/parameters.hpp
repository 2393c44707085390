// SPDX-License-Identifier: MIT
#pragma once
// Named, validated parameters of the virtual experiments (repose-funnel, rod-drop,
// slope-friction; shared/design/experiments.md).
//
// A ParameterSet is what a caller asks for: `key = value` pairs, typed (numbers) or as text
// (from a command line). Each experiment declares its keys as ParameterSpecs: kind, unit,
// default, valid range, and whether the key is a *condition* (identifies the point of a
// condition series in observable records, e.g. the funnel's particle count). Resolving a set
// against the specs fills in the defaults, derives the defaults that follow from other keys
// (the funnel's `particles` from `scale`), and rejects unknown keys and out-of-range values
// with a message that names the key and its valid range. The resolved set is complete, so it
// is also what the observable file records under `model: parameters` and what the scene hash
// is computed from.
//
// Units: SI (m, s, kg, Pa, J/m^2) except angles (degrees) and the tilt rate (deg/s), as in
// the observable files.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "tilth/error.hpp"

namespace tilth::experiments {

// A parameter or condition value: a number or a text.
using Value = std::variant<double, std::string>;

// "0.522", "24000", "glass": numbers in their shortest exact decimal form.
[[nodiscard]] std::string format_value(const Value& value);

// A parameter that is missing, unknown, of the wrong kind or out of range. what() names the
// experiment and the key and says what is valid.
class ParameterError : public Error {
 public:
  using Error::Error;
};

enum class ParameterKind {
  number,   // a real number in [minimum, maximum] (bounds inclusive unless said otherwise)
  integer,  // a whole number in [minimum, maximum]
  choice,   // one of `choices`
  text,     // free text, checked by the experiment (e.g. a sieve table)
};

struct ParameterSpec {
  std::string key;
  ParameterKind kind = ParameterKind::number;
  std::string unit;         // "m", "deg", "1" (dimensionless), "J/m^2", ... ; empty for texts
  std::string description;  // one line, for help texts
  // The seed paper's factor letter (A..G of Table 4) where the key is one of its factors.
  std::string paper_symbol;
  // The default: a number (number, integer), a text (choice, text), or, when
  // `derived_default` is not empty, a value that follows from other keys as it describes.
  double default_number = 0.0;
  std::string default_text;
  std::string derived_default;
  double minimum = 0.0;
  double maximum = 0.0;
  bool minimum_exclusive = false;
  bool maximum_exclusive = false;
  std::vector<std::string> choices;
  bool condition = false;

  // "0 < soil_restitution <= 1", "particles in 10 .. 2000000", "one of glass, 65mn".
  [[nodiscard]] std::string valid_range() const;
};

// What a caller asks for. Keys are checked when the set is resolved against an experiment.
class ParameterSet {
 public:
  ParameterSet& set(const std::string& key, double value);
  ParameterSet& set(const std::string& key, std::string value);
  ParameterSet& set(const std::string& key, const char* value) { return set(key, std::string(value)); }
  // "key=value" (as after --set); the value stays text until it is resolved. Throws
  // ParameterError when there is no '=' or no key, or the key is already given.
  ParameterSet& assign(const std::string& assignment);
  [[nodiscard]] bool contains(const std::string& key) const { return values_.count(key) != 0; }
  [[nodiscard]] const std::map<std::string, Value>& values() const { return values_; }

 private:
  std::map<std::string, Value> values_;
};

// Every key of one experiment with its value, defaults included, in the specs' order.
class ResolvedParameters {
 public:
  ResolvedParameters() = default;
  ResolvedParameters(std::string experiment, std::vector<ParameterSpec> specs);

  [[nodiscard]] const std::string& experiment() const { return experiment_; }
  [[nodiscard]] const std::vector<ParameterSpec>& specs() const { return specs_; }
  [[nodiscard]] const ParameterSpec& spec(const std::string& key) const;  // throws when unknown

  // Typed access; throws ParameterError for an unknown key or one of another kind.
  [[nodiscard]] double number(const std::string& key) const;
  [[nodiscard]] std::int64_t integer(const std::string& key) const;
  [[nodiscard]] const std::string& text(const std::string& key) const;
  [[nodiscard]] const Value& value(const std::string& key) const;
  // Whether the caller gave the key (rather than it taking its default).
  [[nodiscard]] bool given(const std::string& key) const;

  // (key, value) for every key, in the specs' order: the canonical parameter set.
  [[nodiscard]] std::vector<std::pair<std::string, Value>> all() const;
  // The keys marked as conditions, in the specs' order.
  [[nodiscard]] std::vector<std::pair<std::string, Value>> conditions() const;

  // For an experiment's derivation step: sets a derived or checked value, validating it
  // against its spec (the message says which key it was derived from).
  void derive(const std::string& key, const Value& value, const std::string& derived_from);
  // Checks and stores a value given by the caller (used by resolve()).
  void assign_given(const std::string& key, const Value& value);
  void assign_default(const ParameterSpec& spec);
  [[nodiscard]] bool has_value(const std::string& key) const { return values_.count(key) != 0; }

 private:
  [[nodiscard]] Value checked(const ParameterSpec& spec, const Value& value, const std::string& context) const;
  std::string experiment_;
  std::vector<ParameterSpec> specs_;
  std::map<std::string, Value> values_;
  std::map<std::string, bool> given_;
};

// Spec builders for the experiments' tables.
[[nodiscard]] ParameterSpec number_parameter(std::string key, std::string unit, double default_value, double minimum,
                                             double maximum, std::string description);
// A number in (0, maximum]: a length, a density, a speed.
[[nodiscard]] ParameterSpec positive_parameter(std::string key, std::string unit, double default_value, double maximum,
                                               std::string description);
[[nodiscard]] ParameterSpec integer_parameter(std::string key, double default_value, double minimum, double maximum,
                                              std::string description);
[[nodiscard]] ParameterSpec choice_parameter(std::string key, std::string default_choice, std::vector<std::string> choices,
                                             std::string description);
[[nodiscard]] ParameterSpec text_parameter(std::string key, std::string default_text, std::string description);

// Resolves `requested` against `specs`: unknown keys (with the closest valid key suggested),
// wrong kinds and out-of-range values throw ParameterError. Keys with a derived default are
// left unset for the experiment's derivation step.
[[nodiscard]] ResolvedParameters resolve_against(const std::string& experiment, const std::vector<ParameterSpec>& specs,
                                                 const ParameterSet& requested);

// A help text: one line per key with kind, unit, default and valid range.
[[nodiscard]] std::string describe_parameters(const std::vector<ParameterSpec>& specs);

}  // namespace tilth::experiments
