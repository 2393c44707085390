// SPDX-License-Identifier: MIT
// tilth-calibrate relative-error --data RUNS.csv --response COLUMN --measured VALUE [--csv OUT.csv]
// Eq. 1 of the seed paper, signed: (simulated - measured) / measured * 100.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "cli.hpp"
#include "tilth_calibrate/anova.hpp"
#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/errors.hpp"
#include "verbs.hpp"

namespace tilth::calibration::verbs {

int relative_error(Arguments raw) {
  using cli::UsageError;
  const cli::Arguments args("relative-error", raw,
                            {{"data", true, "CSV of runs (required)"},
                             {"response", true, "column of simulated values (required)"},
                             {"measured", true, "the measured (physical) value (required)"},
                             {"csv", true, "write the runs with a relative_error_pct column"}});
  if (args.help_requested()) {
    fmt::print("usage: tilth-calibrate relative-error --data RUNS.csv --response COLUMN --measured VALUE [--csv OUT.csv]\n{}",
               args.option_help());
    return 0;
  }
  const std::string data = args.required("data");
  const std::string response = args.required("response");
  if (!args.has("measured")) throw UsageError("relative-error: option --measured is required");
  const double measured = *args.optional_number("measured");
  if (measured == 0.0) throw UsageError("relative-error: --measured is 0, so a relative error is undefined");
  // A subnormal value (1e-320) is all but 0: dividing by it overflows to inf %.
  if (!std::isnormal(measured))
    throw UsageError(fmt::format("relative-error: --measured {} is too close to 0 for a relative error (it would not be finite)", measured));

  const CsvTable table = read_csv(data);
  const std::vector<double> values = table.numeric_column(response);
  if (values.empty()) throw InputError(fmt::format("{}: no data rows (a header only): nothing to compare with the measured {}", data, measured));
  const auto run_col = table.find_column("run");
  std::vector<double> errors;
  for (std::size_t r = 0; r < values.size(); ++r) {
    errors.push_back(relative_error_percent(values[r], measured));
    // A normal but tiny --measured (1e-306) still overflows against an ordinary response.
    if (!std::isfinite(errors[r]))
      throw UsageError(fmt::format("relative-error: --measured {} is too small beside {} = {} ({}:{}): the relative error is not finite",
                                   measured, response, format_number(values[r]), data, table.line_numbers[r]));
  }
  std::size_t best = 0;
  const std::size_t width = std::max<std::size_t>(16, response.size() + 2);
  fmt::print("{:>6}{:>{}}{:>22}\n", "run", response, width, "relative error (%)");
  for (std::size_t r = 0; r < values.size(); ++r) {
    if (std::abs(errors[r]) < std::abs(errors[best])) best = r;
    fmt::print("{:>6}{:>{}}{:>22.2f}\n", run_col ? table.rows[r][*run_col] : std::to_string(r + 1),
               format_number(values[r]), width, errors[r]);
  }
  const auto run_name = [&](std::size_t r) { return run_col ? table.rows[r][*run_col] : std::to_string(r + 1); };
  fmt::print("closest to the measured {}: run {} ({:+.2f} %)\n", measured, run_name(best), errors[best]);
  // Where the response crosses the measured value between runs next to each other on the path:
  // the interval the next design should hold. None: the path stays on one side of it.
  std::vector<std::string> crossings;
  for (std::size_t r = 0; r + 1 < errors.size(); ++r)
    if ((errors[r] < 0.0 && errors[r + 1] > 0.0) || (errors[r] > 0.0 && errors[r + 1] < 0.0))
      crossings.push_back(fmt::format("runs {} and {}", run_name(r), run_name(r + 1)));
  const bool hit = std::any_of(errors.begin(), errors.end(), [](double e) { return e == 0.0; });
  if (!crossings.empty()) {
    std::string list;
    for (const auto& c : crossings) list += (list.empty() ? "" : "; ") + c;
    fmt::print("the response crosses the measured value between {}: they bracket it\n", list);
  } else if (!hit) {
    fmt::print("every run is {} the measured value: the runs do not bracket it (extend the path, or move the design's box)\n",
               errors[best] > 0.0 ? "above" : "below");
  }
  if (const auto out = args.value("csv")) {
    std::error_code same_error;
    if (std::filesystem::equivalent(*out, data, same_error))
      throw UsageError(fmt::format("relative-error: --csv {} is the --data file: give another file, so that the runs are not overwritten", *out));
    std::vector<std::string> header = table.header;
    std::vector<std::vector<std::string>> rows = table.rows;
    const auto existing = table.find_column("relative_error_pct");  // rewrite it rather than add a twin
    if (!existing) header.push_back("relative_error_pct");
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (existing) rows[r][*existing] = format_number(errors[r]);
      else rows[r].push_back(format_number(errors[r]));
    }
    write_csv(*out, header, rows);
    fmt::print("wrote {}\n", *out);
  }
  return 0;
}

}  // namespace tilth::calibration::verbs
