// SPDX-License-Identifier: MIT
#pragma once
// Hertz–Mindlin (no slip) with constant directional rolling torque (EDEM "type A"), as in
// the project's physics reference (plugins/physics.md):
//   F_n = 4/3 E* sqrt(R*) delta^(3/2),  F_n^d = -2 sqrt(5/6) beta sqrt(S_n m*) v_n,  S_n = 2 E* sqrt(R* delta)
//   F_t = -S_t delta_t,  F_t^d = -2 sqrt(5/6) beta sqrt(S_t m*) v_t,  S_t = 8 G* sqrt(R* delta)
//   |F_t + F_t^d| <= mu_s |F_n|; on sliding the spring delta_t is truncated so that the
//   elastic part equals the limit (the damping part is then zero).
//   tau_i = -mu_r |F_n| R_i omega_i/|omega_i|
// |F_n| in the Coulomb and rolling limits is the elastic (Hertz) normal force.
// Sources: H. Hertz (1882); R. D. Mindlin, J. Appl. Mech. 16 (1949) 259; DEM Solutions, EDEM
// Theory Reference Guide, "Hertz-Mindlin (no slip)".
//
// Options (off by default; off, the model is bit for bit the one above):
//   rolling_model = "epsd": the elastic-plastic spring-dashpot rolling resistance of Ai, Chen,
//     Rotter & Ooi, Powder Technol. 206 (2011) 269 (model type C), in place of the constant
//     torque, with k_n = S_n and M^m = mu_r R* |F_n| (F_n elastic); equations in
//     tilth/plugin/hertzian.hpp (epsd_rolling_torque, RollingInertia).
//   rolling_model = "cdt": LIGGGHTS' constant directional torque (rolling_model_cdt.h), for
//     comparisons with LIGGGHTS: tau_i = -tau_j = -mu_r |F_n| R* (w - (w.n) n)/|w| with
//     w = omega_i - omega_j, so for equal spheres half the torque above and no resistance to
//     twisting (hertzian.hpp, cdt_rolling_torque).
//   liquid_bridge_volume_ratio > 0: a capillary bridge (Willett et al., Langmuir 16 (2000) 9396;
//     rupture at (1 + theta/2) V^(1/3), Lian et al., J. Colloid Interface Sci. 161 (1993) 138),
//     with hysteresis; for the soil–wall pair V = ratio V_sphere. Equations in hertzian.hpp
//     (LiquidBridge). interaction_range then reports the rupture distance, so the model also
//     sees contacts across a gap; there only the bridge acts.
//
// History (zero at first touch; the contact parts are cleared when the spheres separate):
//   [0..2] delta_t (m), rotated into the current tangent plane every step
//   with rolling_model = epsd: 3 more, the rolling spring torque M^k (N m)
//   with a liquid bridge: 1 more, the bridge state (1 while a bridge exists)
// Parameters: restitution (0, 1], friction >= 0, rolling_friction >= 0 (default 0),
// rolling_model, rolling_stiffness_factor, rolling_damping_ratio, liquid_bridge_volume_ratio,
// surface_tension, liquid_contact_angle (hertzian.hpp gives their ranges and defaults).
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "tilth/plugin/hertzian.hpp"

