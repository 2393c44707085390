// SPDX-License-Identifier: MIT
#include "driver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>

#include "tilth_calibrate/anova.hpp"
#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/document.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/optimize.hpp"
#include "tilth_calibrate/plots.hpp"
#include "tilth_calibrate/report.hpp"
#include "tilth_calibrate/steepest.hpp"

namespace tilth::calibration::campaign {
namespace ex = tilth::experiments;
namespace fs = std::filesystem;
namespace {

using Report = ReportDocument;

std::string num(double x, int digits = 4) {
  if (!std::isfinite(x)) return "";
  return fmt::format("{:.{}g}", x, digits);
}

// A relative error in per cent, or why there is none (a measured value of 0).
std::string error_percent(double simulated, double measured) {
  return measured == 0.0 ? "undefined (measured 0)" : num(relative_error_percent(simulated, measured), 4);
}

// The verification's verdict on a simulated mean against the measurement: the difference in
// standard errors (agreement()), |z| <= 2 as agreement.
std::string agreement_verdict(double simulated_mean, double simulated_sd, std::size_t runs, const Verification& check) {
  if (!std::isfinite(check.measured_sd)) return "no measured sd";
  const Agreement a = agreement(simulated_mean, simulated_sd, static_cast<int>(runs), check.measured, check.measured_sd, check.measured_n);
  if (!std::isfinite(a.z)) return "undefined (no scatter)";
  return fmt::format("{:+.2f} se: {}{}", a.z, std::abs(a.z) <= 2.0 ? "agrees" : "disagrees",
                     a.simulated_sd_assumed ? " (one run: its scatter taken as the measured sd)" : "");
}

// The seed paper's name for a table or figure, for its own campaign (paper_data) only.
std::string paper_label(const Campaign& c, const std::string& label) { return c.paper_data ? " (" + label + ")" : ""; }

// A factor level as a run parameter: 10 significant digits, so a step of 0.15 stays 0.35.
std::string level(double x) { return format_level(x); }

std::vector<FactorRange> ranges_of(const std::vector<const Factor*>& factors) {
  std::vector<FactorRange> r;
  for (const auto* f : factors) r.push_back({f->symbol, f->low, f->high});
  return r;
}

double clip(const Factor& f, double x) { return std::clamp(x, f.valid_min, f.valid_max); }

// Seeds: one block of 1000 per stage, so adding a run to one stage changes no other's seeds.
std::uint64_t seed_of(const Campaign& c, int stage, std::size_t run) { return c.seed + 1000u * static_cast<std::uint64_t>(stage) + run; }

double response_of(const ex::ObservableRecord& record, const std::string& observable, const std::string& label) {
  const auto* o = record.find(observable);
  if (!o || !std::isfinite(o->estimate.value))
    throw CampaignError(fmt::format("{}: the run measured no {}", label, observable));
  // A response surface needs values: a censored one (> its bound) cannot stand in for one.
  if (o->estimate.lower_bound)
    throw CampaignError(fmt::format("{}: the run reached its limit: {} > {} (a lower bound, not a value); narrow the factor ranges or raise "
                                    "the experiment's limit", label, observable, o->estimate.value));
  return o->estimate.value;
}

// Runs that met their experiment's time limit before its end state (a funnel still
// discharging, a pile still moving) are measured as they stood; the report names them, so a
// reader sees which responses are not of a finished experiment.
void note_unfinished(Report& report, const std::vector<ex::ObservableRecord>& records, const std::vector<RunRequest>& requests) {
  std::string list;
  for (std::size_t i = 0; i < records.size(); ++i)
    if (records[i].run && records[i].run->stop_reason == "max_time")
      list += fmt::format("{}{} ({} spheres in the scene at {:.3g} s)", list.empty() ? "" : ", ", requests[i].label, records[i].run->particles,
                          records[i].run->simulated_time);
  if (!list.empty())
    report.paragraph("Stopped at the experiment's time limit (`max_time`) before its end state and measured as they stood: " + list + ".");
}

// The request for a point: the experiment's fixed settings, then the factor values.
RunRequest request_at(const Campaign& c, const std::string& experiment, const std::vector<std::pair<const Factor*, double>>& values,
                      std::string label, std::uint64_t seed) {
  RunRequest r;
  r.experiment = experiment;
  r.parameters = c.settings_for(experiment);
  for (const auto& [f, v] : values) r.parameters.emplace_back(f->parameter, level(v));
  r.label = std::move(label);
  r.seed = seed;
  return r;
}

void anova_table(Report& report, const ModelFit& fit) {
  std::vector<std::vector<std::string>> rows;
  const auto add = [&](const std::string& name, const AnovaLine& a) {
    rows.push_back({name, num(a.ss, 5), num(a.df, 3), num(a.ms, 5), num(a.f, 5), std::isfinite(a.p) ? format_p_value(a.p) : ""});
  };
  add("Model", fit.model);
  for (const auto& t : fit.terms)
    if (!t.term.is_intercept()) add(t.name, t.anova);
  add("Residual", fit.residual);
  if (fit.lack_of_fit) add("Lack of fit", *fit.lack_of_fit);
  if (fit.pure_error) add("Pure error", *fit.pure_error);
  add("Cor total", fit.cor_total);
  report.table({"Source", "Sum of squares", "df", "Mean square", "F", "p"}, rows);
  report.paragraph(fmt::format("R² {}, adjusted R² {}, predicted R² {}, adequate precision {}, std. dev. {}, C.V. {} %.",
                               num(fit.r2), num(fit.adj_r2), num(fit.pred_r2), num(fit.adeq_precision), num(fit.std_dev),
                               num(fit.cv_percent)));
  for (const auto& note : fit.notes) report.paragraph("Note: " + note);
}

void add_figures(Report& report, const fs::path& out, const PlotOutput& plots, const std::string& what) {
  for (const auto& image : plots.images) {
    // "surface_G_C" -> "surface G-C": the file names say which figure and which factor pair.
    std::string name = image.stem().string();
    const auto first = name.find('_');
    if (first != std::string::npos) {
      name[first] = ' ';
      std::replace(name.begin(), name.end(), '_', '-');
    }
    report.figure(fs::relative(image, out).generic_string(), fmt::format("{}: {}", what, name));
  }
  if (!plots.gnuplot_found)
    report.paragraph("gnuplot was not found, so the figures are left as data and scripts in " +
                     fs::relative(plots.files.empty() ? out : plots.files.front().parent_path(), out).generic_string());
}

std::optional<CsvTable> paper_table(const Campaign& c, const char* name) {
  if (!c.paper_data || !fs::exists(*c.paper_data / name)) return std::nullopt;
  return read_csv(*c.paper_data / name);
}

}  // namespace

fs::path run_campaign(const Campaign& c, Runner& runner, ProgressDisplay& display, const DriverOptions& options) {
  const fs::path& out = options.out;
  // What an earlier run wrote here describes that run (another campaign file, or one stopped at
  // another stage or by a failure): removed, and written again from the store as each stage is
  // reached, so the folder never shows one run's tables beside another's report.
  for (const char* earlier : {"report.md", "report.html", "runs.csv"}) fs::remove(out / earlier);
  for (const char* earlier : {"tables", "figures"}) fs::remove_all(out / earlier);
  fs::create_directories(out / "figures");
  fs::create_directories(out / "tables");
  Report report;
  const Target& target = c.target;
  report.paragraph(c.description);
  report.paragraph(fmt::format("Target: {} of {} = {} {} (sd {}, {}), from {}.", target.observable, target.experiment,
                               num(target.value, 6), target.unit, num(target.sd), target.sd_source,
                               c.measurements.filename().string()));
  for (const auto& note : c.input_notes) report.paragraph("Note: " + note + ".");
  {
    std::vector<std::vector<std::string>> rows;
    for (const auto& [experiment, settings] : c.settings) {
      std::string text;
      for (const auto& [k, v] : settings) text += (text.empty() ? "" : ", ") + k + " = " + v;
      rows.push_back({experiment, text});
    }
    report.heading(2, "Simulation settings");
    report.table({"Experiment", "Fixed parameters"}, rows);
  }

  // ---------------- 1. Plackett-Burman screening ----------------
  std::vector<const Factor*> all;
  for (const auto& f : c.factors) all.push_back(&f);
  const auto all_ranges = ranges_of(all);
  std::vector<std::string> names;
  for (const auto* f : all) names.push_back(f->symbol);
  const Design pb = with_centre_points(plackett_burman(static_cast<int>(all.size()), c.screening_runs, 0), c.screening_centre);
  const Eigen::MatrixXd pb_actual = coded_to_actual(pb.coded, all_ranges);
  std::vector<RunRequest> requests;
  for (Eigen::Index i = 0; i < pb_actual.rows(); ++i) {
    std::vector<std::pair<const Factor*, double>> values;
    for (std::size_t j = 0; j < all.size(); ++j) values.emplace_back(all[j], pb_actual(i, static_cast<Eigen::Index>(j)));
    requests.push_back(request_at(c, target.experiment, values, fmt::format("screening run {}", i + 1), seed_of(c, 1, static_cast<std::size_t>(i))));
  }
  const auto pb_records = runner.run("screening", requests);
  Eigen::VectorXd pb_y(pb_actual.rows());
  for (Eigen::Index i = 0; i < pb_y.size(); ++i)
    pb_y(i) = response_of(pb_records[static_cast<std::size_t>(i)], target.observable, requests[static_cast<std::size_t>(i)].label);
  const ModelFit pb_fit = fit_model(all_ranges, model_terms("linear", names), pb_actual, pb_y, target.observable);

  report.heading(2, "1. Plackett–Burman screening");
  // Pure error needs two or more replicated centre runs; one (or none) gives no scatter to measure.
  report.paragraph(c.screening_centre >= 2
                       ? fmt::format("{}; {} centre runs with seeds of their own, so pure error is the scatter between seeds.",
                                     pb.description, c.screening_centre)
                       : fmt::format("{}; {} centre run{}: too few to measure the scatter between seeds, so pure error and lack "
                                     "of fit are not separated.",
                                     pb.description, c.screening_centre, c.screening_centre == 1 ? "" : "s"));
  {
    std::vector<std::string> header = {"Run", "Seed"};
    for (const auto& n : names) header.push_back(n);
    header.push_back(target.observable + " (" + target.unit + ")");
    std::vector<std::vector<std::string>> rows;
    for (Eigen::Index i = 0; i < pb_actual.rows(); ++i) {
      std::vector<std::string> row = {std::to_string(i + 1), std::to_string(requests[static_cast<std::size_t>(i)].seed)};
      for (Eigen::Index j = 0; j < pb_actual.cols(); ++j) row.push_back(level(pb_actual(i, j)));
      row.push_back(num(pb_y(i), 5));
      rows.push_back(row);
    }
    report.table(header, rows);
    write_csv(out / "tables" / "screening.csv", header, rows);
    note_unfinished(report, pb_records, requests);
  }
  report.heading(3, "ANOVA of the first-order model" + paper_label(c, "Table 6"));
  anova_table(report, pb_fit);
  PlotOptions plot_options;
  plot_options.directory = out / "figures" / "screening";
  add_figures(report, out, write_pareto_chart(pb_fit, plot_options), "Pareto chart of standardised effects" + paper_label(c, "Figure 12"));

  // Which factors go on: by hand (screening.factors), else p < alpha, largest |t| first.
  std::vector<const Factor*> moving;
  std::string choice_rule;
  if (!c.steepest_factors.empty()) {
    for (const auto& s : c.steepest_factors) moving.push_back(&c.factor(s));
    choice_rule = "chosen in the campaign file (screening.factors)";
  } else {
    // By |t|; where the fit has no residual degrees of freedom (a saturated design without
    // centre points) t is undefined, and |effect| ranks alike (a Plackett-Burman design
    // estimates every effect with the same standard error).
    const bool saturated = !(pb_fit.residual.df > 0.0);
    std::vector<std::pair<double, const Factor*>> ranked;
    for (const auto* f : all) {
      const auto& t = pb_fit.term(f->symbol);
      ranked.emplace_back(std::abs(saturated ? t.coef_coded : t.t_value()), f);
    }
    std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& [t, f] : ranked)
      if (pb_fit.term(f->symbol).anova.p < c.screening_alpha && static_cast<int>(moving.size()) < c.screening_max) moving.push_back(f);
    choice_rule = fmt::format("significant at p < {} (at most {}), largest |t| first", c.screening_alpha, c.screening_max);
    // A response surface needs at least two factors (Box-Behnken three): fill up by effect size.
    const std::size_t wanted = std::min<std::size_t>(3, static_cast<std::size_t>(std::max(2, c.screening_max)));
    if (saturated)
      choice_rule = fmt::format("no residual degrees of freedom to test the effects (add centre points), so the {} largest effects", wanted);
    else if (moving.size() < wanted)
      choice_rule += fmt::format("; only {} significant, so the next largest effects were added to make {}", moving.size(), wanted);
    for (const auto& [t, f] : ranked)
      if (moving.size() < wanted && std::find(moving.begin(), moving.end(), f) == moving.end()) moving.push_back(f);
  }
  {
    std::string list;
    for (const auto* f : moving) list += (list.empty() ? "" : ", ") + f->symbol + " (" + f->parameter + ")";
    report.paragraph("Factors carried on: " + list + " — " + choice_rule + ".");
  }
  auto finish = [&](const std::string& stage) {
    if (options.stop_after != stage) return false;
    report.paragraph(fmt::format("Stopped after {} (--stop-after). Choose the factors with screening.factors in the campaign "
                                 "file and run again: the runs done so far are reused from the store.",
                                 stage));
    report.write(out, c.name);
    return true;
  };
  if (finish("screening")) return out / "report.md";

