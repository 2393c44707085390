// SPDX-License-Identifier: MIT
#pragma once
// The diagnosis's simulator on the DEM experiments: a diagnosis suite (YAML; see
// examples/calibration/diagnosis/dem_small.yaml for every key) names the experiments, their
// fixed settings, the conditions of each, and the observables measured; every point of a
// model becomes one run per experiment condition through the campaign Runner, so runs are
// parallel, recorded in the store, reused by scene hash and seed across models, diagnoses and
// twin cases, and resumed after a crash.
//
// The catalog's effects become experiment parameters (core/experiments, soil_model.hpp):
//   psd             size_spread s > 0: size_distribution=sieve with three classes of diameters
//                   d0 (1-s .. 1-s/3), (1-s/3 .. 1+s/3), (1+s/3 .. 1+s), mass 1/4, 1/2, 1/4
//                   (d0 = twice the particle_radius)
//   rolling-epsd    rolling_model=epsd, rolling_damping_ratio
//   capillary       liquid_bridge_volume_ratio (soil-soil bridges; surface tension 0.072 N/m)
//   plasticity      plasticity_ratio
//   base-roughness  base_roughness (glued soil spheres on the steel the soil rests on)
//   stiffness       soil_shear_modulus = 1.15e7 Pa x 10^stiffness_log_ratio
// and one decoy a twin may hide: decoy-friction, soil_friction = 0.6 + soil_friction_shift.
#include <filesystem>
#include <string>
#include <vector>

#include "campaign.hpp"
#include "runner.hpp"
#include "tilth_calibrate/diagnosis.hpp"

namespace tilth::calibration::campaign {

struct DiagnosisSuite {
  std::filesystem::path file;
  std::string name;
  std::string description;
  struct Group {
    std::string experiment;
    Settings conditions;  // key=value of this condition
    std::vector<std::string> observables;
    std::string condition_text() const;  // "key=value,key=value" sorted
  };
  std::vector<std::pair<std::string, Settings>> settings;  // fixed, per experiment
  std::vector<Group> groups;
  std::vector<diagnosis::Parameter> calibration;  // theta
  int runs_per_dimension = 10;
  int min_runs = 20;
  [[nodiscard]] Settings settings_for(const std::string& experiment) const;
};

// Reads and checks a suite: every experiment exists, every setting and condition resolves
// with the experiment's parameters, calibration parameters are parameters of every experiment
// with ranges inside their valid ranges. Throws CampaignError naming file, line and key.
[[nodiscard]] DiagnosisSuite load_diagnosis_suite(const std::filesystem::path& file);
// The embedded small suite (dem_small.yaml), written into `directory`; returns its path.
[[nodiscard]] std::filesystem::path write_embedded_suite(const std::filesystem::path& directory);

class DemSimulator final : public diagnosis::Simulator {
 public:
  DemSimulator(DiagnosisSuite suite, Runner& runner);
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] std::vector<diagnosis::ObservableId> observables() const override;
  [[nodiscard]] std::vector<diagnosis::Parameter> calibration_parameters() const override { return suite_.calibration; }
  [[nodiscard]] std::vector<diagnosis::Effect> effects() const override;
  [[nodiscard]] std::vector<diagnosis::Effect> truth_effects() const override;
  [[nodiscard]] diagnosis::RunOutputs simulate(const diagnosis::ModelSpec& model, const Eigen::MatrixXd& points, std::uint64_t seed,
                                         const std::string& stage) override;
  // The experiment settings of one point of a model in one group (for reports and tests).
  [[nodiscard]] Settings settings_of(const diagnosis::ModelSpec& model, const std::vector<double>& point, const DiagnosisSuite::Group& group) const;
  [[nodiscard]] const std::vector<std::string>& failures() const { return failures_; }

 private:
  DiagnosisSuite suite_;
  Runner& runner_;
  std::vector<std::string> failures_;
};

}  // namespace tilth::calibration::campaign
