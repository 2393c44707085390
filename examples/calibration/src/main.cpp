// SPDX-License-Identifier: MIT
// tilth-calibrate: the statistics of the soil calibration workflow (designs, ANOVA,
// steepest ascent, optimisation to a target). A small dispatcher over one function per verb.

#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.hpp"
#include "tilth_calibrate/errors.hpp"
#include "verbs.hpp"

namespace {

struct Verb {
  const char* name;
  int (*run)(tilth::calibration::verbs::Arguments);
  const char* summary;
};

constexpr Verb verb_table[] = {
    {"design", tilth::calibration::verbs::design, "write an experimental design (pb, bbd, ccd, lhs, factorial) as CSV"},
    {"anova", tilth::calibration::verbs::anova, "fit a response model to data, print and save its ANOVA"},
    {"steepest", tilth::calibration::verbs::steepest, "path of steepest ascent/descent from a first-order model"},
    {"optimize", tilth::calibration::verbs::optimize, "settings that hit a target response inside the box"},
    {"relative-error", tilth::calibration::verbs::relative_error, "relative error of responses against a measurement"},
    {"run", tilth::calibration::verbs::run, "run a DEM calibration campaign end to end and write its report"},
    {"run-one", tilth::calibration::verbs::run_one, "one simulation of a campaign (what its child processes run)"},
    {"diagnose", tilth::calibration::verbs::diagnose, "sim-to-real gap diagnosis: where, which unmodelled effect, how far it shrinks"},
    {"twin", tilth::calibration::verbs::twin, "twin experiments with a hidden truth: generate, diagnose, score"},
};

void print_usage(std::FILE* to) {
  fmt::print(to, "usage: tilth-calibrate VERB [options]   (tilth-calibrate VERB --help for its options)\nverbs:\n");
  for (const auto& v : verb_table) fmt::print(to, "  {:<16}{}\n", v.name, v.summary);
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage(args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  const Verb* verb = nullptr;
  for (const auto& v : verb_table)
    if (args[0] == v.name) verb = &v;
  if (!verb) {
    std::string names;
    for (const auto& v : verb_table) {
      if (!names.empty()) names += ", ";
      names += v.name;
    }
    fmt::print(stderr, "tilth-calibrate: unknown verb '{}' (valid verbs: {})\n", args[0], names);
    return 2;
  }
  try {
    return verb->run(tilth::calibration::verbs::Arguments(args).subspan(1));
  } catch (const tilth::calibration::cli::UsageError& e) {
    fmt::print(stderr, "tilth-calibrate {}\n(see tilth-calibrate {} --help)\n", e.what(), verb->name);
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A file or folder the program could not read, make or write: its path and the reason.
    if (e.path1().empty()) {
      fmt::print(stderr, "tilth-calibrate {}: error: {}\n", verb->name, e.what());
    } else {
      const std::string second = e.path2().empty() ? "" : " and " + e.path2().string();
      fmt::print(stderr, "tilth-calibrate {}: error: {}{}: {}\n", verb->name, e.path1().string(), second, e.code().message());
    }
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "tilth-calibrate {}: error: {}\n", verb->name, e.what());
    return 1;
  }
}