  // ---------------- 2. Steepest ascent ----------------
  const PolynomialModel pb_model = pb_fit.polynomial();
  const std::vector<double> centre(all.size(), 0.0);
  const bool ascent = pb_model.predict_coded(centre) < target.value;
  SteepestOptions so;
  so.step = c.steepest_step;
  so.runs = c.steepest_runs;
  so.ascent = ascent;
  so.rule = c.steepest_rule == "sign" ? StepRule::sign : StepRule::proportional;
  for (const auto* f : moving) so.moving.push_back(static_cast<std::size_t>(std::find(all.begin(), all.end(), f) - all.begin()));
  if (c.steepest_start == "corner") {
    // Each moving factor starts at the end of its range opposite to where the path takes it,
    // so the path crosses the screening box (Table 7 starts at G, C, E low and A high).
    const auto gradient = pb_model.gradient_coded(centre);
    so.start_coded = centre;
    for (const auto j : so.moving) so.start_coded[j] = (gradient[j] > 0) == ascent ? -1.0 : 1.0;
  }
  const SteepestPath path = steepest_path(pb_model, so);
  requests.clear();
  std::vector<std::vector<double>> path_actual;
  for (std::size_t p = 0; p < path.points.size(); ++p) {
    std::vector<double> a = path.points[p].actual;
    std::vector<std::pair<const Factor*, double>> values;
    for (std::size_t j = 0; j < all.size(); ++j) {
      a[j] = clip(*all[j], a[j]);
      values.emplace_back(all[j], a[j]);
    }
    path_actual.push_back(a);
    requests.push_back(request_at(c, target.experiment, values, fmt::format("steepest step {}", p + 1), seed_of(c, 2, p)));
  }
  // The path ends at its first failed step: a run that cannot be measured there (a funnel that
  // no longer pours, a pile that runs off the plate) has left the region the experiment can
  // measure, and the same seed fails the same way on every resume, so it is recorded as failed
  // and not rerun. So does a step whose response is missing or only a bound (a lump that has
  // not slid at the rig's largest angle): there is no value to steer by. The Box-Behnken design
  // needs a best step with a neighbour: two steps at least.
  std::vector<std::string> path_failures;
  const auto path_runs = runner.run_allowing_failures("steepest ascent", requests, path_failures);
  std::vector<ex::ObservableRecord> path_records;
  std::string path_break;
  for (std::size_t p = 0; p < path_runs.size(); ++p) {
    // The failures come in the order of the steps: the first is that of the first step without a record.
    if (!path_runs[p]) {
      path_break = path_failures.front();
      break;
    }
    const ex::Observable* o = path_runs[p]->find(target.observable);
    if (!o || !std::isfinite(o->estimate.value) || o->estimate.lower_bound) {
      path_break = fmt::format("{} ({}, seed {}): {}", requests[p].label, target.experiment, requests[p].seed,
                               o && o->estimate.lower_bound
                                   ? fmt::format("the run reached its limit: {} > {} (a lower bound, not a value)", target.observable, o->estimate.value)
                                   : fmt::format("the run measured no {}", target.observable));
      break;
    }
    path_records.push_back(*path_runs[p]);
  }
  const std::size_t path_end = path_records.size();
  const bool path_cut = path_end < path_runs.size();
  if (path_cut && path_end < 2)
    throw CampaignError(fmt::format("steepest ascent: step {} could not be measured, which leaves {} step(s) before it; the response "
                                    "surface needs two (recorded in {}; {}):\n  {}",
                                    path_end + 1, path_end, runner.store_file().string(),
                                    path_end == 0 ? "the path's first point cannot be measured: see why below"
                                                  : "a smaller steepest.step keeps the path where the experiment can measure",
                                    path_break));
  if (path_cut && c.bbd_centre_step > static_cast<int>(path_end))
    throw CampaignError(fmt::format("box_behnken.centre_step: {} asks for steepest step {}, but the path ends at step {} (step {} could not be measured):\n  {}",
                                    c.file.string(), c.bbd_centre_step, path_end, path_end + 1, path_break));
  path_actual.resize(path_end);
  requests.resize(path_end);
  std::vector<double> path_y;
  for (std::size_t p = 0; p < path_records.size(); ++p) path_y.push_back(response_of(path_records[p], target.observable, requests[p].label));
  std::size_t best = 0;
  if (c.bbd_centre_step > 0) best = static_cast<std::size_t>(c.bbd_centre_step) - 1;
  else
    for (std::size_t p = 1; p < path_y.size(); ++p)
      if (std::abs(path_y[p] - target.value) < std::abs(path_y[best] - target.value)) best = p;

