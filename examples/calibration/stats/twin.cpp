// SPDX-License-Identifier: MIT
// Twin experiments (twin.hpp).
#include "tilth_calibrate/twin.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/quantiles.hpp"
#include "tilth_calibrate/random.hpp"

namespace tilth::calibration::diagnosis {

namespace {

std::vector<std::string> names_of(const std::vector<Effect>& effects) {
  std::vector<std::string> names;
  for (const auto& e : effects) names.push_back(e.name);
  return names;
}

// An effect parameter at `magnitude` (0 = off, 1 = the far end of its range from off).
double at_magnitude(const Parameter& p, double magnitude) {
  if (!std::isfinite(p.off_value)) return p.from_unit(magnitude);
  const double u_off = p.to_unit(p.off_value);
  return p.from_unit(u_off + magnitude * ((u_off > 0.5 ? 0.0 : 1.0) - u_off));
}

}  // namespace

std::vector<double> twin_measurement_sd(Simulator& simulator, const TwinOptions& options) {
  const auto theta = simulator.calibration_parameters();
  SeededRandom random(options.seed * 2654435761ULL + 11);
  Eigen::MatrixXd points(options.noise_reference_runs, static_cast<Eigen::Index>(theta.size()));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    for (std::size_t j = 0; j < theta.size(); ++j) points(i, static_cast<Eigen::Index>(j)) = theta[j].from_unit(random.uniform());
  // A censored run counts at its bound (the spread is then a little small, never inflated).
  const Eigen::MatrixXd runs = simulator.simulate(ModelSpec{}, points, options.seed * 1000 + 500000, "twin:noise-reference").value;
  std::vector<double> sd;
  for (Eigen::Index k = 0; k < runs.cols(); ++k) {
    double sum = 0.0, sum_sq = 0.0;
    int n = 0;
    for (Eigen::Index i = 0; i < runs.rows(); ++i)
      if (std::isfinite(runs(i, k))) {
        sum += runs(i, k);
        sum_sq += runs(i, k) * runs(i, k);
        ++n;
      }
    const double mean = n > 0 ? sum / n : 0.0;
    const double spread = n > 1 ? std::sqrt(std::max(0.0, (sum_sq - n * mean * mean) / (n - 1))) : 0.0;
    sd.push_back(options.noise_fraction * spread);
  }
  return sd;
}

std::vector<TwinCase> generate_twins(Simulator& simulator, const TwinOptions& options, Simulator* truth_simulator) {
  if (options.cases < 1) throw InputError("twin generate: --cases must be at least 1");
  const auto catalog = simulator.effects();
  const auto truths = simulator.truth_effects();
  std::vector<std::string> effects = options.effects.empty() ? names_of(catalog) : options.effects;
  std::vector<std::string> decoys = options.decoys;
  if (decoys.empty())
    for (const auto& e : truths)
      if (std::none_of(catalog.begin(), catalog.end(), [&](const Effect& c) { return c.name == e.name; })) decoys.push_back(e.name);
  for (const auto& name : effects) (void)find_effect(truths, name);
  const double total = options.share_none + options.share_one + options.share_two + (decoys.empty() ? 0.0 : options.share_decoy);
  const auto sd = twin_measurement_sd(simulator, options);
  const auto observables = simulator.observables();
  const auto theta = simulator.calibration_parameters();

  std::vector<TwinCase> cases;
  SeededRandom random(options.seed);
  for (int c = 0; c < options.cases; ++c) {
    TwinCase twin;
    TwinAnswer& a = twin.answer;
    a.index = c + 1;
    a.seed = options.seed * 100003ULL + static_cast<std::uint64_t>(c) * 7919ULL + 1;
    const double draw = random.uniform() * total;
    std::vector<std::string> chosen;
    if (draw < options.share_none) {
      a.category = "none";
    } else if (draw < options.share_none + options.share_one) {
      a.category = "effect";
      chosen.push_back(effects[random.below(effects.size())]);
    } else if (draw < options.share_none + options.share_one + options.share_two && effects.size() > 1) {
      a.category = "two-effects";
      auto pool = effects;
      random.shuffle(pool);
      chosen = {pool[0], pool[1]};
    } else if (!decoys.empty()) {
      a.category = "decoy";
      chosen.push_back(decoys[random.below(decoys.size())]);
    } else {
      a.category = "none";
    }
    // Truth effects in catalog order, as models name them.
    std::sort(chosen.begin(), chosen.end(), [&](const std::string& x, const std::string& y) {
      const auto rank = [&](const std::string& n) {
        return std::find_if(truths.begin(), truths.end(), [&](const Effect& e) { return e.name == n; }) - truths.begin();
      };
      return rank(x) < rank(y);
    });
    a.truth = ModelSpec{chosen};
    // A decoy must stay absorbable: its theta* well inside the box, so the parameters that
    // absorb it need not leave the box (gap-diagnosis.md: "decoys the calibration can absorb").
    const double margin = a.category == "decoy" ? 0.25 : 0.1;
    for (const auto& p : theta) a.parameters.push_back(p.from_unit(margin + (1.0 - 2.0 * margin) * random.uniform()));
    a.magnitude = chosen.empty() ? 0.0 : 1.0;
    for (const auto& name : chosen)
      for (const auto& p : find_effect(truths, name).parameters) {
        const double magnitude = a.category == "decoy" ? 0.2 + 0.4 * random.uniform()
                                                       : options.minimum_magnitude + (1.0 - options.minimum_magnitude) * random.uniform();
        a.parameters.push_back(at_magnitude(p, magnitude));
        a.magnitude = std::min(a.magnitude, magnitude);
      }
    if (a.category == "none") a.accepted = {"none"};
    else if (a.category == "decoy") a.accepted = {"none", "not-identifiable"};
    else a.accepted = {a.truth.name()};

    const int repeats = std::max(1, options.repeats);
    Eigen::MatrixXd points(repeats, static_cast<Eigen::Index>(a.parameters.size()));
    for (int r = 0; r < repeats; ++r)
      for (std::size_t j = 0; j < a.parameters.size(); ++j) points(r, static_cast<Eigen::Index>(j)) = a.parameters[j];
    const RunOutputs truth =
        (truth_simulator ? *truth_simulator : simulator).simulate(a.truth, points, a.seed, fmt::format("twin:case-{}", a.index));
    SeededRandom noise(a.seed ^ 0xA5A5A5A5ULL);
    for (std::size_t k = 0; k < observables.size(); ++k) {
      const auto column = static_cast<Eigen::Index>(k);
      // Each repeat gets its own measurement noise; a censored repeat is reported as the rig
      // reports it, at its limit without noise, and makes the mean a lower bound.
      std::vector<double> reported;
      bool measured = sd[k] > 0.0, censored = false;
      for (int r = 0; r < repeats; ++r) {
        const double value = truth.value(r, column);
        const double e = noise.standard_normal();
        measured = measured && std::isfinite(value);
        censored = censored || truth.lower_bound(r, column);
        reported.push_back(truth.lower_bound(r, column) ? value : value + sd[k] * e);
      }
      if (!measured) continue;
      Measurement m{observables[k], std::accumulate(reported.begin(), reported.end(), 0.0) / repeats, sd[k], repeats, censored};
      if (repeats > 1) {
        // As a laboratory reports repeated tests: the sd of the repeats themselves, which holds
        // the truth's own seed-to-seed scatter beside the instrument's (a spread of exactly 0,
        // every repeat at the rig's limit, is reported as the instrument's sd).
        double square_sum = 0.0;
        for (const double x : reported) square_sum += (x - m.value) * (x - m.value);
        const double spread = std::sqrt(square_sum / (repeats - 1));
        m.sd = (spread > 0.0 ? spread : sd[k]) / std::sqrt(static_cast<double>(repeats));  // of the reported mean
        m.sd_from_repeats = true;
      }
      twin.measurements.push_back(m);
    }
    cases.push_back(std::move(twin));
  }
  return cases;
}

std::string verdict_label(const Verdict& v) {
  if (v.kind == "no-effect-needed") return "none";
  if (v.kind == "effect" || v.kind == "two-effects") return ModelSpec{v.effects}.name();
  return v.kind;
}

std::string truth_label(const TwinAnswer& a) {
  if (a.category == "none" || a.category == "decoy") return a.category;
  return a.truth.name();
}

TwinOutcome score_case(const TwinAnswer& answer, const Diagnosis& d, const Diagnosis* ablation) {
  TwinOutcome o;
  o.answer = answer;
  o.verdict = verdict_label(d.verdict);
  o.ranking = d.verdict.ranking;
  const auto accepted = [&](const std::string& label) {
    return std::find(answer.accepted.begin(), answer.accepted.end(), label) != answer.accepted.end();
  };
  o.top1 = accepted(o.verdict);
  o.top2 = o.top1;
  // Top 2: the truth among the first two answers of the ranking ("none" included), or named in
  // a not-identifiable verdict.
  for (std::size_t k = 0; k < std::min<std::size_t>(2, o.ranking.size()); ++k) o.top2 = o.top2 || accepted(o.ranking[k]);
  if (d.verdict.kind == "not-identifiable")
    for (const auto& e : d.verdict.effects) o.top2 = o.top2 || accepted(e);
  o.held_out_before = d.gap.held_out_before;
  o.held_out_after = d.gap.held_out_after;
  o.shrinkage = d.gap.shrinkage;
  if (o.top1 && !answer.truth.effects.empty() && answer.category != "decoy") {
    // The chosen model is the truth's here: its parameters after theta are the effect's.
    for (std::size_t j = d.baseline.parameters.size(); j < d.chosen.parameters.size(); ++j) o.recovered.push_back(d.chosen.parameters[j]);
  }
  if (ablation) {
    o.ablation_verdict = verdict_label(ablation->verdict);
    o.ablation_top1 = accepted(o.ablation_verdict);
  }
  return o;
}

TwinSummary summarise(const std::vector<TwinOutcome>& outcomes) {
  TwinSummary s;
  s.cases = static_cast<int>(outcomes.size());
  if (outcomes.empty()) return s;
  std::vector<double> shrink, visible_shrink;
  int top1 = 0, top2 = 0, alarms = 0, ablation = 0, ablation_runs = 0, visible_top1 = 0;
  const auto index_of = [](std::vector<std::string>& list, const std::string& label) {
    const auto at = std::find(list.begin(), list.end(), label);
    if (at != list.end()) return static_cast<std::size_t>(at - list.begin());
    list.push_back(label);
    return list.size() - 1;
  };
  std::map<std::pair<std::size_t, std::size_t>, int> counts;
  std::map<std::string, std::pair<int, int>> power, power_by_gap;
  const std::vector<std::string> gap_bins{"below 1.5", "1.5-2", "2-3", "3 or more"};
  for (const auto& o : outcomes) {
    top1 += o.top1 ? 1 : 0;
    top2 += o.top2 ? 1 : 0;
    if (o.answer.category == "none") {
      ++s.none_cases;
      alarms += o.verdict != "none" ? 1 : 0;
    }
    if (o.answer.category == "effect" || o.answer.category == "two-effects") {
      ++s.effect_cases;
      if (std::isfinite(o.shrinkage)) shrink.push_back(o.shrinkage);
      const double m = o.answer.magnitude;
      const std::string bin = m < 0.4 ? "0.15-0.4" : m < 0.7 ? "0.4-0.7" : "0.7-1";
      power[bin].second += 1;
      power[bin].first += o.top1 ? 1 : 0;
      const double g = o.held_out_before;
      if (std::isfinite(g)) {
        auto& by_gap = power_by_gap[gap_bins[g < 1.5 ? 0 : g < visible_gap ? 1 : g < 3.0 ? 2 : 3]];
        by_gap.second += 1;
        by_gap.first += o.top1 ? 1 : 0;
      }
      if (g >= visible_gap) {
        ++s.visible_cases;
        visible_top1 += o.top1 ? 1 : 0;
        if (std::isfinite(o.shrinkage)) visible_shrink.push_back(o.shrinkage);
      }
    }
    if (!o.ablation_verdict.empty()) {
      ++ablation_runs;
      ablation += o.ablation_top1 ? 1 : 0;
    }
    counts[{index_of(s.truth_labels, truth_label(o.answer)), index_of(s.verdict_labels, o.verdict)}] += 1;
  }
  s.top1 = static_cast<double>(top1) / s.cases;
  s.top2 = static_cast<double>(top2) / s.cases;
  if (s.none_cases > 0) s.false_alarm = static_cast<double>(alarms) / s.none_cases;
  s.shrinkage_cases = static_cast<int>(shrink.size());
  if (!shrink.empty()) {
    s.median_shrinkage = median(shrink);
    s.share_halved = static_cast<double>(std::count_if(shrink.begin(), shrink.end(), [](double x) { return x >= 0.5; })) /
                     static_cast<double>(shrink.size());
  }
  if (s.visible_cases > 0) s.visible_top1 = static_cast<double>(visible_top1) / s.visible_cases;
  if (!visible_shrink.empty()) s.visible_median_shrinkage = median(visible_shrink);
  if (ablation_runs > 0) s.ablation_top1 = static_cast<double>(ablation) / ablation_runs;
  s.ablation_cases = ablation_runs;
  s.confusion.assign(s.truth_labels.size(), std::vector<int>(s.verdict_labels.size(), 0));
  for (const auto& [key, n] : counts) s.confusion[key.first][key.second] = n;
  for (const auto& bin : {"0.15-0.4", "0.4-0.7", "0.7-1"})
    if (power.count(bin)) s.power.emplace_back(bin, power[bin]);
  for (const auto& bin : gap_bins)
    if (power_by_gap.count(bin)) s.power_by_gap.emplace_back(bin, power_by_gap[bin]);
  return s;
}

}  // namespace tilth::calibration::diagnosis
