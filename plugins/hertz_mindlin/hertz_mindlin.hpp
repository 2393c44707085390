// SPDX-License-Identifier: MIT
#pragma once
// Hertz–Mindlin (no slip) with constant directional rolling torque (EDEM "type A"), as in
// the project's physics reference:
//   F_n = 4/3 E* sqrt(R*) delta^(3/2),  F_n^d = -2 sqrt(5/6) beta sqrt(S_n m*) v_n,  S_n = 2 E* sqrt(R* delta)
//   F_t = -S_t delta_t,  F_t^d = -2 sqrt(5/6) beta sqrt(S_t m*) v_t,  S_t = 8 G* sqrt(R* delta)
//   |F_t + F_t^d| <= mu_s |F_n|; on sliding the spring delta_t is truncated so that the
//   elastic part equals the limit (the damping part is then zero).
//   tau_i = -mu_r |F_n| R_i omega_i/|omega_i|
// |F_n| in the Coulomb and rolling limits is the elastic (Hertz) normal force.
// History: delta_t (3 doubles), rotated into the current tangent plane every step.
// Parameters: restitution (0, 1], friction >= 0, rolling_friction >= 0.
#include <algorithm>
#include <cmath>

#include "tilth/plugin/hertzian.hpp"

namespace tilth::plugins {

class HertzMindlin final : public plugin::PairwiseContactModel<HertzMindlin> {
 public:
  explicit HertzMindlin(const abi::PairSetup& setup) {
    plugin::ParameterReader parameters(setup.parameters);
    const double restitution = parameters.number("restitution", 1e-6, 1.0);
    friction_ = parameters.number("friction", 0.0, 1e6);
    rolling_friction_ = parameters.number_or("rolling_friction", 0.0, 0.0, 1e6);
    parameters.finish("restitution, friction, rolling_friction");
    youngs_ = plugin::effective_youngs_modulus(setup.material_i, setup.material_j);
    shear_ = plugin::effective_shear_modulus(setup.material_i, setup.material_j);
    damping_factor_ = 2.0 * std::sqrt(5.0 / 6.0) * plugin::damping_ratio(restitution);
    sqrt_2_youngs_ = std::sqrt(2.0 * youngs_);
    sqrt_8_shear_ = std::sqrt(8.0 * shear_);
  }
  [[nodiscard]] std::size_t history_slots() const noexcept override { return 3; }

  void contact(const plugin::ContactState& c, plugin::ContactResult out, double* history) const noexcept {
    for (int k = 0; k < 3; ++k) out.force[k] = out.torque_i[k] = out.torque_j[k] = 0.0;
    if (c.overlap <= 0.0) {
      for (int k = 0; k < 3; ++k) history[k] = 0.0;
      return;
    }
    const double* n = c.normal;
    const double* v = c.relative_velocity;
    const double v_n = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
    const double root = std::sqrt(c.effective_radius * c.overlap);
    const double f_elastic = 4.0 / 3.0 * youngs_ * root * c.overlap;
    // sqrt(S m*) for S_n = 2 E* root and S_t = 8 G* root share sqrt(root m*).
    const double root_mass = std::sqrt(root * c.effective_mass);
    // beta <= 0, so damping_factor_ <= 0: the damping force opposes v_n.
    const double f_normal = f_elastic + damping_factor_ * sqrt_2_youngs_ * root_mass * v_n;
    for (int k = 0; k < 3; ++k) out.force[k] = f_normal * n[k];

    const double v_t[3] = {v[0] - v_n * n[0], v[1] - v_n * n[1], v[2] - v_n * n[2]};
    const double s_t = 8.0 * shear_ * root;
    plugin::TangentialSpring::apply(n, v_t, c.time_step, s_t, damping_factor_ * sqrt_8_shear_ * root_mass,
                            friction_ * f_elastic, history, out.force);
    if (rolling_friction_ > 0.0) {
      plugin::constant_rolling_torque(rolling_friction_, f_elastic, c.radius_i, c.angular_velocity_i, out.torque_i);
      if (c.radius_j > 0.0) plugin::constant_rolling_torque(rolling_friction_, f_elastic, c.radius_j, c.angular_velocity_j, out.torque_j);
    }
  }

 private:
  double youngs_{};          // E* (Pa)
  double shear_{};           // G* (Pa)
  double damping_factor_{};  // 2 sqrt(5/6) beta (<= 0)
  double sqrt_2_youngs_{}, sqrt_8_shear_{};
  double friction_{};        // mu_s
  double rolling_friction_{};  // mu_r
};

}  // namespace tilth::plugins