  report.heading(2, "2. Steepest ascent" + paper_label(c, "Table 7"));
  report.paragraph(fmt::format("Path of the first-order model ({}; start {}); the other factors stay at their centre levels; "
                               "values are clipped to each parameter's valid range.",
                               path.rule, c.steepest_start));
  {
    std::vector<std::string> header = {"Step"};
    for (const auto* f : moving) header.push_back(f->symbol);
    header.insert(header.end(), {target.observable, "Relative error (%)"});
    std::vector<std::vector<std::string>> rows;
    for (std::size_t p = 0; p < path_y.size(); ++p) {
      std::vector<std::string> row = {std::to_string(p + 1) + (p == best ? " (best)" : "")};
      for (const auto j : so.moving) row.push_back(level(path_actual[p][j]));
      row.push_back(num(path_y[p], 5));
      row.push_back(error_percent(path_y[p], target.value));
      rows.push_back(row);
    }
    report.table(header, rows);
    write_csv(out / "tables" / "steepest.csv", header, rows);
    note_unfinished(report, path_records, requests);
    if (path_cut)
      report.paragraph(fmt::format("The path ends at step {} of {}: step {} could not be measured ({}). The later steps were not used.",
                                   path_end, path_runs.size(), path_end + 1, path_break));
  }
  if (finish("steepest")) return out / "report.md";