namespace tilth::plugins {

class HertzMindlin final : public abi::ContactModel {
 public:
  explicit HertzMindlin(const abi::PairSetup& setup) {
    plugin::ParameterReader parameters(setup.parameters);
    const double restitution = parameters.number("restitution", 1e-6, 1.0);
    friction_ = parameters.number("friction", 0.0, 1e6);
    rolling_ = plugin::read_rolling_parameters(parameters);
    rolling_friction_ = rolling_.friction;
    const plugin::LiquidBridge bridge = plugin::read_liquid_bridge(parameters);
    parameters.finish(std::string("restitution, friction, ") + plugin::rolling_parameter_names + ", " +
                      plugin::liquid_bridge_parameter_names);
    youngs_ = plugin::effective_youngs_modulus(setup.material_i, setup.material_j);
    shear_ = plugin::effective_shear_modulus(setup.material_i, setup.material_j);
    damping_factor_ = 2.0 * std::sqrt(5.0 / 6.0) * plugin::damping_ratio(restitution);
    sqrt_2_youngs_ = std::sqrt(2.0 * youngs_);
    sqrt_8_shear_ = std::sqrt(8.0 * shear_);

    rolling_inertia_ = plugin::RollingInertia(setup.material_i.density, setup.material_j.density);
    bridge_ = bridge;
    bridge_law_ = plugin::LiquidBridgeLaw(bridge);
    // Extra history only for the options that are on.
    history_slots_ = spring_slots;
    if (rolling_.epsd()) rolling_slot_ = std::exchange(history_slots_, history_slots_ + 3);
    if (bridge_.enabled()) bridge_slot_ = std::exchange(history_slots_, history_slots_ + 1);
  }
  [[nodiscard]] std::size_t history_slots() const noexcept override { return history_slots_; }
  [[nodiscard]] double interaction_range(double largest_radius) const noexcept override {
    return bridge_.range(largest_radius);
  }

  void compute(const abi::ContactBatch& batch) const noexcept override {
    // The options are chosen once per batch; each set is its own compiled loop. Without the
    // epsd rolling spring and the bridge the contact has no branch on its data and runs on
    // four contacts at a time (tilth/plugin/lanes.hpp).
    switch (options()) {
      case 0U: return run_in_lanes<0U>(batch);
      case constant_option: return run_in_lanes<constant_option>(batch);
      case cdt_option: return run_in_lanes<cdt_option>(batch);
      case epsd_option: return run<epsd_option>(batch);
      case bridge_option: return run<bridge_option>(batch);
      case constant_option | bridge_option: return run<constant_option | bridge_option>(batch);
      case cdt_option | bridge_option: return run<cdt_option | bridge_option>(batch);
      default: return run<epsd_option | bridge_option>(batch);
    }
  }

