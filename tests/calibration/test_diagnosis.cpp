// SPDX-License-Identifier: MIT
// The gap diagnosis on simulators whose truth is known: the analytic stand-in (each catalog
// effect, none, two, a decoy, a candidate list without the truth) and a tiny simulator built
// here in which two candidates are indistinguishable on what was measured but not on a
// condition that was not, so "not identifiable" and the separating observable are forced.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "tilth_calibrate/design.hpp"
#include "tilth_calibrate/diagnosis.hpp"
#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/random.hpp"
#include "tilth_calibrate/standin_simulator.hpp"
#include "tilth_calibrate/twin.hpp"

using namespace tilth::calibration;
using namespace tilth::calibration::diagnosis;

namespace {

// Measurements of every stand-in observable from one run of `truth` at `point` (its seed noise)
// with an instrument's noise of the twin generator's sd added (its rule: a fraction of each
// observable's spread over the box), as the measurement states it.
std::vector<Measurement> measure(StandInSimulator& simulator, const ModelSpec& truth, const std::vector<double>& point, std::uint64_t seed) {
  TwinOptions options;
  options.seed = 5;
  const auto sd = twin_measurement_sd(simulator, options);
  Eigen::MatrixXd x(1, static_cast<Eigen::Index>(point.size()));
  for (std::size_t j = 0; j < point.size(); ++j) x(0, static_cast<Eigen::Index>(j)) = point[j];
  const Eigen::MatrixXd y = simulator.simulate(truth, x, seed, "truth").value;
  std::vector<Measurement> m;
  const auto ids = simulator.observables();
  SeededRandom instrument(seed ^ 0x5EEDULL);
  for (std::size_t k = 0; k < ids.size(); ++k) m.push_back({ids[k], y(0, static_cast<Eigen::Index>(k)) + sd[k] * instrument.standard_normal(), sd[k], 1});
  return m;
}

DiagnosisOptions quick() {
  DiagnosisOptions o;
  o.bootstrap = 20;
  o.history_samples = 4000;
  return o;
}

const std::vector<double> centre_theta{0.45, 0.05, 0.55, 0.5};

std::vector<double> with(std::vector<double> theta, std::initializer_list<double> phi) {
  theta.insert(theta.end(), phi);
  return theta;
}

// Diagnoses a truth of two stand-in effects at unit positions `u_first`, `u_second` of their
// ranges (theta at the centre, measurement seed 5), with quick() options and fresh emulators.
Diagnosis diagnose_two_effects(const std::string& first, double u_first, const std::string& second, double u_second) {
  StandInSimulator simulator;
  EmulatorSet emulators(simulator, quick());
  const auto catalog = simulator.effects();
  const auto at = [&](const std::string& name, double u) { return find_effect(catalog, name).parameters.front().from_unit(u); };
  return diagnose(emulators, measure(simulator, ModelSpec{{first, second}}, with(centre_theta, {at(first, u_first), at(second, u_second)}), 5),
                  quick());
}

}  // namespace

