// SPDX-License-Identifier: MIT
// tilth-calibrate steepest --model MODEL.json --step S [--runs N] [--factors G,C,...] [--from G=...]
//                          [--rule proportional|sign] [--descent] --json PATH.json [--csv PATH.csv]

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cli.hpp"
#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/json.hpp"
#include "tilth_calibrate/model_json.hpp"
#include "tilth_calibrate/report.hpp"
#include "tilth_calibrate/steepest.hpp"
#include "verbs.hpp"

namespace tilth::calibration::verbs {

int steepest(Arguments raw) {
  using cli::UsageError;
  const cli::Arguments args(
      "steepest", raw,
      {{"model", true, "model JSON written by anova (required)"},
       {"step", true, "coded units per run for the factor with the largest coefficient (required)"},
       {"runs", true, "points on the path including the start (default 5)"},
       {"factors", true, "factors that move, comma list (default all); the others stay at --from or the centre"},
       {"from", true, "start point in actual units, e.g. G=0.2,C=0.02 (default: the centre)"},
       {"rule", true, "proportional (default: Box-Wilson) or sign (each factor moves --step)"},
       {"descent", false, "follow the path of steepest descent"},
       {"json", true, "write the path as JSON"},
       {"csv", true, "write the path as CSV (a run list for the next simulations)"}});
  if (args.help_requested()) {
    fmt::print("usage: tilth-calibrate steepest --model MODEL.json --step S --json PATH.json\n{}", args.option_help());
    return 0;
  }
  const std::string model_file = args.required("model");
  const PolynomialModel model = polynomial_from_json(json::read_file(model_file), model_file);

  SteepestOptions options;
  if (!args.has("step")) throw UsageError("steepest: option --step is required");
  options.step = *args.optional_number("step");
  if (!(options.step > 0.0) || !std::isfinite(options.step))
    throw UsageError(fmt::format("steepest: --step must be a positive number of coded units, not {}", options.step));
  options.runs = args.integer("runs", 5, 2, 1000);
  options.ascent = !args.flag("descent");
  const std::string rule = args.value("rule").value_or("proportional");
  if (rule == "proportional") options.rule = StepRule::proportional;
  else if (rule == "sign") options.rule = StepRule::sign;
  else throw UsageError(fmt::format("steepest: --rule must be proportional or sign, not '{}'", rule));
  if (const auto moving = args.value("factors")) {
    for (const auto& name : cli::split_list(*moving)) {
      std::size_t index = 0;
      try {
        index = model.factor_index(name);
      } catch (const InputError& e) {
        throw UsageError(fmt::format("steepest: --factors: {}", e.what()));
      }
      if (std::find(options.moving.begin(), options.moving.end(), index) != options.moving.end())
        throw UsageError(fmt::format("steepest: --factors: '{}' is listed twice", name));
      options.moving.push_back(index);
    }
  }
  if (const auto from = args.value("from")) options.start_coded = cli::parse_assignments_coded("from", *from, model);

  const SteepestPath path = steepest_path(model, options);
  fmt::print("{}", format_steepest_path(model, path));

  auto by_name = [&](const std::vector<double>& values) {
    json::Value v = json::Value::object();
    for (std::size_t f = 0; f < model.factor_count(); ++f) v.set(model.factors[f].name, values[f]);
    return v;
  };
  if (const auto out = args.value("json")) {
    json::Value doc = json::Value::object();
    doc.set("model", model_file);
    doc.set("response", model.response);
    doc.set("direction", options.ascent ? "ascent" : "descent");
    doc.set("rule", rule);
    doc.set("description", path.rule);
    doc.set("first_order", path.first_order);
    doc.set("key_factor", model.factors[path.key_factor].name);
    doc.set("gradient_coded", by_name(path.gradient_coded));
    doc.set("step_coded", by_name(path.step_coded));
    std::vector<double> step_actual(model.factor_count());
    for (std::size_t f = 0; f < model.factor_count(); ++f) step_actual[f] = path.step_coded[f] * model.factors[f].half_range();
    doc.set("step_actual", by_name(step_actual));
    json::Value points = json::Value::array();
    for (const auto& p : path.points) {
      json::Value pv = json::Value::object();
      pv.set("run", p.run);
      pv.set("coded", by_name(p.coded));
      pv.set("actual", by_name(p.actual));
      pv.set("predicted", p.predicted);
      pv.set("outside_box", p.outside_box);
      points.push_back(std::move(pv));
    }
    doc.set("points", std::move(points));
    json::write_file(*out, doc);
    fmt::print("wrote {}\n", *out);
  }
  if (const auto out = args.value("csv")) {
    std::vector<std::string> header{"run"};
    for (const auto& f : model.factors) header.push_back(f.name);
    header.push_back("predicted");
    std::vector<std::vector<std::string>> rows;
    for (const auto& p : path.points) {
      std::vector<std::string> row{std::to_string(p.run)};
      for (double a : p.actual) row.push_back(format_level(a));
      row.push_back(format_number(p.predicted));
      rows.push_back(std::move(row));
    }
    write_csv(*out, header, rows);
    fmt::print("wrote {}\n", *out);
  }
  return 0;
}

}  // namespace tilth::calibration::verbs