  // One contact (T = double) or four (T = Lanes, the options without epsd and bridge). A contact
  // that does not touch gets no force and its springs are cleared.
  // Always inlined, so that the batch loop's AVX2 form compiles it for AVX2.
  template <unsigned options, class T>
  [[gnu::always_inline]] void contact(const plugin::ContactStateOf<T>& c, plugin::ContactResultOf<T> out, T* history) const noexcept {
    constexpr bool epsd = (options & epsd_option) != 0U, wet = (options & bridge_option) != 0U;
    constexpr bool cdt = (options & cdt_option) != 0U, constant = (options & constant_option) != 0U;
    constexpr std::size_t contact_slots = spring_slots + (epsd ? 3 : 0);  // delta_t, and the rolling spring
    using plugin::select, plugin::splat;
    const T* n = c.normal;
    if constexpr (wet) {
      if (c.overlap <= 0.0) {
        // Across a gap only the bridge acts; the contact's springs are forgotten.
        for (int k = 0; k < 3; ++k) out.torque_i[k] = out.torque_j[k] = 0.0;
        for (std::size_t k = 0; k < bridge_slot_; ++k) history[k] = 0.0;
        const double pull = bridge_law_(c.overlap, c.radius_i, c.radius_j, c.effective_radius, history[bridge_slot_]);
        for (int k = 0; k < 3; ++k) out.force[k] = -pull * n[k];
        return;
      }
    }
    const auto touching = c.overlap > 0.0;
    const T overlap = select(touching, c.overlap, splat<T>(0.0));
    const T* v = c.relative_velocity;
    const T v_n = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
    const T root = plugin::square_root(c.effective_radius * overlap);
    const T f_elastic = 4.0 / 3.0 * youngs_ * root * overlap;
    // sqrt(S m*) for S_n = 2 E* root and S_t = 8 G* root share sqrt(root m*).
    const T root_mass = plugin::square_root(root * c.effective_mass);
    // beta <= 0, so damping_factor_ <= 0: the damping force opposes v_n.
    T f_normal = f_elastic + damping_factor_ * sqrt_2_youngs_ * root_mass * v_n;
    if constexpr (wet) f_normal -= bridge_law_(c.overlap, c.radius_i, c.radius_j, c.effective_radius, history[bridge_slot_]);
    T force[3], torque_i[3] = {}, torque_j[3] = {};
    for (int k = 0; k < 3; ++k) force[k] = f_normal * n[k];

    const T v_t[3] = {v[0] - v_n * n[0], v[1] - v_n * n[1], v[2] - v_n * n[2]};
    const T s_t = 8.0 * shear_ * root;
    plugin::TangentialSpring::apply(n, v_t, c.time_step, s_t, damping_factor_ * sqrt_8_shear_ * root_mass, friction_ * f_elastic,
                                    history, force);
    if constexpr (epsd) {
      // S_n = 2 E* sqrt(R* delta): the contact radius is sqrt(R* delta).
      plugin::hertzian_epsd_rolling(rolling_, youngs_, root, f_elastic, rolling_inertia_(c.radius_i, c.radius_j, c.effective_mass), c,
                                    history + rolling_slot_, plugin::ContactResult{force, torque_i, torque_j});
    } else if constexpr (cdt) {
      plugin::cdt_rolling_torque(rolling_friction_, f_elastic, c.effective_radius, n, c.angular_velocity_i, c.angular_velocity_j,
                                 torque_i, torque_j);
    } else if constexpr (constant) {
      plugin::constant_rolling_torques(rolling_friction_, f_elastic, c, torque_i, torque_j);
    }
    plugin::put_contact_result(touching, force, torque_i, torque_j, out);
    for (std::size_t k = 0; k < contact_slots; ++k) history[k] = select(touching, history[k], splat<T>(0.0));
  }

 private:
  // Rolling resistance (hertzian.hpp) and the bridge.
  static constexpr std::size_t spring_slots = 3;  // delta_t: the history without options
  static constexpr unsigned epsd_option = plugin::epsd_rolling_option, cdt_option = plugin::cdt_rolling_option,
                            constant_option = plugin::constant_rolling_option, bridge_option = plugin::rolling_option_bits;

  [[nodiscard]] unsigned options() const noexcept { return plugin::rolling_option(rolling_) | (bridge_.enabled() ? bridge_option : 0U); }

  template <unsigned options>
  void run(const abi::ContactBatch& batch) const noexcept {
    plugin::for_each_contact(batch, [this](const plugin::ContactState& c, plugin::ContactResult out, double* history) {
      contact<options>(c, out, history);
    });
  }
  template <unsigned options>
  void run_in_lanes(const abi::ContactBatch& batch) const noexcept {
    plugin::for_each_contact_in_lanes<spring_slots>(
        batch, [this](const auto& c, auto out, auto* history) __attribute__((always_inline)) { this->template contact<options>(c, out, history); });
  }

  double youngs_{};          // E* (Pa)
  double shear_{};           // G* (Pa)
  double damping_factor_{};  // 2 sqrt(5/6) beta (<= 0)
  double sqrt_2_youngs_{}, sqrt_8_shear_{};
  double friction_{};        // mu_s
  double rolling_friction_{};  // mu_r
  plugin::RollingParameters rolling_{};
  plugin::RollingInertia rolling_inertia_{};
  plugin::LiquidBridge bridge_{};
  plugin::LiquidBridgeLaw bridge_law_{};
  std::size_t history_slots_ = 3;
  std::size_t rolling_slot_ = 0;  // first of the 3 rolling-spring slots (epsd only)
  std::size_t bridge_slot_ = 0;   // the bridge state (liquid bridge only)
};

}  // namespace tilth::plugins