TEST_SUITE("diagnosis") {
  TEST_CASE("no effect in the truth: 'no effect needed', the gap within noise, the parameters recovered") {
    StandInSimulator simulator;
    const DiagnosisOptions options = quick();
    EmulatorSet emulators(simulator, options);
    const std::vector<double> theta{0.6, 0.035, 0.7, 0.4};
    const auto d = diagnose(emulators, measure(simulator, ModelSpec{}, theta, 77), options);
    CHECK(d.verdict.kind == "no-effect-needed");
    CHECK(d.baseline.p_value > 0.01);
    CHECK(d.gap.before < 1.6);
    // The point estimate inside its own bootstrap interval (replicates drawn around the truth's
    // estimate, not around the noisy measurements).
    CHECK(d.gap.before >= d.gap.before_low);
    CHECK(d.gap.before <= d.gap.before_high);
    const auto parameters = simulator.calibration_parameters();
    // soil_restitution moves the stand-in's observables least and is poorly identified: only
    // the other three are held to the truth, within 0.2 of the unit box (the measurements carry
    // one run's seed noise and the instrument noise they state, 8 % of each observable's spread;
    // 0.15 held while they carried the seed noise only).
    for (std::size_t j = 0; j + 1 < theta.size(); ++j) {
      INFO(parameters[j].name);
      CHECK(std::fabs(parameters[j].to_unit(d.baseline.parameters[j]) - parameters[j].to_unit(theta[j])) < 0.2);
    }
    // History matching: the truth's own region is not ruled out.
    CHECK(d.history.front().subset == "all");
    CHECK(d.history.front().non_implausible > 0.0);
    // The emulator check: the baseline's emulators only (no effect chosen), one per measurement.
    REQUIRE(d.emulator_quality.size() == d.measurements.size());
    for (const auto& q : d.emulator_quality) {
      INFO(q.observable);
      CHECK(q.model == d.baseline.model.name());
      CHECK(q.runs >= 16);
      CHECK(q.spread_sd > q.seed_noise_sd);
    }
    CHECK(to_json(d).at("emulator_quality").items("emulator_quality").size() == d.measurements.size());
  }

  TEST_CASE("each catalog effect at a clear magnitude is named, its parameter recovered, the held-out gap at least halved") {
    StandInSimulator simulator;
    const DiagnosisOptions options = quick();
    EmulatorSet emulators(simulator, options);
    std::vector<double> shrinkage;
    for (const auto& effect : simulator.effects()) {
      const Parameter& p = effect.parameters.front();
      const double phi = std::isfinite(p.off_value) ? p.from_unit(0.8) : p.from_unit(0.7);
      const auto d = diagnose(emulators, measure(simulator, ModelSpec{{effect.name}}, with(centre_theta, {phi}), 91), options);
      INFO(effect.name, ": ", d.verdict.explanation);
      CHECK(d.verdict.kind == "effect");
      REQUIRE(!d.verdict.effects.empty());
      CHECK(d.verdict.effects.front() == effect.name);
      CHECK(d.verdict.ranking.front() == effect.name);
      CHECK(d.baseline.p_value < 0.01);  // the baseline alone cannot match
      CHECK(d.gap.after_high >= d.gap.after_low);
      CHECK(d.gap.after >= d.gap.after_low);
      CHECK(d.gap.after <= d.gap.after_high);
      // The shrinkage inside its own interval too (the replicates' held-out fits search as the
      // estimate's did).
      CHECK(d.gap.shrinkage >= d.gap.shrinkage_low);
      CHECK(d.gap.shrinkage <= d.gap.shrinkage_high);
      // Base roughness shares the run-out and sliding-angle signature with steel friction (E),
      // which absorbs part of it: named, but its size and the held-out shrinkage are not held.
      if (effect.name == "base-roughness") continue;
      shrinkage.push_back(d.gap.shrinkage);
      CHECK(d.gap.shrinkage >= 0.3);
      // The effect's size within 0.3 of the unit box (0.25 before the measurements carried their
      // stated instrument noise; capillary, seen mostly through the sliding angle, moved most).
      if (std::isfinite(p.off_value)) CHECK(std::fabs(p.to_unit(d.chosen.parameters.back()) - 0.8) < 0.3);
    }
    // The target is a median: the held-out gap halved or better.
    std::sort(shrinkage.begin(), shrinkage.end());
    CHECK(shrinkage[shrinkage.size() / 2] >= 0.5);
  }

  TEST_CASE("two effects: the pair is named when one leaves a gap") {
    const auto d = diagnose_two_effects("capillary", 0.9, "stiffness", 0.9);
    INFO(d.verdict.explanation);
    CHECK(d.verdict.kind == "two-effects");
    CHECK(ModelSpec{d.verdict.effects}.name() == "capillary+stiffness");
    CHECK(d.gap.shrinkage >= 0.5);
  }

  TEST_CASE("two effects: a weak second effect beside a strong one is named though the strong one alone fits") {
    // Pairs are tried whenever one effect is named: here plasticity alone leaves no gap
    // (p >= residual_p), yet capillary at half its range is still there, and the pair lowers
    // BIC below the single by more than evidence_bic.
    const DiagnosisOptions options = quick();
    const auto d = diagnose_two_effects("capillary", 0.5, "plasticity", 0.9);
    INFO(d.verdict.explanation);
    const auto single = std::find_if(d.candidates.begin(), d.candidates.end(), [](const CandidateScore& c) { return c.model.effects.size() == 1; });
    REQUIRE(single != d.candidates.end());
    CHECK(single->model.name() == "plasticity");
    CHECK(single->fit.p_value >= options.residual_p);  // the old rule would not have tried pairs
    CHECK(d.verdict.kind == "two-effects");
    CHECK(ModelSpec{d.verdict.effects}.name() == "capillary+plasticity");
    CHECK(d.verdict.ranking.front() == "capillary+plasticity");
    CHECK(d.chosen.bic < single->fit.bic - options.evidence_bic);
    // Every partner of the best single was refitted, whatever it scored alone.
    for (const auto& effect : StandInSimulator().effects()) {
      if (effect.name == "plasticity") continue;
      std::vector<std::string> pair{effect.name, "plasticity"};
      if (effect.name == "base-roughness" || effect.name == "stiffness") pair = {"plasticity", effect.name};
      const auto name = ModelSpec{pair}.name();
      CHECK(std::any_of(d.candidates.begin(), d.candidates.end(), [&](const CandidateScore& c) { return c.model.name() == name; }));
    }
  }

  TEST_CASE("the truth not among the candidates: 'none of the candidates'") {
    StandInSimulator simulator;
    DiagnosisOptions options = quick();
    options.candidates = {"psd", "capillary"};
    options.try_pairs = false;
    EmulatorSet emulators(simulator, options);
    const auto p = find_effect(simulator.effects(), "plasticity").parameters.front();
    const auto d = diagnose(emulators, measure(simulator, ModelSpec{{"plasticity"}}, with(centre_theta, {p.from_unit(1.0)}), 8), options);
    INFO(d.verdict.explanation);
    CHECK(d.verdict.kind == "none-of-the-candidates");
    CHECK(d.candidates.size() == 2);
  }

  TEST_CASE("emulators are built once per model and the baseline's runs are reused by candidates with an off value") {
    StandInSimulator simulator;
    DiagnosisOptions options = quick();
    options.runs_per_dimension = 5;
    options.min_runs = 10;
    EmulatorSet emulators(simulator, options);
    (void)emulators.get(ModelSpec{});
    CHECK(simulator.simulations() == 20 + 4);  // max(10, 5 x 4), plus a fifth replicated
    (void)emulators.get(ModelSpec{{"capillary"}});
    // 25 wanted, 12 of them counted from the 24 reused baseline runs: 13 new + 3 replicates.
    CHECK(simulator.simulations() == 24 + 16);
    (void)emulators.get(ModelSpec{{"capillary"}});
    CHECK(simulator.simulations() == 40);
    (void)emulators.get(ModelSpec{{"rolling-epsd"}});  // no off value: no reuse
    CHECK(simulator.simulations() == 40 + 25 + 5);
    CHECK(emulators.get(ModelSpec{{"capillary"}}).runs() == 40);
    // A pair reuses the baseline's runs and each member's own runs (at the partner's off value)
    // on top of its own design, whose size is that of a model without the members' runs.
    (void)emulators.get(ModelSpec{{"plasticity"}});
    CHECK(simulator.simulations() == 70 + 16);
    (void)emulators.get(ModelSpec{{"capillary", "plasticity"}});
    // 30 wanted, 12 counted from the baseline's runs: 18 new + 3 replicates.
    CHECK(simulator.simulations() == 86 + 21);
    CHECK(emulators.get(ModelSpec{{"capillary", "plasticity"}}).runs() == 24 + 16 + 16 + 21);
    // rolling-epsd has no off value: its runs are runs of rolling-epsd+capillary at capillary
    // off, but capillary's are not runs of the pair, and no baseline run is.
    (void)emulators.get(ModelSpec{{"rolling-epsd", "capillary"}});
    CHECK(emulators.get(ModelSpec{{"rolling-epsd", "capillary"}}).runs() == 30 + (30 + 6));
  }

  TEST_CASE("the same seed gives the same diagnosis; confirmation simulates both optima") {
    StandInSimulator simulator;
    const DiagnosisOptions options = quick();
    const auto p = find_effect(simulator.effects(), "base-roughness").parameters.front();
    const auto m = measure(simulator, ModelSpec{{"base-roughness"}}, with(centre_theta, {p.from_unit(0.9)}), 3);
    EmulatorSet first(simulator, options), second(simulator, options);
    auto a = diagnose(first, m, options);
    const auto b = diagnose(second, m, options);
    CHECK(a.verdict.kind == b.verdict.kind);
    CHECK(a.chosen.parameters == b.chosen.parameters);
    CHECK(a.gap.before == b.gap.before);
    CHECK(a.gap.after_low == b.gap.after_low);
    confirm(first, a, 99);
    CHECK(std::isfinite(a.confirmed.gap_before));
    CHECK(std::isfinite(a.confirmed.gap_after));
    CHECK(a.confirmed.gap_after < a.confirmed.gap_before);
    // The stand-in's emulators are good at the optimum; a run that missed by more would be flagged.
    CHECK(confirmation_agrees(a));
    CHECK(confirmation_agrees(b));  // not confirmed yet: nothing to disagree with
    a.confirmed.gap_after = a.chosen.gap + confirmation_gap_tolerance + 0.5;
    CHECK_FALSE(confirmation_agrees(a));
  }

  TEST_CASE("bad measurements are refused naming the observable") {
    StandInSimulator simulator;
    const DiagnosisOptions options = quick();
    EmulatorSet emulators(simulator, options);
    std::vector<Measurement> m{{{"repose-funnel", "particles=999", "repose_angle", "deg"}, 35.0, 0.5, 1}};
    CHECK_THROWS_WITH_AS((void)diagnose(emulators, m, options), doctest::Contains("repose-funnel[particles=999]/repose_angle"), InputError);
    m = {{simulator.observables().front(), 35.0, 0.0, 1}};
    CHECK_THROWS_WITH_AS((void)diagnose(emulators, m, options), doctest::Contains("sd > 0"), InputError);
  }
}

