// SPDX-License-Identifier: MIT
// Linear spring-dashpot contact with a constant cohesive force, as a third party would write
// it: one inline per-contact function, the batch loop from tilth's adapter.
//   F_n = k_n delta - c_n v_n - F_c         (delta > 0; F_c attracts while touching)
//   F_t = -k_t delta_t - c_t v_t, |F_t| <= mu |k_n delta|
// Parameters: normal_stiffness k_n (N/m), restitution e, friction mu, cohesion_force F_c (N).
// History: delta_t (3 doubles).
#include <tilth/plugin/hertzian.hpp>

#include <cmath>
#include <numbers>

namespace {

class LinearCohesion final : public tilth::plugin::PairwiseContactModel<LinearCohesion> {
 public:
  explicit LinearCohesion(const tilth::abi::PairSetup& setup) {
    tilth::plugin::ParameterReader parameters(setup.parameters);
    normal_stiffness_ = parameters.number("normal_stiffness", 1e-9, 1e15);
    const double restitution = parameters.number("restitution", 1e-6, 1.0);
    friction_ = parameters.number("friction", 0.0, 1e6);
    cohesion_force_ = parameters.number_or("cohesion_force", 0.0, 0.0, 1e6);
    parameters.finish("normal_stiffness, restitution, friction, cohesion_force");
    // Damping ratio that gives restitution e for a linear oscillator: zeta = -ln e / sqrt(pi^2 + ln^2 e).
    const double log_e = std::log(restitution);
    damping_ratio_ = -log_e / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e);
  }
  [[nodiscard]] std::size_t history_slots() const noexcept override { return 3; }
  [[nodiscard]] double critical_time_step(double, double mass) const noexcept override {
    // A fifth of the contact's natural period / (2 pi), sqrt(m* / k), for two equal spheres
    // (m* = m / 2; against a wall m* = m, a longer step).
    return 0.2 * std::sqrt(0.5 * mass / normal_stiffness_);
  }

  void contact(const tilth::plugin::ContactState& c, tilth::plugin::ContactResult out, double* history) const noexcept {
    for (int k = 0; k < 3; ++k) out.force[k] = out.torque_i[k] = out.torque_j[k] = 0.0;
    if (c.overlap <= 0.0) {
      for (int k = 0; k < 3; ++k) history[k] = 0.0;
      return;
    }
    const double* n = c.normal;
    const double* v = c.relative_velocity;
    const double v_n = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
    const double damping = 2.0 * damping_ratio_ * std::sqrt(normal_stiffness_ * c.effective_mass);
    const double elastic = normal_stiffness_ * c.overlap;
    const double normal_force = elastic - damping * v_n - cohesion_force_;
    for (int k = 0; k < 3; ++k) out.force[k] = normal_force * n[k];
    const double v_t[3] = {v[0] - v_n * n[0], v[1] - v_n * n[1], v[2] - v_n * n[2]};
    const double tangential_stiffness = 2.0 / 7.0 * normal_stiffness_;
    tilth::plugin::TangentialSpring::apply(n, v_t, c.time_step, tangential_stiffness,
                                           -2.0 * damping_ratio_ * std::sqrt(tangential_stiffness * c.effective_mass),
                                           friction_ * elastic, history, out.force);
  }

 private:
  double normal_stiffness_{}, damping_ratio_{}, friction_{}, cohesion_force_{};
};

constexpr tilth::plugin::ContactModelFactoryFor<LinearCohesion> factory{
    "linear_cohesion", "linear spring-dashpot with a constant cohesive force (example third-party plugin)"};

tilth::abi::Status register_linear_cohesion(tilth::abi::Registry& registry, tilth::abi::MessageBuffer) {
  return registry.add_contact_model(factory);
}

}  // namespace

TILTH_PLUGIN("example-linear-cohesion", "1.0.0", register_linear_cohesion)
