// SPDX-License-Identifier: MIT
#pragma once
// Command-line plumbing shared by the tilth-calibrate verbs: option parsing, usage errors
// (exit status 2) and the small value parsers the options need.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tilth_calibrate/model.hpp"

namespace tilth::calibration::cli {

// Wrong use of the command line; main prints it with the verb's usage and exits 2.
class UsageError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct OptionSpec {
  std::string name;  // without the leading "--"
  bool takes_value = true;
  std::string help;
  bool repeats = false;  // may be given more than once (--set a=1 --set b=2); read with all_values
};

// The words a verb takes besides its options: at most `most`, which `what` describes for the
// error ("one twin folder"). A word beyond them is refused, not ignored: a verb run without
// what its user meant to say may simulate for hours.
struct Positional {
  std::size_t most = 0;
  std::string what;
};

// "--name value", "--name=value" and "--flag"; every option at most once unless its spec
// repeats; positional words up to `positional.most` (checked unless --help is asked for).
class Arguments {
public:
  Arguments(std::string_view verb, std::span<const std::string> args, std::vector<OptionSpec> spec, Positional positional = {});

  bool help_requested() const { return help_; }
  bool has(std::string_view name) const;
  std::optional<std::string> value(std::string_view name) const;
  std::string required(std::string_view name) const;
  // Every value of a repeating option, in the order given; empty when it is not given.
  std::vector<std::string> all_values(std::string_view name) const;
  bool flag(std::string_view name) const { return has(name); }
  const std::vector<std::string>& positional() const { return positional_; }
  std::string option_help() const;

  int integer(std::string_view name, int fallback, int min, int max) const;
  double number(std::string_view name, double fallback) const;
  std::optional<double> optional_number(std::string_view name) const;
  std::uint64_t seed(std::string_view name, std::uint64_t fallback) const;

private:
  std::string verb_;
  std::vector<OptionSpec> spec_;
  std::map<std::string, std::string, std::less<>> values_;
  std::map<std::string, std::vector<std::string>, std::less<>> repeated_values_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

// Comma-separated items, blanks trimmed; commas inside [...] (an observable's label) do not split.
std::vector<std::string> split_list(std::string_view text);
std::vector<double> parse_number_list(std::string_view option, std::string_view text);
// "G=0.4,C=0.04" -> coded point for the model: listed factors converted from actual
// values, the others at the centre (coded 0). Throws UsageError for unknown names.
std::vector<double> parse_assignments_coded(std::string_view option, std::string_view text,
                                            const PolynomialModel& model);

}  // namespace tilth::calibration::cli