namespace {

// Two parameters, observables y1, y2 (measured) and y3 (a condition not measured). Effects
// "alpha" and "beta" move y1 and y2 alike but y3 in opposite directions; theta moves y1 and y2
// along directions that neither effect's signature lies in.
class TwinLookalikes final : public Simulator {
 public:
  std::string describe() const override { return "two look-alike effects"; }
  std::vector<ObservableId> observables() const override {
    return {{"a", "", "y1", "1"}, {"a", "", "y2", "1"}, {"a", "", "y4", "1"}, {"b", "h=1", "y3", "1"}};
  }
  std::vector<Parameter> calibration_parameters() const override { return {{"t1", 0.0, 1.0, "1"}, {"t2", 0.0, 1.0, "1"}}; }
  std::vector<Effect> effects() const override {
    return {{"alpha", "", {{"pa", 0.0, 1.0, "1", 0.0}}}, {"beta", "", {{"pb", 0.0, 1.0, "1", 0.0}}}};
  }
  RunOutputs simulate(const ModelSpec& model, const Eigen::MatrixXd& points, std::uint64_t, const std::string&) override {
    RunOutputs out(points.rows(), 4);
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const double t1 = points(i, 0), t2 = points(i, 1);
      double y1 = t1, y2 = t2, y4 = t1 + t2, y3 = 0.0;
      for (std::size_t e = 0; e < model.effects.size(); ++e) {
        const double phi = points(i, 2 + static_cast<Eigen::Index>(e));
        y1 += 0.0;
        y2 += 0.0;
        y4 += -phi;  // both effects lower y4 relative to t1 + t2
        y3 += model.effects[e] == "alpha" ? phi : -phi;
      }
      out.value.row(i) << y1, y2, y4, y3;
    }
    return out;
  }
};

}  // namespace