  // ---------------- 3. Box-Behnken around the best step ----------------
  std::vector<FactorRange> box;
  for (const auto j : so.moving) {
    const auto& f = *all[j];
    const std::size_t n = path_actual.size();
    const double at = path_actual[best][j];
    double lo = best > 0 ? path_actual[best - 1][j] : 2 * at - path_actual[std::min(best + 1, n - 1)][j];
    // Past the last step: as far again as the step before, unless the path was cut there (the
    // next step failed): then half as far, short of the point that could not be measured.
    double hi = best + 1 < n ? path_actual[best + 1][j] : at + (path_cut ? 0.5 : 1.0) * (at - path_actual[best - 1][j]);
    if (lo > hi) std::swap(lo, hi);
    lo = clip(f, lo);
    hi = clip(f, hi);
    // A factor the path hardly moved still needs a range to be a factor of the design.
    if (hi - lo < 1e-3 * (f.high - f.low)) {
      lo = clip(f, at - 0.25 * (f.high - f.low));
      hi = clip(f, at + 0.25 * (f.high - f.low));
    }
    box.push_back({f.symbol, lo, hi});
  }
  const int k = static_cast<int>(box.size());
  const Design bbd = k >= 3 ? box_behnken(k, c.bbd_centre) : central_composite(k, 1.0, c.bbd_centre);
  const Eigen::MatrixXd bbd_actual = coded_to_actual(bbd.coded, box);
  requests.clear();
  for (Eigen::Index i = 0; i < bbd_actual.rows(); ++i) {
    // Moving factors come in so.moving order, which is the order of `box`.
    std::vector<std::pair<const Factor*, double>> ordered;
    for (std::size_t j = 0; j < all.size(); ++j) {
      const auto pos = std::find(so.moving.begin(), so.moving.end(), j);
      if (pos == so.moving.end()) ordered.emplace_back(all[j], path_actual[best][j]);
      else ordered.emplace_back(all[j], bbd_actual(i, pos - so.moving.begin()));
    }
    requests.push_back(request_at(c, target.experiment, ordered, fmt::format("box-behnken run {}", i + 1), seed_of(c, 3, static_cast<std::size_t>(i))));
  }
  // The model's terms over the factors carried on, before the runs: a term naming a factor
  // the screening did not carry cannot be fitted.
  std::vector<std::string> box_names;
  for (const auto& b : box) box_names.push_back(b.name);
  std::vector<Term> terms;
  try {
    terms = model_terms(c.bbd_model, box_names);
  } catch (const std::exception& e) {
    throw CampaignError(fmt::format("{}: box_behnken.model: {} (the response surface's factors are those carried on from the screening)",
                                    c.file.string(), e.what()));
  }
  const auto bbd_records = runner.run("box-behnken", requests);
  Eigen::VectorXd bbd_y(bbd_actual.rows());
  for (Eigen::Index i = 0; i < bbd_y.size(); ++i)
    bbd_y(i) = response_of(bbd_records[static_cast<std::size_t>(i)], target.observable, requests[static_cast<std::size_t>(i)].label);
  ReducedFit reduced;
  if (c.bbd_reduce) reduced = reduce_backward(box, terms, bbd_actual, bbd_y, target.observable);
  else reduced.fit = fit_model(box, terms, bbd_actual, bbd_y, target.observable);
  const ModelFit& bbd_fit = reduced.fit;

