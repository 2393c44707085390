// SPDX-License-Identifier: MIT
// tilth-calibrate design pb|bbd|ccd|lhs|factorial --factors N [--center N] [--runs N] [--seed S] --csv OUT.csv

#include <fmt/format.h>

#include <cmath>
#include <cstdio>

#include "cli.hpp"
#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/errors.hpp"
#include "verbs.hpp"

namespace tilth::calibration::verbs {

int design(Arguments raw) {
  using cli::UsageError;
  const cli::Arguments args("design", raw,
                            {{"factors", true, "number of factors (required)"},
                             {"center", true, "centre runs to add (rows of zeros); default 0"},
                             {"centre", true, "same as --center"},
                             {"runs", true, "pb: 12, 20 or 24; lhs: number of runs; factorial: 2^(k-p) runs"},
                             {"seed", true, "seed for lhs and --randomize (default 1)"},
                             {"alpha", true, "ccd axial distance: rotatable (default), face, spherical or a number"},
                             {"levels", true, "factorial: levels per factor (default 2)"},
                             {"candidates", true, "lhs: random hypercubes to choose from (default 64)"},
                             {"randomize", false, "randomise the run order (seeded); adds a std_order column"},
                             {"dummies", false, "pb: also write the dummy columns d1..dm"},
                             {"names", true, "factor names for actual-level columns, e.g. G,C,E,A"},
                             {"low", true, "actual low levels (coded -1), comma list in --names order"},
                             {"high", true, "actual high levels (coded +1), comma list in --names order"},
                             {"csv", true, "output CSV (default: standard output)"}},
                            {1, "one design kind (pb, bbd, ccd, lhs or factorial)"});
  const std::string usage =
      "usage: tilth-calibrate design pb|bbd|ccd|lhs|factorial --factors N [--center N] [--runs N] [--seed S] --csv OUT.csv\n";
  if (args.help_requested()) {
    fmt::print("{}{}", usage, args.option_help());
    return 0;
  }
  if (args.positional().size() != 1)
    throw UsageError("design: give exactly one design kind: pb, bbd, ccd, lhs or factorial");
  const std::string kind = args.positional()[0];
  if (args.has("center") && args.has("centre")) throw UsageError("design: give --center or --centre, not both");
  const int factors = args.integer("factors", -1, 1, 100);
  if (factors < 0) throw UsageError("design: option --factors is required");
  const int centre = args.integer(args.has("centre") ? "centre" : "center", 0, 0, 1000);
  const std::uint64_t seed = args.seed("seed", 1);
  if (args.has("seed") && kind != "lhs" && !args.flag("randomize"))
    throw UsageError(fmt::format("design: --seed draws lhs designs and --randomize orders; a {} design without --randomize has no randomness", kind));

  auto only_for = [&](std::string_view option, std::initializer_list<std::string_view> kinds) {
    if (!args.has(option)) return;
    for (auto k : kinds)
      if (k == kind) return;
    throw UsageError(fmt::format("design: --{} does not apply to {} designs", option, kind));
  };
  only_for("alpha", {"ccd"});
  only_for("levels", {"factorial"});
  only_for("candidates", {"lhs"});
  only_for("dummies", {"pb"});
  only_for("runs", {"pb", "lhs", "factorial"});

  Design d;
  if (kind == "pb") {
    d = plackett_burman(factors, args.integer("runs", 0, 0, 1 << 20), centre);  // the design names the run counts it has
  } else if (kind == "bbd") {
    d = box_behnken(factors, centre);
  } else if (kind == "ccd") {
    const std::string alpha = args.value("alpha").value_or("rotatable");
    double a = 0;
    if (alpha == "rotatable") a = ccd_alpha(CcdAlpha::rotatable, factors);
    else if (alpha == "face" || alpha == "face-centred" || alpha == "face-centered") a = ccd_alpha(CcdAlpha::face_centred, factors);
    else if (alpha == "spherical") a = ccd_alpha(CcdAlpha::spherical, factors);
    else if (auto v = parse_number(alpha); v && *v > 0.0 && std::isfinite(*v)) a = *v;
    else throw UsageError(fmt::format("design: --alpha '{}' is not rotatable, face, spherical or a positive number", alpha));
    d = central_composite(factors, a, centre);
  } else if (kind == "lhs") {
    if (!args.has("runs")) throw UsageError("design: lhs needs --runs");
    if (centre > 0) throw UsageError("design: a Latin hypercube takes no centre runs");
    d = latin_hypercube(factors, args.integer("runs", 0, 2, 10000), seed, args.integer("candidates", 64, 1, 100000));
  } else if (kind == "factorial") {
    const int levels = args.integer("levels", 2, 2, 9);
    if (args.has("runs")) {
      if (levels != 2) throw UsageError("design: --runs (a fractional factorial) needs two levels");
      d = fractional_factorial(factors, args.integer("runs", 0, 1, 1 << 20), centre);
    } else {
      d = full_factorial(factors, levels, centre);
    }
  } else {
    throw UsageError(fmt::format("design: unknown design kind '{}' (valid kinds: pb, bbd, ccd, lhs, factorial)", kind));
  }
  if (args.flag("randomize")) randomize_run_order(d, seed);

  // Optional actual levels.
  std::vector<FactorRange> ranges;
  if (args.has("low") || args.has("high") || args.has("names")) {
    if (!args.has("low") || !args.has("high") || !args.has("names"))
      throw UsageError("design: actual levels need all of --names, --low and --high");
    const auto names = cli::split_list(args.required("names"));
    const auto low = cli::parse_number_list("low", args.required("low"));
    const auto high = cli::parse_number_list("high", args.required("high"));
    if (names.size() != static_cast<std::size_t>(factors) || low.size() != names.size() || high.size() != names.size())
      throw UsageError(fmt::format("design: --names, --low and --high need {} entries each", factors));
    for (std::size_t f = 0; f < names.size(); ++f) ranges.push_back(FactorRange{names[f], low[f], high[f]});
    validate_factors(ranges);
    for (const auto& r : ranges)
      for (int i = 1; i <= factors; ++i)
        if (r.name == fmt::format("x{}", i) || r.name == "run" || r.name == "std_order")
          throw UsageError(fmt::format("design: factor name '{}' clashes with a column of the design file", r.name));
  }
  const Eigen::MatrixXd actual = ranges.empty() ? Eigen::MatrixXd() : coded_to_actual(d.coded, ranges);

  std::vector<std::string> header{"run"};
  for (int f = 1; f <= factors; ++f) header.push_back(fmt::format("x{}", f));
  const bool dummies = args.flag("dummies");
  if (dummies)
    for (Eigen::Index c = 0; c < d.dummy.cols(); ++c) header.push_back(fmt::format("d{}", c + 1));
  const bool randomized = args.flag("randomize");
  if (randomized) header.push_back("std_order");
  for (const auto& r : ranges) header.push_back(r.name);

  std::vector<std::vector<std::string>> rows;
  for (Eigen::Index r = 0; r < d.runs(); ++r) {
    std::vector<std::string> row{std::to_string(r + 1)};
    for (Eigen::Index f = 0; f < d.factors(); ++f) row.push_back(format_number(d.coded(r, f)));
    if (dummies)
      for (Eigen::Index c = 0; c < d.dummy.cols(); ++c) row.push_back(format_number(d.dummy(r, c)));
    if (randomized) row.push_back(std::to_string(d.standard_order[static_cast<std::size_t>(r)]));
    for (Eigen::Index f = 0; f < actual.cols(); ++f) row.push_back(format_level(actual(r, f)));
    rows.push_back(std::move(row));
  }

  std::string summary = fmt::format("{}: {} runs", d.description, d.runs());
  for (const auto& g : d.generators) summary += "; " + g;
  if (const auto out = args.value("csv")) {
    write_csv(*out, header, rows);
    fmt::print("{}\nwrote {}\n", summary, *out);
  } else {
    fmt::print("{}", to_csv(header, rows));
    fmt::print(stderr, "{}\n", summary);
  }
  return 0;
}

}  // namespace tilth::calibration::verbs