TEST_SUITE("diagnosis") {
  TEST_CASE("two candidates alike on what was measured: 'not identifiable', and the unmeasured condition that separates them") {
    TwinLookalikes simulator;
    DiagnosisOptions options = quick();
    options.try_pairs = false;
    EmulatorSet emulators(simulator, options);
    const auto ids = simulator.observables();
    // Truth: t = (0.5, 0.5), alpha = 0.6: y1 0.5, y2 0.5, y4 0.4; y3 (0.6) is not measured.
    const std::vector<Measurement> m{{ids[0], 0.5, 0.01, 1}, {ids[1], 0.5, 0.01, 1}, {ids[2], 0.4, 0.01, 1}};
    const auto d = diagnose(emulators, m, options);
    INFO(d.verdict.explanation);
    CHECK(d.verdict.kind == "not-identifiable");
    REQUIRE(!d.verdict.separating_observables.empty());
    CHECK(d.verdict.separating_observables.front().first == "b[h=1]/y3");
    // The unmeasured y3 is also what tells each candidate from the baseline.
    REQUIRE(d.informative.size() == 2);
    for (const auto& i : d.informative) {
      CHECK(i.observable == "b[h=1]/y3");
      CHECK(i.separation > 3.0);
    }
  }
}

namespace {

// A rig with a limit, like the tilting plate: y2 (an angle) is reported as a lower bound 60
// once it would exceed 60. The effect "rough" raises y2 a lot and y3 a little; "soft" moves y3
// only. Seed noise 0.3 on y2, 0.01 on the others.
class LimitedRig : public Simulator {
 public:
  static constexpr double limit = 60.0;
  std::string describe() const override { return "a rig that stops at 60"; }
  std::vector<ObservableId> observables() const override {
    return {{"a", "", "y1", "1"}, {"slope", "", "y2", "deg"}, {"a", "", "y3", "1"}};
  }
  std::vector<Parameter> calibration_parameters() const override { return {{"t", 0.0, 1.0, "1"}}; }
  std::vector<Effect> effects() const override {
    return {{"rough", "", {{"pr", 0.0, 1.0, "1", 0.0}}}, {"soft", "", {{"ps", 0.0, 1.0, "1", 0.0}}}};
  }
  static double angle(double t, double rough) { return 30.0 + 10.0 * t + 40.0 * rough; }
  RunOutputs simulate(const ModelSpec& model, const Eigen::MatrixXd& points, std::uint64_t seed, const std::string&) override {
    RunOutputs out(points.rows(), 3);
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      SeededRandom random(seed + static_cast<std::uint64_t>(i));
      const double t = points(i, 0);
      double rough = 0.0, soft = 0.0;
      for (std::size_t e = 0; e < model.effects.size(); ++e) (model.effects[e] == "rough" ? rough : soft) = points(i, 1 + static_cast<Eigen::Index>(e));
      const double y2 = angle(t, rough) + 0.3 * (random.uniform() - 0.5) * 3.46;
      out.value(i, 0) = t + 0.01 * (random.uniform() - 0.5) * 3.46;
      out.value(i, 1) = std::min(y2, limit);
      out.lower_bound(i, 1) = y2 > limit;
      out.value(i, 2) = 1.0 + 0.5 * t + 0.2 * rough + soft + 0.01 * (random.uniform() - 0.5) * 3.46;
    }
    return out;
  }
};

}  // namespace

