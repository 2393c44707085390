// SPDX-License-Identifier: MIT
// The analytic stand-in simulator (standin_simulator.hpp).
#include "tilth_calibrate/standin_simulator.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "tilth_calibrate/errors.hpp"
#include "tilth_calibrate/random.hpp"

namespace tilth::calibration::diagnosis {

namespace {

constexpr int observable_count = 13;
using Row = std::array<double, observable_count>;

struct Observable {
  const char* experiment;
  const char* condition;
  const char* name;
  const char* unit;
  double base;   // value at the centre of the calibration box, no effect
  double scale;  // the unit of the signatures below
  double noise;  // seed-to-seed sd of one run, in scale units
};

// Two pile sizes, two drop heights, one tilt rate: the condition series of experiments.md.
constexpr std::array<Observable, observable_count> table{{
    {"repose-funnel", "particles=1500", "repose_angle", "deg", 36.0, 3.0, 0.15},
    {"repose-funnel", "particles=1500", "flank_curvature", "1/m", 0.0, 4.0, 0.25},
    {"repose-funnel", "particles=1500", "toe_runout", "m", 0.012, 0.003, 0.2},
    {"repose-funnel", "particles=1500", "bulk_density", "kg/m^3", 1500.0, 40.0, 0.1},
    {"repose-funnel", "particles=3000", "repose_angle", "deg", 35.0, 3.0, 0.15},
    {"repose-funnel", "particles=3000", "flank_curvature", "1/m", 0.0, 4.0, 0.25},
    {"repose-funnel", "particles=3000", "toe_runout", "m", 0.015, 0.003, 0.2},
    {"repose-funnel", "particles=3000", "bulk_density", "kg/m^3", 1520.0, 40.0, 0.1},
    {"rod-drop", "drop_height=0.05", "insertion_depth", "m", 0.015, 0.003, 0.1},
    {"rod-drop", "drop_height=0.05", "peak_deceleration", "m/s^2", 100.0, 20.0, 0.1},
    {"rod-drop", "drop_height=0.2", "insertion_depth", "m", 0.022, 0.003, 0.1},
    {"rod-drop", "drop_height=0.2", "peak_deceleration", "m/s^2", 180.0, 20.0, 0.1},
    {"slope-friction", "", "sliding_angle", "deg", 22.0, 2.0, 0.15},
}};

// Sensitivity to each calibration parameter (G, C, E, A), in scale units over its range.
constexpr std::array<std::array<double, 4>, observable_count> theta_sensitivity{{
    {1.2, 1.5, 0.4, -0.3},   {0.8, -0.3, 0.1, 0.0},  {-0.6, -0.8, -1.0, 0.5}, {-0.7, -0.5, 0.0, 0.2},
    {0.8, 1.6, 0.3, -0.3},   {0.5, -0.4, 0.1, 0.0},  {-0.5, -0.9, -1.1, 0.6}, {-0.5, -0.5, 0.0, 0.2},
    {-0.4, -0.3, -0.2, 0.1}, {0.3, 0.2, 0.1, -0.4},  {-0.3, -0.3, -0.3, 0.2}, {0.3, 0.2, 0.1, -0.5},
    {0.3, 0.1, 1.6, 0.0},
}};

struct Signature {
  const char* effect;
  Row change;  // at full magnitude, in scale units
};

const std::array<Signature, 6>& signatures() {
  static const std::array<Signature, 6> s{{
      {"psd", {-0.4, 1.0, 0.6, 1.8, -0.3, 1.2, 0.7, 1.8, -0.4, 0.3, -0.4, 0.3, 0.0}},
      {"rolling-epsd", {0.2, -0.8, -0.2, 0.3, 0.9, -1.2, -0.5, 0.3, 0.0, 0.6, 0.0, 0.6, 0.0}},
      {"capillary", {1.8, 1.2, -0.5, -0.8, 0.6, 0.4, -0.2, -0.4, -0.6, 0.2, -0.4, 0.1, 0.4}},
      {"plasticity", {0.3, 0.0, -0.6, 0.4, 0.3, 0.0, -0.6, 0.4, 1.2, -1.4, 0.9, -1.0, 0.0}},
      {"base-roughness", {0.3, -1.0, -1.6, 0.0, 0.2, -0.8, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.5}},
      {"stiffness", {-0.2, 0.0, 0.3, -0.3, -0.2, 0.0, 0.3, -0.3, -0.8, 1.8, -1.1, 2.2, 0.0}},
  }};
  return s;
}

// Monotone, nonlinear response to a parameter in [0, 1].
double shape(double u) { return u + 0.25 * std::sin(M_PI * u) - 0.5; }

}  // namespace

StandInSimulator::StandInSimulator(double noise_scale) : noise_scale_(noise_scale) {}

std::string StandInSimulator::describe() const {
  return fmt::format("analytic stand-in (13 observables in 5 experiment conditions, seed noise x {})", noise_scale_);
}

std::vector<ObservableId> StandInSimulator::observables() const {
  std::vector<ObservableId> ids;
  for (const auto& o : table) ids.push_back({o.experiment, o.condition, o.name, o.unit});
  return ids;
}

std::vector<Parameter> StandInSimulator::calibration_parameters() const { return paper_calibration_parameters(); }

std::vector<Effect> StandInSimulator::effects() const { return effect_catalog(); }

std::vector<Effect> StandInSimulator::truth_effects() const {
  auto all = effect_catalog();
  all.push_back({"decoy-friction", "soil-soil friction off its assumed value: a change the calibrated G and C absorb",
                 {{"soil_friction_shift", 0.0, 0.4, "1", 0.0}}});
  return all;
}

std::vector<double> StandInSimulator::seed_noise_sd() const {
  std::vector<double> sd;
  for (const auto& o : table) sd.push_back(noise_scale_ * o.noise * o.scale);
  return sd;
}

RunOutputs StandInSimulator::simulate(const ModelSpec& model, const Eigen::MatrixXd& points, std::uint64_t seed,
                                      const std::string& /*stage*/) {
  const auto parameters = model_parameters(*this, model);
  if (points.cols() != static_cast<Eigen::Index>(parameters.size()))
    throw InputError(fmt::format("stand-in: {} takes {} parameters, got {}", model.name(), parameters.size(), points.cols()));
  const auto catalog = truth_effects();
  RunOutputs out(points.rows(), observable_count);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    ++simulations_;
    double u[4];
    for (int j = 0; j < 4; ++j) u[j] = parameters[static_cast<std::size_t>(j)].to_unit(points(i, j));
    // Per-run noise from the run's own seed, as a DEM run's spread comes from its seed.
    SeededRandom random(seed + static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL);
    for (int k = 0; k < observable_count; ++k) {
      const auto& o = table[static_cast<std::size_t>(k)];
      const auto& a = theta_sensitivity[static_cast<std::size_t>(k)];
      double v = 0.0;
      for (int j = 0; j < 4; ++j) v += a[static_cast<std::size_t>(j)] * shape(u[j]);
      v += 0.8 * a[1] * (u[0] - 0.5) * (u[1] - 0.5) + 0.5 * a[2] * (u[2] - 0.5) * (u[3] - 0.5);
      // Effects, their size coupled to the surface energy (a cohesive soil shows them more).
      int column = 4;
      for (const auto& name : model.effects) {
        const Parameter& p = find_effect(catalog, name).parameters.front();
        const double phi = p.to_unit(points(i, column++));
        double magnitude = std::isfinite(p.off_value) ? std::pow(phi, 0.85) : 0.5 + 0.5 * phi;
        magnitude *= 1.0 + 0.3 * (u[0] - 0.5);
        if (name == "decoy-friction") {
          v += magnitude * (0.6 * a[0] + 0.5 * a[1]);
          continue;
        }
        for (const auto& s : signatures())
          if (name == s.effect) v += magnitude * s.change[static_cast<std::size_t>(k)];
      }
      const double normal = random.standard_normal();
      out.value(i, k) = o.base + o.scale * (v + noise_scale_ * o.noise * normal);
    }
  }
  return out;
}

}  // namespace tilth::calibration::diagnosis
