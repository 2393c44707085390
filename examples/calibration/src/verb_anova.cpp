// SPDX-License-Identifier: MIT
// tilth-calibrate anova --data DATA.csv --factors G,C,E,A --response Y --model MODEL [--coding coded|actual]
//                       [--low ... --high ... | --levels LEVELS.csv] [--reduce] [--plots DIR] --json OUT.json

#include <fmt/format.h>

#include <cstdio>
#include <optional>

#include "cli.hpp"
#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/model_json.hpp"
#include "tilth_calibrate/plots.hpp"
#include "tilth_calibrate/report.hpp"
#include "verbs.hpp"

namespace tilth::calibration::verbs {
namespace {

// Low/high levels from a factor-level table such as the paper's table4_factor_levels.csv.
std::vector<FactorRange> ranges_from_level_table(const std::string& file, const std::vector<std::string>& names) {
  const CsvTable table = read_csv(file);
  auto pick = [&](std::initializer_list<std::string_view> options) {
    for (auto o : options)
      if (auto c = table.find_column(o)) return *c;
    std::string list;
    for (auto o : options) {
      if (!list.empty()) list += " or ";
      list += o;
    }
    return table.column(list);  // throws, naming the file and its columns
  };
  const std::size_t name_col = pick({"symbol", "name", "factor"});
  const std::size_t low_col = pick({"low_level", "low"});
  const std::size_t high_col = pick({"high_level", "high"});
  std::vector<FactorRange> ranges;
  for (const auto& n : names) {
    std::optional<std::size_t> row;
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      if (table.rows[r][name_col] != n) continue;
      // Two rows for one factor: which levels are meant is not for the program to guess.
      if (row) throw InputError(fmt::format("{}: factor '{}' has two rows (lines {} and {})", file, n, *row + 2, r + 2));
      row = r;
    }
    if (!row) throw InputError(fmt::format("{}: no row for factor '{}'", file, n));
    ranges.push_back(FactorRange{n, table.number(*row, low_col), table.number(*row, high_col)});
  }
  return ranges;
}

}  // namespace