TEST_SUITE("diagnosis") {
  TEST_CASE("censored outputs: the emulator climbs past the rig's limit instead of flattening at it") {
    LimitedRig rig;
    EmulatorSet emulators(rig, quick());
    const ModelEmulator& rough = emulators.get(ModelSpec{{"rough"}});
    // At t = 1, rough = 1 the rig's angle would be 80: every run there says only "> 60".
    Eigen::VectorXd corner(2);
    corner << 1.0, 1.0;
    const double predicted = rough.predict(corner).mean(1);
    INFO("predicted ", predicted);
    CHECK(predicted > 66.0);
    // Below the limit the surface is the uncensored one.
    Eigen::VectorXd low(2);
    low << 0.5, 0.2;
    CHECK(rough.predict(low).mean(1) == doctest::Approx(LimitedRig::angle(0.5, 0.2)).epsilon(0.03));
  }

  TEST_CASE("an emulator of a response rougher than its runs resolve adds its leave-one-out error to its variance") {
    // A plane with a bump a fifth of the box wide, 20 runs in 2-D plus 4 repeats (as the
    // diagnosis's designs are): the repeats pin the nugget near the tiny seed noise and the
    // Gaussian process is overconfident between the runs. Leave-one-out sees the error only
    // where runs sample the bump, so over six designs it corrects a part, never too much.
    // (GaussianProcessLeaveOneOut::excess_variance itself is checked in gaussian_process.)
    const auto response = [](double a, double b) { return 2.0 * a + b + std::exp(-(std::pow(a - 0.7, 2) + std::pow(b - 0.3, 2)) / 0.03); };
    double error2 = 0.0, variance = 0.0, latent = 0.0;  // over the designs and fresh points
    int floored = 0;
    for (std::uint64_t design_seed = 51; design_seed < 57; ++design_seed) {
      const Eigen::MatrixXd design = (latin_hypercube(2, 20, design_seed).coded.array() + 1.0) * 0.5;
      Eigen::MatrixXd unit(24, 2);
      unit.topRows(20) = design;
      unit.bottomRows(4) = design.topRows(4);
      RunOutputs outputs(unit.rows(), 1);
      SeededRandom random(design_seed);
      for (Eigen::Index i = 0; i < unit.rows(); ++i) outputs.value(i, 0) = response(unit(i, 0), unit(i, 1)) + 0.01 * random.standard_normal();
      ModelEmulator emulator(ModelSpec{}, {{"a", 0.0, 1.0, "1"}, {"b", 0.0, 1.0, "1"}}, {{"rig", "", "y", "1"}});
      emulator.fit(unit, outputs, 53);
      const double approximation = emulator.approximation_variance(0);
      floored += approximation > 0.0 ? 1 : 0;
      SeededRandom fresh(54);
      for (int i = 0; i < 400; ++i) {
        Eigen::VectorXd u(2);
        u << fresh.uniform(), fresh.uniform();
        const auto p = emulator.predict(u);
        error2 += std::pow(p.mean(0) - response(u(0), u(1)), 2);
        variance += p.variance(0);
        latent += p.variance(0) - approximation;
      }
    }
    MESSAGE("mean squared error over mean variance: " << error2 / latent << " latent only, " << error2 / variance
                                                      << " with the approximation variance; floored in " << floored << " of 6");
    CHECK(floored >= 1);
    CHECK(error2 / latent > 1.5);                         // the latent variance alone is too small
    CHECK(error2 / variance < 0.97 * (error2 / latent));  // every prediction carries the floor
    CHECK(error2 / variance > 1.0);                       // which does not overcorrect
  }

  TEST_CASE("the emulator check: each observable's spread, seed noise and leave-one-out calibration") {
    // Two observables on 20 runs in 2-D plus 4 repeats: a plane that spans 3 units with seed
    // noise of sd 0.2, and pure noise of sd 0.5 that no parameter moves.
    const Eigen::MatrixXd design = (latin_hypercube(2, 20, 61).coded.array() + 1.0) * 0.5;
    Eigen::MatrixXd unit(24, 2);
    unit.topRows(20) = design;
    unit.bottomRows(4) = design.topRows(4);
    RunOutputs outputs(unit.rows(), 2);
    SeededRandom random(62);
    for (Eigen::Index i = 0; i < unit.rows(); ++i) {
      outputs.value(i, 0) = 2.0 * unit(i, 0) + unit(i, 1) + 0.2 * random.standard_normal();
      outputs.value(i, 1) = 0.5 * random.standard_normal();
    }
    outputs.value(5, 1) = std::nan("");  // a run that did not measure it
    ModelEmulator emulator(ModelSpec{}, {{"a", 0.0, 1.0, "1"}, {"b", 0.0, 1.0, "1"}}, {{"rig", "", "plane", "1"}, {"rig", "", "noise", "1"}});
    emulator.fit(unit, outputs, 63);
    const EmulatorQuality plane = emulator.quality(0), noise = emulator.quality(1);
    MESSAGE("plane: spread " << plane.spread_sd << ", seed noise " << plane.seed_noise_sd << ", rms z " << plane.leave_one_out_rms_z
                             << "; noise: spread " << noise.spread_sd << ", seed noise " << noise.seed_noise_sd);
    CHECK(plane.model == "baseline");
    CHECK(plane.observable == emulator.observables()[0].label());
    CHECK(plane.runs == 24);
    CHECK(noise.runs == 23);
    CHECK(plane.spread_sd > 0.5);
    CHECK(plane.seed_noise_sd > 0.1);
    CHECK(plane.seed_noise_sd < 0.4);
    CHECK(plane.seed_noise_sd / plane.spread_sd < 0.4);  // the runs resolve the plane
    CHECK(plane.leave_one_out_rms_z > 0.6);               // a well-specified fit is calibrated
    CHECK(plane.leave_one_out_rms_z < 1.5);
    CHECK(noise.seed_noise_sd / noise.spread_sd > 0.7);  // the runs are all noise
    CHECK(plane.approximation_sd == doctest::Approx(std::sqrt(emulator.approximation_variance(0))));
  }

  TEST_CASE("censored measurements: a bound the baseline cannot reach names the effect; one it exceeds costs nothing") {
    LimitedRig rig;
    DiagnosisOptions options = quick();
    EmulatorSet emulators(rig, options);
    const auto ids = rig.observables();
    // Truth t = 0.5, rough = 0.8: y2 would be 67, so the rig reports "> 60".
    const std::vector<Measurement> rough{{ids[0], 0.5, 0.02, 1}, {ids[1], 60.0, 1.0, 1, true}, {ids[2], 1.41, 0.02, 1}};
    const auto d = diagnose(emulators, rough, options);
    INFO(d.verdict.explanation);
    CHECK(d.verdict.kind == "effect");
    CHECK(d.verdict.effects == std::vector<std::string>{"rough"});
    CHECK(d.baseline.z[1] > 5.0);          // the baseline's best angle is about 35, far below the bound
    CHECK(d.chosen.z[1] == 0.0);           // the rough model's prediction clears it
    CHECK(d.chosen.predicted[1] > 60.0);
    // No effect: t = 0.5 gives 35; "> 32" is consistent and must neither mislead nor inflate the gap.
    const std::vector<Measurement> plain{{ids[0], 0.5, 0.02, 1}, {ids[1], 32.0, 1.0, 1, true}, {ids[2], 1.25, 0.02, 1}};
    const auto none = diagnose(emulators, plain, options);
    INFO(none.verdict.explanation);
    CHECK(none.verdict.kind == "no-effect-needed");
    CHECK(none.baseline.z[1] == 0.0);
  }
}

