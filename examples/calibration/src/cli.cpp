// SPDX-License-Identifier: MIT
#include "cli.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "tilth_calibrate/csv.hpp"

namespace tilth::calibration::cli {

Arguments::Arguments(std::string_view verb, std::span<const std::string> args, std::vector<OptionSpec> spec, Positional positional)
    : verb_(verb), spec_(std::move(spec)) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      help_ = true;
      continue;
    }
    if (arg.rfind("--", 0) != 0 || arg.size() == 2) {
      positional_.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name.resize(eq);
    }
    const OptionSpec* option = nullptr;
    for (const auto& s : spec_)
      if (s.name == name) option = &s;
    if (!option) {
      std::string valid;
      for (const auto& s : spec_) valid += (valid.empty() ? "--" : ", --") + s.name;
      throw UsageError(fmt::format("{}: unknown option '--{}' (valid options: {})", verb_, name, valid));
    }
    if (values_.count(name)) throw UsageError(fmt::format("{}: option --{} is given twice", verb_, name));
    if (option->takes_value) {
      if (!inline_value && i + 1 >= args.size()) throw UsageError(fmt::format("{}: option --{} needs a value", verb_, name));
      std::string value = inline_value ? *inline_value : args[++i];
      if (option->repeats)
        repeated_values_[name].push_back(std::move(value));
      else
        values_[name] = std::move(value);
    } else {
      if (inline_value) throw UsageError(fmt::format("{}: option --{} takes no value", verb_, name));
      values_[name] = "";
    }
  }
  if (!help_ && positional_.size() > positional.most) {
    std::string extra;
    for (std::size_t i = positional.most; i < positional_.size(); ++i) extra += fmt::format("{}'{}'", extra.empty() ? "" : ", ", positional_[i]);
    const char* plural = positional_.size() - positional.most > 1 ? "s" : "";
    throw UsageError(positional.most == 0 ? fmt::format("{}: unexpected argument{} {} (it takes options only)", verb_, plural, extra)
                                          : fmt::format("{}: {} is expected; unexpected argument{} {}", verb_, positional.what, plural, extra));
  }
}

bool Arguments::has(std::string_view name) const { return values_.find(name) != values_.end() || repeated_values_.find(name) != repeated_values_.end(); }

std::vector<std::string> Arguments::all_values(std::string_view name) const {
  const auto it = repeated_values_.find(name);
  return it == repeated_values_.end() ? std::vector<std::string>{} : it->second;
}

std::optional<std::string> Arguments::value(std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Arguments::required(std::string_view name) const {
  if (auto v = value(name)) return *v;
  throw UsageError(fmt::format("{}: option --{} is required", verb_, name));
}

std::string Arguments::option_help() const {
  std::string out = "options:\n";
  for (const auto& s : spec_) {
    const std::string head = "  --" + s.name + (s.takes_value ? " VALUE" : "");
    out += fmt::format("{:<26} {}{}\n", head, s.help, s.repeats ? " (repeatable)" : "");
  }
  return out;
}

int Arguments::integer(std::string_view name, int fallback, int min, int max) const {
  const auto v = value(name);
  if (!v) return fallback;
  int out = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), out);
  if (ec != std::errc() || end != v->data() + v->size() || v->empty())
    throw UsageError(fmt::format("{}: --{} needs a whole number, not '{}'", verb_, name, *v));
  if (out < min || out > max)
    throw UsageError(fmt::format("{}: --{} must be between {} and {}, not {}", verb_, name, min, max, out));
  return out;
}

std::optional<double> Arguments::optional_number(std::string_view name) const {
  const auto v = value(name);
  if (!v) return std::nullopt;
  const auto x = parse_number(*v);
  if (!x) throw UsageError(fmt::format("{}: --{} needs a number, not '{}'", verb_, name, *v));
  return x;
}

double Arguments::number(std::string_view name, double fallback) const {
  return optional_number(name).value_or(fallback);
}

std::uint64_t Arguments::seed(std::string_view name, std::uint64_t fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  std::uint64_t out = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), out);
  if (ec != std::errc() || end != v->data() + v->size() || v->empty())
    throw UsageError(fmt::format("{}: --{} needs a non-negative whole number, not '{}'", verb_, name, *v));
  return out;
}

std::vector<std::string> split_list(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  // The next comma outside brackets: an observable's label (experiment[a=1,b=2]/name) is one item.
  const auto next_comma = [&](std::size_t from) {
    int depth = 0;
    for (std::size_t k = from; k < text.size(); ++k) {
      if (text[k] == '[') ++depth;
      else if (text[k] == ']' && depth > 0) --depth;
      else if (text[k] == ',' && depth == 0) return k;
    }
    return std::string_view::npos;
  };
  for (;;) {
    const std::size_t end = next_comma(start);
    std::string_view item = text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    out.emplace_back(item);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out;
}

std::vector<double> parse_number_list(std::string_view option, std::string_view text) {
  std::vector<double> out;
  for (const auto& item : split_list(text)) {
    const auto v = parse_number(item);
    if (!v) throw UsageError(fmt::format("--{}: '{}' is not a number (expected a comma list like 0.2,0.02)", option, item));
    out.push_back(*v);
  }
  return out;
}

std::vector<double> parse_assignments_coded(std::string_view option, std::string_view text, const PolynomialModel& model) {
  std::vector<double> coded(model.factor_count(), 0.0);
  std::vector<bool> seen(model.factor_count(), false);
  for (const auto& item : split_list(text)) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw UsageError(fmt::format("--{}: '{}' should be NAME=VALUE (for example G=0.4,C=0.04)", option, item));
    const std::string name = item.substr(0, eq);
    const auto value = parse_number(item.substr(eq + 1));
    if (!value) throw UsageError(fmt::format("--{}: '{}' is not a number", option, item.substr(eq + 1)));
    std::size_t f = model.factor_count();
    for (std::size_t i = 0; i < model.factor_count(); ++i)
      if (model.factors[i].name == name) f = i;
    if (f == model.factor_count()) {
      std::string names;
      for (const auto& fr : model.factors) names += (names.empty() ? "" : ", ") + fr.name;
      throw UsageError(fmt::format("--{}: unknown factor '{}' (the model's factors are: {})", option, name, names));
    }
    if (seen[f]) throw UsageError(fmt::format("--{}: factor '{}' is given twice", option, name));
    seen[f] = true;
    coded[f] = model.factors[f].to_coded(*value);
  }
  return coded;
}

}  // namespace tilth::calibration::cli
