// SPDX-License-Identifier: MIT
// tilth-calibrate optimize --model MODEL.json --target T [--reference G=...,C=...] [--samples N] [--seed S]
//                          [--limits LOW,HIGH] --json OPT.json

#include <fmt/format.h>

#include <cmath>

#include "cli.hpp"
#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/json.hpp"
#include "tilth_calibrate/model_json.hpp"
#include "tilth_calibrate/optimize.hpp"
#include "tilth_calibrate/report.hpp"
#include "verbs.hpp"

namespace tilth::calibration::verbs {

int optimize(Arguments raw) {
  using cli::UsageError;
  const cli::Arguments args(
      "optimize", raw,
      {{"model", true, "model JSON written by anova (required)"},
       {"target", true, "target value of the response (required)"},
       {"reference", true, "reference point in actual units, e.g. G=0.4,C=0.04 (default: the design centre); the choice is the "
                         "solution nearest to it (one outside the box is warned about)"},
       {"samples", true, "points of the solution set to report (default 20)"},
       {"seed", true, "seed for the sample's starting points (default 1)"},
       {"limits", true, "desirability limits LOW,HIGH (default: the observed response range)"},
       {"json", true, "write the result as JSON"}});
  if (args.help_requested()) {
    fmt::print("usage: tilth-calibrate optimize --model MODEL.json --target T [--reference G=...] --json OPT.json\n{}",
               args.option_help());
    return 0;
  }
  const std::string model_file = args.required("model");
  if (!args.has("target")) throw UsageError("optimize: option --target is required");
  const PolynomialModel model = polynomial_from_json(json::read_file(model_file), model_file);

  OptimizeOptions options;
  options.target = *args.optional_number("target");
  options.samples = args.integer("samples", 20, 0, 10000);
  options.seed = args.seed("seed", 1);
  if (const auto ref = args.value("reference")) {
    options.reference_coded = cli::parse_assignments_coded("reference", *ref, model);
    // Outside the box is allowed (the choice is then the solution inside it nearest to the
    // reference), but it is more often a slip (G=5 for G=0.5), and the model's value printed
    // there is an extrapolation: said, with the box.
    for (std::size_t f = 0; f < model.factor_count(); ++f)
      if (std::abs(options.reference_coded[f]) > 1.0 + 1e-9) {
        const FactorRange& range = model.factors[f];
        fmt::print(stderr,
                   "tilth-calibrate optimize: warning: --reference {}={} lies outside the model's box ({} {} .. {}): the model is "
                   "extrapolated there, and the choice is the solution inside the box nearest to it\n",
                   range.name, format_level(range.to_actual(options.reference_coded[f])), range.name, format_level(range.low),
                   format_level(range.high));
      }
  }
  if (const auto limits = args.value("limits")) {
    const auto l = cli::parse_number_list("limits", *limits);
    if (l.size() != 2) throw UsageError("optimize: --limits needs two numbers, LOW,HIGH");
    options.lower = l[0];
    options.upper = l[1];
  }

  const OptimizeResult result = optimize_to_target(model, options);
  fmt::print("{}", format_optimum(model, result));

  if (const auto out = args.value("json")) {
    auto by_name = [&](const std::vector<double>& values) {
      json::Value v = json::Value::object();
      for (std::size_t f = 0; f < model.factor_count(); ++f) v.set(model.factors[f].name, values[f]);
      return v;
    };
    auto point = [&](const SolutionPoint& p) {
      json::Value v = json::Value::object();
      v.set("actual", by_name(p.actual));
      v.set("coded", by_name(p.coded));
      v.set("predicted", p.predicted);
      v.set("deviation_from_target", p.predicted - options.target);
      v.set("desirability", p.desirability);
      v.set("distance_to_reference_coded", p.distance_to_reference);
      return v;
    };
    json::Value doc = json::Value::object();
    doc.set("model", model_file);
    doc.set("response", model.response);
    doc.set("target", options.target);
    json::Value d = json::Value::object();
    d.set("lower", result.desirability.lower);
    d.set("target", result.desirability.target);
    d.set("upper", result.desirability.upper);
    doc.set("desirability_limits", std::move(d));
    doc.set("attainable", result.attainable);
    json::Value range = json::Value::array();
    range.push_back(result.box_min);
    range.push_back(result.box_max);
    doc.set("response_range_in_box", std::move(range));
    doc.set("box_min_point", point(result.box_min_point));
    doc.set("box_max_point", point(result.box_max_point));
    json::Value reference = point(result.reference);
    reference.set("on_target", std::abs(result.reference.predicted - options.target) <=
                                   options.tolerance * std::max(1.0, std::abs(options.target)));
    doc.set("reference", std::move(reference));
    doc.set("rule", result.rule);
    doc.set("choice", point(result.choice));
    doc.set("solution_set_dimension", static_cast<double>(result.solution_set_dimension));
    doc.set("target_at_range_end", result.target_at_range_end);
    if (result.target_at_range_end) doc.set("extreme_on_boundary", result.extreme_on_boundary);
    if (!result.samples_note.empty()) doc.set("samples_note", result.samples_note);
    json::Value samples = json::Value::array();
    for (const auto& s : result.samples) samples.push_back(point(s));
    doc.set("samples", std::move(samples));
    doc.set("seed", options.seed);
    json::write_file(*out, doc);
    fmt::print("wrote {}\n", *out);
  }
  return 0;
}

}  // namespace tilth::calibration::verbs