TEST_SUITE("diagnosis") {
  TEST_CASE("twins: categories drawn, measurements without the truth, scoring rules") {
    StandInSimulator simulator;
    TwinOptions options;
    options.cases = 40;
    options.seed = 3;
    const auto cases = generate_twins(simulator, options);
    REQUIRE(cases.size() == 40);
    int none = 0, one = 0, two = 0, decoy = 0;
    for (const auto& c : cases) {
      none += c.answer.category == "none";
      one += c.answer.category == "effect";
      two += c.answer.category == "two-effects";
      decoy += c.answer.category == "decoy";
      CHECK(c.measurements.size() == simulator.observables().size());
      if (c.answer.category != "none") CHECK(c.answer.magnitude >= options.minimum_magnitude);
    }
    CHECK(none + one + two + decoy == 40);
    CHECK(none > 0);
    CHECK(one > 0);
    CHECK(two > 0);
    CHECK(decoy > 0);
    // The same seed draws the same suite.
    const auto again = generate_twins(simulator, options);
    CHECK(again[7].answer.parameters == cases[7].answer.parameters);
    CHECK(again[7].measurements[3].value == cases[7].measurements[3].value);

    TwinAnswer answer;
    answer.category = "decoy";
    answer.accepted = {"none", "not-identifiable"};
    Diagnosis d;
    d.verdict.kind = "not-identifiable";
    d.verdict.effects = {"psd", "capillary"};
    d.verdict.ranking = {"psd", "capillary", "none"};
    CHECK(score_case(answer, d, nullptr).top1);
    answer = {};
    answer.category = "effect";
    answer.truth = ModelSpec{{"capillary"}};
    answer.accepted = {"capillary"};
    auto outcome = score_case(answer, d, nullptr);
    CHECK_FALSE(outcome.top1);
    CHECK(outcome.top2);  // named in the not-identifiable pair
    const auto summary = summarise({outcome, score_case(answer, d, nullptr)});
    CHECK(summary.top1 == 0.0);
    CHECK(summary.top2 == 1.0);
    CHECK(summary.confusion.size() == 1);
  }

  TEST_CASE("twin summaries: the figures over the effect cases whose baseline leaves a held-out gap") {
    // Five effect cases with held-out G before 1.2, 1.8, 2.5, 3.5 and NaN (no held-out
    // observable), and a "none" case with a large gap, which no effect figure counts.
    std::vector<TwinOutcome> outcomes;
    const auto add = [&](const std::string& category, double before, double shrinkage, bool named) {
      TwinOutcome o;
      o.answer.category = category;
      o.answer.magnitude = category == "none" ? 0.0 : 0.5;
      o.verdict = named ? "psd" : "none";
      o.top1 = named;
      o.held_out_before = before;
      o.shrinkage = shrinkage;
      outcomes.push_back(o);
    };
    add("effect", 1.2, 0.0, false);
    add("effect", 1.8, 0.1, true);
    add("effect", 2.5, 0.6, true);
    add("two-effects", 3.5, 0.2, false);
    add("effect", std::nan(""), 0.0, false);
    add("none", 4.0, 0.0, false);
    const auto s = summarise(outcomes);
    CHECK(s.effect_cases == 5);
    CHECK(s.median_shrinkage == doctest::Approx(0.1));
    CHECK(s.visible_cases == 2);
    CHECK(s.visible_top1 == doctest::Approx(0.5));
    CHECK(s.visible_median_shrinkage == doctest::Approx(0.4));
    REQUIRE(s.power_by_gap.size() == 4);
    CHECK(s.power_by_gap[0].first == "below 1.5");
    CHECK(s.power_by_gap[0].second == std::pair<int, int>{0, 1});
    CHECK(s.power_by_gap[1].second == std::pair<int, int>{1, 1});
    CHECK(s.power_by_gap[2].second == std::pair<int, int>{1, 1});
    CHECK(s.power_by_gap[3].first == "3 or more");
    CHECK(s.power_by_gap[3].second == std::pair<int, int>{0, 1});
  }
}

