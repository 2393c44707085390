// SPDX-License-Identifier: MIT
#pragma once
// An analytic stand-in for the DEM experiments, for testing the diagnosis's statistics fast
// (gap-diagnosis.md: "first tested fast on analytic stand-in simulators with known effects").
// It has the DEM suite's shape: the same calibration parameters (the paper's G, C, E, A), the
// same experiments, conditions and observables, and the same catalog names, each effect with
// its own signature across observables and conditions (e.g. capillary cohesion matters more
// for a small pile than a large one, unlike JKR's surface energy; base roughness shortens the
// toe run-out and raises the sliding angle; stiffness raises the rod's peak deceleration).
// The functions are smooth, nonlinear and coupled, plus seeded per-run noise like a DEM
// run's seed-to-seed spread; a decoy effect ("decoy-friction", soil-soil friction) lies almost
// in the span of the calibration parameters' own sensitivities. They are NOT physics: only a
// test bed whose truth is known exactly.
#include "tilth_calibrate/diagnosis.hpp"

namespace tilth::calibration::diagnosis {

class StandInSimulator final : public Simulator {
 public:
  // noise_scale multiplies every observable's seed noise (0: deterministic).
  explicit StandInSimulator(double noise_scale = 1.0);
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] std::vector<ObservableId> observables() const override;
  [[nodiscard]] std::vector<Parameter> calibration_parameters() const override;
  [[nodiscard]] std::vector<Effect> effects() const override;
  [[nodiscard]] std::vector<Effect> truth_effects() const override;
  [[nodiscard]] RunOutputs simulate(const ModelSpec& model, const Eigen::MatrixXd& points, std::uint64_t seed,
                                         const std::string& stage) override;
  // The seed-to-seed sd of one run of each observable (noise_scale included).
  [[nodiscard]] std::vector<double> seed_noise_sd() const;
  // Simulations asked for so far (for the tests of run reuse).
  [[nodiscard]] int simulations() const { return simulations_; }

 private:
  double noise_scale_;
  int simulations_ = 0;
};

}  // namespace tilth::calibration::diagnosis
