// SPDX-License-Identifier: MIT
// The diagnosis as JSON and as a report with figures (diagnosis.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "tilth_calibrate/csv.hpp"
#include "tilth_calibrate/diagnosis.hpp"
#include "tilth_calibrate/document.hpp"
#include "tilth_calibrate/plots.hpp"

namespace tilth::calibration::diagnosis {

namespace fs = std::filesystem;

namespace {

json::Value number_or_null(double x) { return std::isfinite(x) ? json::Value(x) : json::Value(); }

json::Value numbers(const std::vector<double>& v) {
  json::Value array = json::Value::array();
  for (const double x : v) array.push_back(number_or_null(x));
  return array;
}

json::Value strings(const std::vector<std::string>& v) {
  json::Value array = json::Value::array();
  for (const auto& s : v) array.push_back(json::Value(s));
  return array;
}

json::Value fit_json(const Fit& fit) {
  json::Value f = json::Value::object();
  f.set("model", json::Value(fit.model.name()));
  json::Value p = json::Value::object();
  for (std::size_t j = 0; j < fit.parameters.size(); ++j) p.set(fit.parameter_names.at(j), json::Value(fit.parameters[j]));
  f.set("parameters", p);
  f.set("chi_square", json::Value(fit.chi_square));
  f.set("bic", json::Value(fit.bic));
  f.set("p_value", json::Value(fit.p_value));
  f.set("observables", json::Value(fit.observables));
  f.set("gap", json::Value(fit.gap));
  f.set("held_out_gap", number_or_null(fit.held_out_gap));
  f.set("z", numbers(fit.z));
  f.set("held_out_z", numbers(fit.held_out_z));
  f.set("predicted", numbers(fit.predicted));
  f.set("prediction_sd", numbers(fit.prediction_sd));
  return f;
}

std::string num(double x, int digits = 3) { return std::isfinite(x) ? fmt::format("{:.{}g}", x, digits) : "-"; }

std::string describe_verdict(const Verdict& v) {
  if (v.kind == "no-effect-needed") return "No effect needed";
  if (v.kind == "effect") return "Effect: " + v.effects.front();
  if (v.kind == "two-effects") return "Two effects: " + v.effects[0] + " and " + v.effects[1];
  if (v.kind == "not-identifiable") return "Not identifiable from these data: " + v.effects[0] + " or " + v.effects[1];
  return "None of the candidates";
}

}  // namespace

json::Value settings_json(const DiagnosisOptions& o) {
  json::Value x = json::Value::object();
  x.set("seed", json::Value(static_cast<double>(o.seed)));
  x.set("runs_per_dimension", json::Value(o.runs_per_dimension));
  x.set("min_runs", json::Value(o.min_runs));
  x.set("bootstrap", json::Value(o.bootstrap));
  x.set("candidates", strings(o.candidates));
  x.set("adequate_p", json::Value(o.adequate_p));
  x.set("evidence_bic", json::Value(o.evidence_bic));
  x.set("ambiguity_bic", json::Value(o.ambiguity_bic));
  x.set("residual_p", json::Value(o.residual_p));
  x.set("held_out_veto", json::Value(o.held_out_veto));
  x.set("implausibility_cutoff", json::Value(o.implausibility_cutoff));
  x.set("history_samples", json::Value(o.history_samples));
  x.set("fit_starts", json::Value(o.fit_starts));
  x.set("try_pairs", json::Value(o.try_pairs));
  x.set("pair_candidates", json::Value(o.pair_candidates));
  return x;
}

json::Value to_json(const Diagnosis& d) {
  json::Value root = json::Value::object();
  root.set("simulator", json::Value(d.simulator));
  root.set("method_revision", json::Value(method_revision));
  root.set("settings", d.settings);
  root.set("input_notes", strings(d.input_notes));
  if (!d.measurements_digest.empty()) root.set("measurements_digest", json::Value(d.measurements_digest));
  json::Value observables = json::Value::array();
  for (const auto& o : d.observables) observables.push_back(json::Value(o.label()));
  root.set("observables", observables);
  json::Value measured = json::Value::array();
  for (const auto& m : d.measurements) {
    json::Value x = json::Value::object();
    x.set("observable", json::Value(m.id.label()));
    x.set("value", json::Value(m.value));
    x.set("sd", json::Value(m.sd));
    x.set("repeats", json::Value(m.repeats));
    x.set("sd_from_repeats", json::Value(m.sd_from_repeats));
    x.set("unit", json::Value(m.id.unit));
    x.set("lower_bound", json::Value(m.lower_bound));
    measured.push_back(x);
  }
  root.set("measurements", measured);
  root.set("baseline", fit_json(d.baseline));
  json::Value history = json::Value::array();
  for (const auto& h : d.history) {
    json::Value x = json::Value::object();
    x.set("subset", json::Value(h.subset));
    x.set("non_implausible_share", json::Value(h.non_implausible));
    x.set("smallest_max_implausibility", json::Value(h.min_max_implausibility));
    history.push_back(x);
  }
  root.set("history_matching", history);
  json::Value loeo = json::Value::object();
  for (const auto& [experiment, fit] : d.leave_one_experiment_out) loeo.set(experiment, fit_json(fit));
  root.set("leave_one_experiment_out", loeo);
  json::Value candidates = json::Value::array();
  for (const auto& c : d.candidates) {
    json::Value x = json::Value::object();
    x.set("model", json::Value(c.model.name()));
    x.set("screen", json::Value(c.screen));
    x.set("signature_norm", json::Value(c.signature_norm));
    x.set("delta_bic", json::Value(c.delta_bic));
    x.set("held_out_gain", number_or_null(c.held_out_gain));
    x.set("fit", fit_json(c.fit));
    candidates.push_back(x);
  }
  root.set("candidates", candidates);
  json::Value verdict = json::Value::object();
  verdict.set("kind", json::Value(d.verdict.kind));
  verdict.set("effects", strings(d.verdict.effects));
  verdict.set("explanation", json::Value(d.verdict.explanation));
  verdict.set("ranking", strings(d.verdict.ranking));
  json::Value separating = json::Value::array();
  for (const auto& [label, sd] : d.verdict.separating_observables) {
    json::Value x = json::Value::object();
    x.set("observable", json::Value(label));
    x.set("separation_sd", json::Value(sd));
    separating.push_back(x);
  }
  verdict.set("separating_observables", separating);
  root.set("verdict", verdict);
  root.set("chosen", fit_json(d.chosen));
  json::Value informative = json::Value::array();
  for (const auto& i : d.informative) {
    json::Value x = json::Value::object();
    x.set("candidate", json::Value(i.candidate));
    x.set("observable", json::Value(i.observable));
    x.set("separation_sd", json::Value(i.separation));
    informative.push_back(x);
  }
  root.set("informative_unmeasured", informative);
  json::Value quality = json::Value::array();
  for (const auto& q : d.emulator_quality) {
    json::Value x = json::Value::object();
    x.set("model", json::Value(q.model));
    x.set("observable", json::Value(q.observable));
    x.set("runs", json::Value(q.runs));
    x.set("spread_sd", json::Value(q.spread_sd));
    x.set("seed_noise_sd", json::Value(q.seed_noise_sd));
    x.set("approximation_sd", json::Value(q.approximation_sd));
    x.set("leave_one_out_rms_z", json::Value(q.leave_one_out_rms_z));
    quality.push_back(x);
  }
  root.set("emulator_quality", quality);
  json::Value gap = json::Value::object();
  const GapSummary& g = d.gap;
  gap.set("before", json::Value(g.before));
  gap.set("after", json::Value(g.after));
  gap.set("held_out_before", number_or_null(g.held_out_before));
  gap.set("held_out_after", number_or_null(g.held_out_after));
  gap.set("shrinkage", number_or_null(g.shrinkage));
  gap.set("before_interval", numbers({g.before_low, g.before_high}));
  gap.set("after_interval", numbers({g.after_low, g.after_high}));
  gap.set("shrinkage_interval", numbers({g.shrinkage_low, g.shrinkage_high}));
  gap.set("confirmed_before", number_or_null(d.confirmed.gap_before));
  gap.set("confirmed_after", number_or_null(d.confirmed.gap_after));
  root.set("gap", gap);
  // null when no confirming simulation ran (--no-confirm): not a confirmation that agreed.
  json::Value confirmed;
  if (!d.confirmed.baseline_values.empty()) {
    confirmed = json::Value::object();
    confirmed.set("baseline_values", numbers(d.confirmed.baseline_values));
    confirmed.set("baseline_z", numbers(d.confirmed.baseline_z));
    confirmed.set("chosen_values", numbers(d.confirmed.chosen_values));
    confirmed.set("chosen_z", numbers(d.confirmed.chosen_z));
    confirmed.set("agrees", json::Value(confirmation_agrees(d)));
  }
  root.set("confirmation", confirmed);
  json::Value runs = json::Value::object();
  for (const auto& [model, n] : d.runs) runs.set(model, json::Value(n));
  root.set("simulations", runs);
  return root;
}

Verdict verdict_from_json(const json::Value& root) {
  const json::Value& v = root.at("verdict");
  Verdict verdict;
  verdict.kind = v.at("kind").as_string("verdict.kind");
  for (const auto& e : v.at("effects").items("verdict.effects")) verdict.effects.push_back(e.as_string("verdict.effects"));
  for (const auto& e : v.at("ranking").items("verdict.ranking")) verdict.ranking.push_back(e.as_string("verdict.ranking"));
  verdict.explanation = v.at("explanation").as_string("verdict.explanation");
  return verdict;
}

void write_report(const Diagnosis& d, const fs::path& directory, const std::string& gnuplot) {
  fs::create_directories(directory);
  ReportDocument report;
  report.heading(2, describe_verdict(d.verdict));
  report.paragraph(d.verdict.explanation + ".");
  if (!confirmation_agrees(d))
    report.paragraph(fmt::format("**Not confirmed by simulation.** A real run of the {} at its calibrated parameters gives G = {} where "
                                 "the emulators predict {}: they are off there, and this verdict rests on them. Enlarge the designs "
                                 "(runs per dimension) and read the experiments' notes at those parameters before trusting it.",
                                 d.chosen.model.name(), num(d.confirmed.gap_after), num(d.chosen.gap)));
  report.paragraph(fmt::format("Simulator: {}. {} measured observables of {} the simulator gives.", d.simulator, d.measurements.size(),
                               d.observables.size()));
  for (const auto& note : d.input_notes) report.paragraph("Note: " + note + ".");

  // Where.
  report.heading(2, "Where: the calibrated baseline's residuals");
  // The chosen model's columns only when one was chosen (else they repeat the baseline's).
  const bool effect_chosen = !d.chosen.model.is_baseline();
  const auto& simulated = d.confirmed.baseline_values;
  const auto& simulated_z = d.confirmed.baseline_z;
  const bool confirmed_by_simulation = simulated.size() == d.observables.size() && simulated_z.size() == d.observables.size();
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < d.measurements.size(); ++i) {
    const auto& m = d.measurements[i];
    const auto c = static_cast<std::size_t>(d.measured_columns[i]);
    std::vector<std::string> row{m.id.label(), (m.lower_bound ? "> " : "") + num(m.value, 5) + " " + m.id.unit, num(m.sd, 3),
                                 num(d.baseline.predicted[c], 5), num(d.baseline.z[c], 3), num(d.baseline.held_out_z[c], 3)};
    if (confirmed_by_simulation) row.insert(row.end(), {num(simulated[c], 5), num(simulated_z[c], 3)});
    if (effect_chosen) row.insert(row.end(), {num(d.chosen.z[c], 3), num(d.chosen.held_out_z[c], 3)});
    rows.push_back(std::move(row));
  }
  std::vector<std::string> header{"observable", "measured", "sd", "baseline (emulated)", "z", "z held out"};
  if (confirmed_by_simulation) header.insert(header.end(), {"baseline simulated", "z simulated"});
  if (effect_chosen) header.insert(header.end(), {"z " + d.chosen.model.name(), "z held out"});
  report.table(header, rows);
  report.paragraph(confirmed_by_simulation
                       ? "Emulated: the emulators' prediction at the calibrated parameters; simulated: one real run there (its own seed "
                         "noise, no emulator error). A simulated z far from the emulated one says the emulator is off at the optimum."
                       : "Emulated: the emulators' prediction at the calibrated parameters. No confirming simulation was run "
                         "(--no-confirm): these rest on the emulators alone.");
  if (std::any_of(d.measurements.begin(), d.measurements.end(), [](const Measurement& m) { return m.lower_bound; }))
    report.paragraph("\"> x\": a censored measurement (the experiment reached its limit first); its z is 0 wherever the prediction "
                     "exceeds the bound, and it enters the likelihood as the probability of exceeding it.");
  report.paragraph(fmt::format("Baseline: chi^2 = {} on {} observables (p = {}), G = {}, held-out G = {}.", num(d.baseline.chi_square, 4),
                               d.baseline.observables, num(d.baseline.p_value, 3), num(d.baseline.gap), num(d.baseline.held_out_gap)));
  rows.clear();
  for (const auto& h : d.history) rows.push_back({h.subset, fmt::format("{:.1f} %", 100.0 * h.non_implausible), num(h.min_max_implausibility)});
  report.heading(3, "History matching (implausibility cut-off 3)");
  report.table({"observables", "parameter space not implausible", "smallest max implausibility"}, rows);
  if (!d.leave_one_experiment_out.empty()) {
    rows.clear();
    for (const auto& [experiment, fit] : d.leave_one_experiment_out) {
      double sum = 0.0;
      int n = 0;
      for (std::size_t i = 0; i < d.measurements.size(); ++i)
        if (d.measurements[i].id.experiment == experiment) {
          const double z = fit.z[static_cast<std::size_t>(d.measured_columns[i])];
          sum += z * z;
          ++n;
        }
      rows.push_back({experiment, num(n ? std::sqrt(sum / n) : NAN), num(fit.gap)});
    }
    report.heading(3, "Leave one experiment out");
    report.table({"experiment held out", "its G predicted from the others", "G of the others' fit"}, rows);
  }