TEST_SUITE("diagnosis") {
  TEST_CASE("twins with repeats: the mean of the repeats, its sd, and the seed noise averaged down") {
    StandInSimulator simulator;
    StandInSimulator noiseless(0.0);
    const auto ids = simulator.observables();
    const auto tau = simulator.seed_noise_sd();
    TwinOptions options;
    options.cases = 40;
    options.seed = 11;
    const auto sd = twin_measurement_sd(simulator, options);
    double spread_ratio = 0.0;  // sum of (the repeats' sample variance / one repeat's total variance)
    // Mean square of (measured - noise-free truth) in units of one repeat's total sd.
    const auto mean_square_error = [&](const std::vector<TwinCase>& cases, int repeats) {
      double sum = 0.0;
      int n = 0;
      for (const auto& c : cases) {
        Eigen::MatrixXd x(1, static_cast<Eigen::Index>(c.answer.parameters.size()));
        for (std::size_t j = 0; j < c.answer.parameters.size(); ++j) x(0, static_cast<Eigen::Index>(j)) = c.answer.parameters[j];
        const Eigen::MatrixXd exact = noiseless.simulate(c.answer.truth, x, 1, "exact").value;
        REQUIRE(c.measurements.size() == ids.size());
        for (std::size_t k = 0; k < ids.size(); ++k) {
          const auto& m = c.measurements[k];
          CHECK(m.repeats == repeats);
          if (repeats == 1) {
            CHECK(m.sd == doctest::Approx(sd[k]));
            CHECK_FALSE(m.sd_from_repeats);
          } else {
            // The sd a laboratory reports: that of the repeats, holding the truth's seed scatter.
            CHECK(m.sd_from_repeats);
            spread_ratio += m.sd * m.sd * repeats / (sd[k] * sd[k] + tau[k] * tau[k]);
          }
          const double error = (m.value - exact(0, static_cast<Eigen::Index>(k))) / std::hypot(sd[k], tau[k]);
          sum += error * error;
          ++n;
        }
      }
      return sum / n;
    };
    const auto single = generate_twins(simulator, options);
    options.repeats = 4;
    const auto averaged = generate_twins(simulator, options);
    // The same truths (the repeats change only the measurements) ...
    for (std::size_t c = 0; c < single.size(); ++c) CHECK(averaged[c].answer.parameters == single[c].answer.parameters);
    // ... measured with a quarter of the variance: about 1 and 0.25 over 40 x 13 draws.
    const double one = mean_square_error(single, 1), four = mean_square_error(averaged, 4);
    CHECK(one == doctest::Approx(1.0).epsilon(0.3));
    CHECK(four == doctest::Approx(0.25).epsilon(0.3));
    // ... and reported with the repeats' own spread: its variance about one repeat's (instrument
    // and seed noise), 1 on average (sd of the mean about 0.04 over 40 x 13 draws of 3 dof).
    CHECK(spread_ratio / static_cast<double>(averaged.size() * ids.size()) == doctest::Approx(1.0).epsilon(0.15));
  }

  TEST_CASE("an sd from the repeats holds the test's own scatter: the seed noise is added only to an instrument's sd, and floors the other") {
    StandInSimulator simulator;
    DiagnosisOptions options = quick();
    options.bootstrap = 0;
    EmulatorSet emulators(simulator, options);
    auto instrument = measure(simulator, ModelSpec{}, {0.6, 0.035, 0.7, 0.4}, 77);
    for (auto& m : instrument) m.repeats = 4;
    auto from_repeats = instrument;
    for (auto& m : from_repeats) m.sd_from_repeats = true;
    // A spread from the repeats far below the seed noise (a few repeats that happened to agree)
    // is floored at tau^2 / n.
    from_repeats.front().sd *= 1e-3;
    const auto a = diagnose(emulators, instrument, options);
    const auto b = diagnose(emulators, from_repeats, options);
    const ModelEmulator& baseline = emulators.get(ModelSpec{});
    const auto at = [&](const Fit& f) { return baseline.predict(Eigen::Map<const Eigen::VectorXd>(f.unit_point.data(), static_cast<Eigen::Index>(f.unit_point.size()))); };
    const auto pa = at(a.baseline), pb = at(b.baseline);
    for (std::size_t i = 0; i < instrument.size(); ++i) {
      const auto c = static_cast<std::size_t>(a.measured_columns[i]);
      const auto col = static_cast<Eigen::Index>(c);
      const double s2 = instrument[i].sd * instrument[i].sd;
      INFO(instrument[i].id.label());
      REQUIRE(pa.noise(col) > 0.05 * s2);  // the seed noise is large enough to tell
      CHECK(a.baseline.prediction_sd[c] * a.baseline.prediction_sd[c] == doctest::Approx(s2 + pa.variance(col) + pa.noise(col) / 4));
      const double reported = std::max(from_repeats[i].sd * from_repeats[i].sd, pb.noise(col) / 4);
      CHECK(b.baseline.prediction_sd[c] * b.baseline.prediction_sd[c] == doctest::Approx(reported + pb.variance(col)));
      if (i == 0) REQUIRE(reported == pb.noise(col) / 4);  // the floor is what this row tests
    }
    CHECK(to_json(b).at("measurements").items("measurements").front().at("sd_from_repeats").as_bool());
  }
}
