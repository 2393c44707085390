// SPDX-License-Identifier: MIT
#pragma once
// Pieces shared by Hertzian contact models (Hertz-Mindlin, JKR and their relatives): the
// tangential spring-dashpot with its Coulomb limit and the constant directional rolling torque
// of the project's physics reference. Header-only, for plugin authors.
#include <cmath>

#include "tilth/plugin/plugin.hpp"

namespace tilth::plugin {

// Tangential spring-dashpot with a Coulomb limit, shared by Hertz–Mindlin and JKR.
// Updates delta_t (history) and adds the tangential force to `force`.
struct TangentialSpring {
  // `stiffness` S_t (N/m), `damping_coefficient` 2 sqrt(5/6) beta sqrt(S_t m*) (N s/m, <= 0
  // because beta <= 0), `limit` mu |F| (N).
  static inline void apply(const double n[3], const double v_t[3], double dt, double stiffness, double damping_coefficient,
                    double limit, double* delta_t, double* force) noexcept {
    // Rotate the stored displacement into the current tangent plane, keeping its length.
    const double old_length_sq = delta_t[0] * delta_t[0] + delta_t[1] * delta_t[1] + delta_t[2] * delta_t[2];
    const double along_n = delta_t[0] * n[0] + delta_t[1] * n[1] + delta_t[2] * n[2];
    for (int k = 0; k < 3; ++k) delta_t[k] -= along_n * n[k];
    const double new_length_sq = delta_t[0] * delta_t[0] + delta_t[1] * delta_t[1] + delta_t[2] * delta_t[2];
    // Keep the length: the factor sqrt(old/new) is 1 + (old - new) / (2 new) to 1e-13 for the
    // tiny turns of one step, which saves the square root in the common case.
    if (new_length_sq > 0.0 && new_length_sq != old_length_sq) {
      const double change = (old_length_sq - new_length_sq) / new_length_sq;
      const double rescale = std::abs(change) < 1e-6 ? 1.0 + 0.5 * change : std::sqrt(old_length_sq / new_length_sq);
      for (int k = 0; k < 3; ++k) delta_t[k] *= rescale;
    }
    for (int k = 0; k < 3; ++k) delta_t[k] += v_t[k] * dt;
    double f_t[3];
    for (int k = 0; k < 3; ++k) f_t[k] = -stiffness * delta_t[k] + damping_coefficient * v_t[k];
    const double f_t_norm_sq = f_t[0] * f_t[0] + f_t[1] * f_t[1] + f_t[2] * f_t[2];
    if (f_t_norm_sq > limit * limit) {  // sliding: the only case that needs the norm itself
      const double scale = limit / std::sqrt(f_t_norm_sq);
      const double compliance = stiffness > 0.0 ? 1.0 / stiffness : 0.0;
      for (int k = 0; k < 3; ++k) {
        f_t[k] *= scale;
        delta_t[k] = -f_t[k] * compliance;
      }
    }
    for (int k = 0; k < 3; ++k) force[k] += f_t[k];
  }
};

// Constant directional rolling torque -mu_r |F_n| R omega_hat on one body.
inline void constant_rolling_torque(double rolling_friction, double normal_force_magnitude, double radius,
                                    const double omega[3], double* torque) noexcept {
  const double omega_norm = std::sqrt(omega[0] * omega[0] + omega[1] * omega[1] + omega[2] * omega[2]);
  const double scale = omega_norm > 0.0 ? -rolling_friction * normal_force_magnitude * radius / omega_norm : 0.0;
  for (int k = 0; k < 3; ++k) torque[k] = scale * omega[k];
}

}  // namespace tilth::plugin