  // Which.
  report.heading(2, "Which: candidate effects");
  rows.clear();
  for (const auto& c : d.candidates)
    rows.push_back({c.model.name(), num(c.screen), num(c.delta_bic, 4), num(c.fit.p_value), num(c.fit.gap), num(c.fit.held_out_gap),
                    num(c.held_out_gain)});
  report.table({"model", "screen share", "Delta BIC", "p after refit", "G", "held-out G", "held-out gain"}, rows);
  if (!d.verdict.separating_observables.empty()) {
    rows.clear();
    for (const auto& [label, sd] : d.verdict.separating_observables) rows.push_back({label, num(sd)});
    report.heading(3, "Observables that would separate the two");
    report.table({"observable", "predictions apart (sd)"}, rows);
  }

  if (!d.informative.empty()) {
    rows.clear();
    for (const auto& i : d.informative) rows.push_back({i.candidate, i.observable, num(i.separation)});
    report.heading(3, "Measurements not made that would tell a candidate from the baseline");
    report.table({"candidate", "observable", "fitted predictions apart (sd)"}, rows);
  }

  // How far.
  const GapSummary& g = d.gap;
  report.heading(2, "How far: the gap before and after");
  const auto interval = [](double low, double high) {
    return std::isfinite(low) && std::isfinite(high) ? fmt::format("{} .. {}", num(low), num(high)) : std::string("not computed");
  };
  rows = {{"G (all observables)", num(g.before), interval(g.before_low, g.before_high), num(g.after), interval(g.after_low, g.after_high)},
          {"G held out", num(g.held_out_before), "", num(g.held_out_after), ""},
          {"G confirmed by simulation", num(d.confirmed.gap_before), "", num(d.confirmed.gap_after), ""}};
  if (!effect_chosen)
    for (auto& row : rows) row.resize(3);
  std::vector<std::string> gap_header{"", "baseline", "95 % bootstrap"};
  if (effect_chosen) gap_header.insert(gap_header.end(), {d.chosen.model.name(), "95 % bootstrap"});
  report.table(gap_header, rows);
  if (!std::isfinite(g.shrinkage))
    report.paragraph("Held-out gap shrinkage: not computed (one measured group: nothing is held out).");
  else if (!std::isfinite(g.shrinkage_low))
    report.paragraph(fmt::format("Held-out gap shrinkage: {:.0f} % (no bootstrap interval: --bootstrap 0).", 100 * g.shrinkage));
  else
    report.paragraph(fmt::format("Held-out gap shrinkage: {:.0f} % (95 % bootstrap {:.0f} .. {:.0f} %).", 100 * g.shrinkage,
                                 100 * g.shrinkage_low, 100 * g.shrinkage_high));