  report.heading(2, "3. Response surface" + paper_label(c, "Table 8, Table 9"));
  report.paragraph(fmt::format("{} around steepest step {}; other factors held at that step's values.", bbd.description, best + 1));
  {
    std::vector<std::string> header = {"Run", "Seed"};
    for (const auto& b : box) header.push_back(b.name);
    header.push_back(target.observable);
    std::vector<std::vector<std::string>> rows;
    for (Eigen::Index i = 0; i < bbd_actual.rows(); ++i) {
      std::vector<std::string> row = {std::to_string(i + 1), std::to_string(requests[static_cast<std::size_t>(i)].seed)};
      for (Eigen::Index j = 0; j < bbd_actual.cols(); ++j) row.push_back(level(bbd_actual(i, j)));
      row.push_back(num(bbd_y(i), 5));
      rows.push_back(row);
    }
    report.table(header, rows);
    write_csv(out / "tables" / "box_behnken.csv", header, rows);
    note_unfinished(report, bbd_records, requests);
  }
  report.heading(3, fmt::format("ANOVA ({} model{})", c.bbd_model, c.bbd_reduce ? ", backward reduction at p > 0.1" : ""));
  if (!reduced.removed.empty()) {
    std::string removed;
    for (const auto& r : reduced.removed) removed += (removed.empty() ? "" : ", ") + fmt::format("{} (p {})", r.term, format_p_value(r.p));
    report.paragraph("Removed: " + removed + ".");
  }
  anova_table(report, bbd_fit);
  report.preformatted(format_coefficients(bbd_fit));
  plot_options.directory = out / "figures" / "response_surface";
  add_figures(report, out, write_all_plots(bbd_fit, plot_options), "Response-surface model" + paper_label(c, "Figure 13"));
  if (finish("box-behnken")) return out / "report.md";