int anova(Arguments raw) {
  using cli::UsageError;
  const cli::Arguments args(
      "anova", raw,
      {{"data", true, "CSV with one column per factor and the response (required)"},
       {"factors", true, "factor columns, comma list, e.g. G,C,E,A (required)"},
       {"response", true, "response column (required)"},
       {"model", true, "linear, 2fi, quadratic, cubic or \"terms:G,C,GC,G2,...\" (default linear)"},
       {"coding", true, "coded (default) or actual: the units of the Type III sums of squares"},
       {"low", true, "actual levels coded -1, comma list in --factors order (default: data minimum)"},
       {"high", true, "actual levels coded +1, comma list in --factors order (default: data maximum)"},
       {"levels", true, "CSV of factor levels (symbol, low_level, high_level) instead of --low/--high"},
       {"reduce", false, "backward reduction by p-value keeping hierarchy (Design-Expert style)"},
       {"alpha-out", true, "p-value above which --reduce removes a term (default 0.1)"},
       {"plots", true, "directory for the figures (Pareto, surfaces, contours, residuals)"},
       {"plot-format", true, "svg (default) or png"},
       {"hold", true, "where other factors sit in surface plots, e.g. E=0.45,A=0.65 (default: centre)"},
       {"json", true, "write the model and its ANOVA as JSON"},
       {"quiet", false, "do not print the tables"}});
  if (args.help_requested()) {
    fmt::print("usage: tilth-calibrate anova --data DATA.csv --factors G,C,E,A --response Y --model MODEL --json OUT.json\n{}",
               args.option_help());
    return 0;
  }
  const std::string data_file = args.required("data");
  const std::vector<std::string> names = cli::split_list(args.required("factors"));
  const std::string response = args.required("response");
  const std::string model_spec = args.value("model").value_or("linear");
  const std::string coding_text = args.value("coding").value_or("coded");
  if (coding_text != "coded" && coding_text != "actual")
    throw UsageError(fmt::format("anova: --coding must be coded or actual, not '{}'", coding_text));
  const Coding coding = coding_text == "coded" ? Coding::coded : Coding::actual;
  if (args.has("alpha-out") && !args.flag("reduce")) throw UsageError("anova: --alpha-out needs --reduce");
  const double alpha_out = args.number("alpha-out", 0.1);
  if (!(alpha_out > 0.0 && alpha_out < 1.0)) throw UsageError(fmt::format("anova: --alpha-out must be in (0, 1), not {}", alpha_out));
  if ((args.has("low") || args.has("high")) && args.has("levels"))
    throw UsageError("anova: give --low/--high or --levels, not both");
  if (args.has("low") != args.has("high")) throw UsageError("anova: --low and --high go together");
  // The figures' options, checked before any fit or output rather than after the tables.
  for (const char* option : {"hold", "plot-format"})
    if (args.has(option) && !args.has("plots")) throw UsageError(fmt::format("anova: --{} applies to the figures: give --plots DIR", option));
  const std::string plot_format = args.value("plot-format").value_or("svg");
  if (plot_format != "svg" && plot_format != "png")
    throw UsageError(fmt::format("anova: --plot-format must be svg or png, not '{}'", plot_format));

  {
    // Names first, so that a bad name is reported as such rather than as a missing column.
    std::vector<FactorRange> named;
    for (const auto& n : names) named.push_back(FactorRange{n, 0.0, 1.0});
    validate_factors(named);
  }
  const CsvTable table = read_csv(data_file);
  if (table.rows.empty()) throw InputError(fmt::format("{}: no data rows", data_file));
  Eigen::MatrixXd actual(static_cast<Eigen::Index>(table.rows.size()), static_cast<Eigen::Index>(names.size()));
  for (std::size_t f = 0; f < names.size(); ++f) {
    if (names[f] == response) throw UsageError(fmt::format("anova: '{}' is both a factor and the response", response));
    const std::size_t c = table.column(names[f]);
    for (std::size_t r = 0; r < table.rows.size(); ++r)
      actual(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(f)) = table.number(r, c);
  }
  const std::vector<double> y_values = table.numeric_column(response);
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(y_values.data(), static_cast<Eigen::Index>(y_values.size()));

  std::vector<FactorRange> ranges;
  if (args.has("low")) {
    const auto low = cli::parse_number_list("low", args.required("low"));
    const auto high = cli::parse_number_list("high", args.required("high"));
    if (low.size() != names.size() || high.size() != names.size())
      throw UsageError(fmt::format("anova: --low and --high need {} values each (one per factor in --factors)", names.size()));
    for (std::size_t f = 0; f < names.size(); ++f) ranges.push_back(FactorRange{names[f], low[f], high[f]});
  } else if (args.has("levels")) {
    ranges = ranges_from_level_table(args.required("levels"), names);
  } else {
    ranges = ranges_from_data(names, actual);
  }
  validate_factors(ranges);
  const std::vector<Term> terms = model_terms(model_spec, names);
  std::vector<double> hold_coded;
  if (const auto hold = args.value("hold")) {
    PolynomialModel factors_only;  // --hold needs the factors' ranges alone
    factors_only.factors = ranges;
    hold_coded = cli::parse_assignments_coded("hold", *hold, factors_only);
  }

  ReducedFit reduced;
  if (args.flag("reduce")) {
    reduced = reduce_backward(ranges, terms, actual, y, response, coding, alpha_out);
  } else {
    reduced.fit = fit_model(ranges, terms, actual, y, response, coding);
  }
  const ModelFit& fit = reduced.fit;

  if (!args.flag("quiet")) {
    fmt::print("{}\n{}", format_anova(fit), format_coefficients(fit));
    if (!reduced.removed.empty()) {
      fmt::print("\nbackward reduction (alpha out {}):\n", reduced.alpha_out);
      for (const auto& s : reduced.removed) fmt::print("  removed {} (p = {})\n", s.term, format_p_value(s.p));
    }
  }
  if (const auto out = args.value("json")) {
    json::Value doc = args.flag("reduce") ? reduced_fit_to_json(reduced) : model_fit_to_json(fit);
    doc.set("data", data_file);
    doc.set("model_spec", model_spec);
    json::write_file(*out, doc);
    if (!args.flag("quiet")) fmt::print("wrote {}\n", *out);
  }
  if (const auto dir = args.value("plots")) {
    PlotOptions options;
    options.directory = *dir;
    options.format = plot_format;
    options.gnuplot = default_gnuplot();
    options.hold_coded = hold_coded;
    const PlotOutput plots = write_all_plots(fit, options);
    for (const auto& m : plots.messages) fmt::print(stderr, "tilth-calibrate anova: {}\n", m);
    if (!args.flag("quiet")) fmt::print("plots: {} images, {} files in {}\n", plots.images.size(), plots.files.size(), *dir);
  }
  return 0;
}

}  // namespace tilth::calibration::verbs