  if (!d.emulator_quality.empty()) {
    rows.clear();
    for (const auto& q : d.emulator_quality)
      rows.push_back({q.model, q.observable, std::to_string(q.runs), num(q.spread_sd), num(q.seed_noise_sd),
                      num(q.spread_sd > 0.0 ? q.seed_noise_sd / q.spread_sd : NAN, 2), num(q.approximation_sd), num(q.leave_one_out_rms_z, 2)});
    report.heading(2, "Emulator check");
    report.table({"model", "observable", "runs", "spread over the design", "seed noise of one run", "noise / spread", "approximation sd",
                  "leave-one-out rms z"},
                 rows);
    report.paragraph("Noise / spread near 1: one run's seed noise is as large as the observable's whole response over the parameter "
                     "box, so it barely constrains the fit and an effect must move it by more than that to be seen (quieter "
                     "experiments or repeats help; more design runs do not). A leave-one-out rms z well above 1: the emulator's own "
                     "variance understates its error; the approximation sd, added to every prediction, makes up the difference.");
  }

  // Figures: residuals by observable, candidate ranking, before/after.
  std::string residuals = "observable z_baseline z_chosen z_heldout_baseline z_heldout_chosen\n";
  for (std::size_t i = 0; i < d.measurements.size(); ++i) {
    const auto c = static_cast<std::size_t>(d.measured_columns[i]);
    const auto safe = [](double x) { return std::isfinite(x) ? fmt::format("{:.6g}", x) : std::string("NaN"); };
    residuals += fmt::format("\"{}\" {} {} {} {}\n", d.measurements[i].id.label(), safe(d.baseline.z[c]), safe(d.chosen.z[c]),
                             safe(d.baseline.held_out_z[c]), safe(d.chosen.held_out_z[c]));
  }
  write_text_file(directory / "residuals.dat", residuals);
  std::string ranking = "model delta_bic\n";
  for (const auto& c : d.candidates) ranking += fmt::format("\"{}\" {:.6g}\n", c.model.name(), c.delta_bic);
  write_text_file(directory / "ranking.dat", ranking);
  // Without a bootstrap interval a bar has none: its value at both ends (gnuplot drops NaN rows).
  const auto or_value = [](double bound, double value) { return std::isfinite(bound) ? bound : value; };
  // The chosen model's bars only when one was chosen (else they repeat the baseline's).
  std::string gap_rows = "label value low high\n";
  const auto bar = [&](const std::string& label, double value, double low, double high) {
    gap_rows += fmt::format("\"{}\" {:.6g} {:.6g} {:.6g}\n", label, value, or_value(low, value), or_value(high, value));
  };
  bar("baseline", g.before, g.before_low, g.before_high);
  if (effect_chosen) bar(d.chosen.model.name(), g.after, g.after_low, g.after_high);
  bar("baseline held out", g.held_out_before, not_a_number, not_a_number);
  if (effect_chosen) bar(d.chosen.model.name() + " held out", g.held_out_after, not_a_number, not_a_number);
  write_text_file(directory / "gap.dat", gap_rows);
  const std::string script = fmt::format(R"gp(set terminal svg size 900,{} noenhanced font "sans,11"
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set key top right
set grid ytics

set output "residuals.svg"
set title "Standardised residuals z by observable"
set ylabel "z"
set xtics rotate by -40 left
set arrow from graph 0, first 2 to graph 1, first 2 nohead dt 2 lc rgb "gray"
set arrow from graph 0, first -2 to graph 1, first -2 nohead dt 2 lc rgb "gray"
plot "residuals.dat" using 2:xtic(1) title "baseline" lc rgb "#c0392b", "" using 3 title "{}" lc rgb "#2471a3"
unset arrow

set output "ranking.svg"
set title "Candidate ranking: BIC improvement over the baseline"
set ylabel "Delta BIC"
set arrow from graph 0, first 6 to graph 1, first 6 nohead dt 2 lc rgb "gray"
plot "ranking.dat" using 2:xtic(1) notitle lc rgb "#2471a3"
unset arrow

set output "gap.svg"
set title "Gap G before and after (bars: 95 % bootstrap)"
set ylabel "G"
set style histogram errorbars gap 2 lw 1
plot "gap.dat" using 2:3:4:xtic(1) notitle lc rgb "#7d3c98"
)gp",
                                         420 + 12 * static_cast<int>(d.measurements.size()), d.chosen.model.name());
  write_text_file(directory / "figures.gp", script);
  std::string message;
  if (run_gnuplot(gnuplot, directory / "figures.gp", directory, message)) {
    report.figure("residuals.svg", "Standardised residuals by observable, baseline and chosen model");
    report.figure("ranking.svg", "Candidate ranking (Delta BIC; dashed: strong evidence, 6)");
    report.figure("gap.svg", "The gap before and after");
  } else {
    report.paragraph("Figures not drawn (" + message + "); their data and script are in this folder.");
  }
  report.write(directory, "Sim-to-real gap diagnosis");
  // Last, so that a diagnosis.json stands for a finished report (twin diagnose --resume).
  json::write_file(directory / "diagnosis.json", to_json(d));
}

}  // namespace tilth::calibration::diagnosis