  // ---------------- 4. Optimisation to the target ----------------
  const PolynomialModel bbd_model = bbd_fit.polynomial();
  OptimizeOptions oo;
  oo.target = target.value;
  oo.seed = c.seed;
  const OptimizeResult optimum = optimize_to_target(bbd_model, oo);
  std::vector<std::pair<const Factor*, double>> chosen;
  for (std::size_t j = 0; j < all.size(); ++j) {
    const auto pos = std::find(so.moving.begin(), so.moving.end(), j);
    chosen.emplace_back(all[j], pos == so.moving.end() ? path_actual[best][j] : optimum.choice.actual[static_cast<std::size_t>(pos - so.moving.begin())]);
  }
  report.heading(2, "4. Calibrated parameters" + paper_label(c, "Eq. 13"));
  report.paragraph(optimum.rule);
  // Backward reduction can leave the intercept alone: within the box the response did not
  // depend on the factors beyond the seeds' scatter, and any point "hits" the target equally.
  const bool no_factor_term = bbd_fit.terms.size() <= 1;
  if (no_factor_term) {
    const std::string warning = fmt::format(
        "Not calibrated: the response-surface model kept no factor term (backward reduction removed them all), so {} does not "
        "depend measurably on the factors within the box, and the values below are a point of a flat surface, not a calibration. Widen "
        "the box (steepest.step), add centre points or larger runs, or choose other factors",
        target.observable);
    report.paragraph("**" + warning + ".**");
    display.notice("warning: " + warning);
  }
  {
    std::vector<std::vector<std::string>> rows;
    const auto paper = paper_table(c, "table7_steepest_ascent.csv");  // presence says: the paper's campaign
    const std::map<std::string, double> paper_optimum = {{"G", 0.400}, {"C", 0.040}, {"E", 0.404}, {"A", 0.522},
                                                         {"B", 0.6},   {"D", 0.5},   {"F", 0.2}};
    // A factor carried on that no term of the reduced model holds is not set by the optimum.
    const auto in_model = [&](std::size_t position_in_box) {
      return std::any_of(bbd_fit.terms.begin(), bbd_fit.terms.end(), [&](const TermEstimate& t) {
        return position_in_box < t.term.powers.size() && t.term.powers[position_in_box] > 0;
      });
    };
    for (const auto& [f, v] : chosen) {
      const auto moved = std::find(so.moving.begin(), so.moving.end(), static_cast<std::size_t>(&*f - &c.factors[0]));
      std::string how = "held";
      if (moved != so.moving.end())
        how = no_factor_term                                                        ? "not calibrated (no model term)"
              : !in_model(static_cast<std::size_t>(moved - so.moving.begin())) ? "not in the reduced model (not calibrated)"
                                                                                      : "optimised";
      std::vector<std::string> row = {f->symbol, f->parameter, level(v), how};
      if (paper) row.push_back(paper_optimum.count(f->symbol) ? level(paper_optimum.at(f->symbol)) : "");
      rows.push_back(row);
    }
    std::vector<std::string> header = {"Factor", "Parameter", "Value", "How"};
    if (paper) header.push_back("Paper");
    report.table(header, rows);
    write_csv(out / "tables" / "calibrated.csv", header, rows);
    report.paragraph(fmt::format("Model prediction at the choice: {} {} (target {}, sd {}; {} from the target).",
                                 num(optimum.choice.predicted, 5), target.unit, num(target.value, 5), num(target.sd),
                                 fmt::format("{:+.2f} sd", (optimum.choice.predicted - target.value) / target.sd)));
  }
  if (finish("optimum")) return out / "report.md";

  // ---------------- 5. Verification ----------------
  requests.clear();
  for (std::size_t v = 0; v < c.verification.size(); ++v)
    for (int rep = 0; rep < c.verification[v].replicates; ++rep)
      requests.push_back(request_at(c, c.verification[v].experiment, chosen,
                                    fmt::format("verify {} {}", c.verification[v].experiment, rep + 1),
                                    seed_of(c, 4, 100 * v + static_cast<std::size_t>(rep))));
  const auto verify_records = runner.run("verification", requests);
  report.heading(2, "5. Verification at the calibrated parameters");
  {
    std::vector<std::vector<std::string>> rows;
    std::size_t at = 0;
    bool any_paper = false;
    for (const auto& check : c.verification) {
      std::vector<double> values;
      for (int rep = 0; rep < check.replicates; ++rep, ++at)
        values.push_back(response_of(verify_records[at], check.observable, requests[at].label));
      const double mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
      double ss = 0;
      for (double x : values) ss += (x - mean) * (x - mean);
      const double sd = values.size() > 1 ? std::sqrt(ss / static_cast<double>(values.size() - 1)) : std::nan("");
      std::vector<std::string> row = {check.experiment, check.observable, num(check.measured, 5), num(check.measured_sd, 3),
                                      num(mean, 5), num(sd, 3), std::to_string(values.size()), error_percent(mean, check.measured),
                                      agreement_verdict(mean, sd, values.size(), check), check.unit};
      if (check.has_paper_value) {
        any_paper = true;
        row.push_back(num(check.paper_value, 5));
        row.push_back(error_percent(check.paper_value, check.measured));
      }
      rows.push_back(row);
    }
    std::vector<std::string> header = {"Experiment", "Observable", "Measured", "Measured sd", "Simulated (mean)", "sd", "n",
                                       "Error (%)", "Agreement", "Unit"};
    if (any_paper) header.insert(header.end(), {"Paper simulated", "Paper error (%)"});
    for (auto& r : rows) r.resize(header.size());
    report.table(header, rows);
    write_csv(out / "tables" / "verification.csv", header, rows);
    note_unfinished(report, verify_records, requests);
  }

  // ---------------- the paper's own numbers ----------------
  if (const auto t6 = paper_table(c, "table6_pb_anova_published.csv")) {
    report.heading(2, "Side by side with the paper");
    report.paragraph("The paper's screening ANOVA (Table 6, EDEM at full scale) next to this campaign's. A small-scale pile is a "
                     "different condition, so the numbers are not expected to agree; the ranking of the effects is the comparison.");
    std::vector<std::vector<std::string>> rows;
    const auto src = t6->column("source");
    for (std::size_t i = 0; i < t6->rows.size(); ++i) {
      const std::string& s = t6->rows[i][src];
      std::string ours_f, ours_p;
      if (s == "Model") {
        ours_f = num(pb_fit.model.f, 4);
        ours_p = format_p_value(pb_fit.model.p);
      } else if (std::find(names.begin(), names.end(), s) != names.end()) {
        ours_f = num(pb_fit.term(s).anova.f, 4);
        ours_p = format_p_value(pb_fit.term(s).anova.p);
      } else {
        continue;
      }
      rows.push_back({s, t6->rows[i][t6->column("f_value")], t6->rows[i][t6->column("p_value")], ours_f, ours_p});
    }
    report.table({"Source", "Paper F", "Paper p", "This campaign F", "This campaign p"}, rows);
    if (const auto t7 = paper_table(c, "table7_steepest_ascent.csv")) {
      std::vector<std::vector<std::string>> path_rows;
      for (std::size_t i = 0; i < t7->rows.size(); ++i) {
        std::vector<std::string> row = t7->rows[i];
        row.resize(6);
        row.push_back(i < path_y.size() ? num(path_y[i], 5) : "");
        path_rows.push_back(row);
      }
      std::string ours;
      for (const auto* f : moving) ours += (ours.empty() ? "" : ", ") + f->symbol;
      report.paragraph(fmt::format("The paper's steepest-ascent path (Table 7, moving G, C, E, A) and this campaign's response "
                                   "at the same step of its own path (moving {}):", ours));
      report.table({"Step", "G", "C", "E", "A", "Paper angle", "This campaign"}, path_rows);
    }
  }
  report.write(out, c.name);
  display.message(fmt::format("report: {}", (out / "report.md").string()));
  return out / "report.md";
}

}  // namespace tilth::calibration::campaign
