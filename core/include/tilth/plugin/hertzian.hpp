// SPDX-License-Identifier: MIT
#pragma once
// Pieces shared by Hertzian contact models (Hertz-Mindlin, JKR and their relatives): the
// tangential spring-dashpot with its Coulomb limit, the constant directional rolling torque of
// the project's physics reference, the elastic-plastic spring-dashpot rolling resistance of Ai
// et al. (2011), the capillary liquid bridge of Willett et al. (2000), and a batch loop for
// models whose per-contact function is compiled once per set of options. Header-only, for
// plugin authors. SI units throughout.
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "tilth/plugin/lanes.hpp"
#include "tilth/plugin/plugin.hpp"

namespace tilth::plugin {

// The contact functions below (down to the rolling parameters) are templates on their number
// type T: double for one contact, Lanes for four (lanes.hpp), always inlined as lanes.hpp
// explains. They have no branch on a contact's data: both outcomes are computed and `select`
// takes one, computed as a branch would compute it, so the results are the same bit for bit
// either way; the outcome not taken may be inf or NaN (a division by a zero length) and is
// never selected. The tangent-plane rotation's square root and division, which only a
// fast-turning contact selects, are skipped when no lane needs them (`any`): a branch that is
// almost never taken (skipping the sliding limit's the same way, which many contacts take, was
// slower for JKR: the branch guessed wrong). The epsd rolling spring and the bridge below are
// for one contact at a time.

// Rotates a vector stored in a contact's history into the current tangent plane (normal to the
// unit `n`), keeping its length: the tangential spring's delta_t, the rolling spring's torque.
// The length is kept by the factor sqrt(old/new), which is 1 + (old - new) / (2 new) to 1e-13
// for the tiny turns of one step and saves the square root there.
template <class T>
[[gnu::always_inline]] inline void rotate_into_tangent_plane(const T n[3], T* v) noexcept {
  const T old_length_sq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const T along_n = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
  for (int k = 0; k < 3; ++k) v[k] -= along_n * n[k];
  const T new_length_sq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const T change = (old_length_sq - new_length_sq) / new_length_sq;
  const auto rescaled = (new_length_sq > 0.0) & (new_length_sq != old_length_sq);
  const auto near = magnitude(change) < 1e-6;
  T rescale = select(rescaled, 1.0 + 0.5 * change, splat<T>(1.0));
  // The square root and its division only where a lane turned far (rare: a contact's first
  // steps, a fast spin).
  if (any(rescaled && !near)) rescale = select(near, rescale, select(rescaled, square_root(old_length_sq / new_length_sq), splat<T>(1.0)));
  for (int k = 0; k < 3; ++k) v[k] *= rescale;
}

// Tangential spring-dashpot with a Coulomb limit, shared by Hertz–Mindlin and JKR.
// Updates delta_t (history) and adds the tangential force to `force`.
struct TangentialSpring {
  // `stiffness` S_t (N/m), `damping_coefficient` 2 sqrt(5/6) beta sqrt(S_t m*) (N s/m, <= 0
  // because beta <= 0), `limit` mu |F| (N).
  // The vectors are copied in and written back once: through the pointers (which may alias, as
  // far as the compiler knows) every update would be a store and a reload.
  template <class T>
  [[gnu::always_inline]] static inline void apply(const T n[3], const T v_t[3], double dt, T stiffness, T damping_coefficient, T limit, T* delta_t,
                           T* force) noexcept {
    T d[3] = {delta_t[0], delta_t[1], delta_t[2]};
    rotate_into_tangent_plane(n, d);
    T f[3];
    for (int k = 0; k < 3; ++k) {
      d[k] += v_t[k] * dt;
      f[k] = -stiffness * d[k] + damping_coefficient * v_t[k];
    }
    const T f_t_norm_sq = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    // Sliding: the force is scaled to the limit and the spring truncated to match it.
    const auto sliding = f_t_norm_sq > limit * limit;
    const T scale = select(sliding, limit / square_root(f_t_norm_sq), splat<T>(1.0));
    const T compliance = select(stiffness > 0.0, 1.0 / stiffness, splat<T>(0.0));
    for (int k = 0; k < 3; ++k) {
      f[k] *= scale;
      delta_t[k] = select(sliding, -f[k] * compliance, d[k]);
      force[k] += f[k];
    }
  }
};

// Constant directional rolling torque -mu_r |F_n| R omega_hat on one body.
template <class T>
[[gnu::always_inline]] inline void constant_rolling_torque(double rolling_friction, T normal_force_magnitude, T radius, const T omega[3], T* torque) noexcept {
  const T omega_norm = square_root(omega[0] * omega[0] + omega[1] * omega[1] + omega[2] * omega[2]);
  const T scale = select(omega_norm > 0.0, -rolling_friction * normal_force_magnitude * radius / omega_norm, splat<T>(0.0));
  for (int k = 0; k < 3; ++k) torque[k] = scale * omega[k];
}

// The constant rolling torques of a contact: on i, and on j unless j is a wall (R_j = 0).
template <class T>
[[gnu::always_inline]] inline void constant_rolling_torques(double rolling_friction, T normal_force_magnitude, const ContactStateOf<T>& c,
                                                            T* torque_i, T* torque_j) noexcept {
  constant_rolling_torque(rolling_friction, normal_force_magnitude, c.radius_i, c.angular_velocity_i, torque_i);
  T on_j[3];
  constant_rolling_torque(rolling_friction, normal_force_magnitude, c.radius_j, c.angular_velocity_j, on_j);
  for (int k = 0; k < 3; ++k) torque_j[k] = select(c.radius_j > 0.0, on_j[k], splat<T>(0.0));
}

// A contact's force and torques into `out` where `acting` holds, zero elsewhere.
template <class T, class Mask>
[[gnu::always_inline]] inline void put_contact_result(Mask acting, const T force[3], const T torque_i[3], const T torque_j[3],
                                                      ContactResultOf<T> out) noexcept {
  for (int k = 0; k < 3; ++k) {
    out.force[k] = select(acting, force[k], splat<T>(0.0));
    out.torque_i[k] = select(acting, torque_i[k], splat<T>(0.0));
    out.torque_j[k] = select(acting, torque_j[k], splat<T>(0.0));
  }
}

// LIGGGHTS' constant directional torque (`rolling_friction cdt`, rolling_model_cdt.h): from the
// relative angular velocity w_i - w_j, with R* (a wall: R_i) and the twisting part about n
// removed; -tau on i, +tau on j. For equal spheres half of the EDEM torque above, and zero
// when the two bodies turn together.
template <class T>
[[gnu::always_inline]] inline void cdt_rolling_torque(double rolling_friction, T normal_force_magnitude, T effective_radius, const T n[3], const T omega_i[3],
                               const T omega_j[3], T* torque_i, T* torque_j) noexcept {
  T w[3];
  for (int k = 0; k < 3; ++k) w[k] = omega_i[k] - omega_j[k];
  const T norm = square_root(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const auto turning = norm > 0.0;
  const T scale = rolling_friction * normal_force_magnitude * effective_radius / norm;
  const T along_n = scale * (w[0] * n[0] + w[1] * n[1] + w[2] * n[2]);
  for (int k = 0; k < 3; ++k) {
    const T t = scale * w[k] - along_n * n[k];
    torque_i[k] = select(turning, -t, splat<T>(0.0));
    torque_j[k] = select(turning, t, splat<T>(0.0));
  }
}

// ---------------------------------------------------------------------------------------------
// Rolling resistance: the choice between the constant directional torque and the elastic-plastic
// spring-dashpot ("epsd") model.
//
// EPSD: model type C of J. Ai, J.-F. Chen, J. M. Rotter, J. Y. Ooi, "Rolling friction and its
// effects on rolling resistance of particulate systems", Powder Technology 206 (2011) 269-282
// (the model EDEM calls type C and LIGGGHTS `epsd`):
//   relative rolling angular velocity  w_r = (omega_i - omega_j) - ((omega_i - omega_j).n) n
//     (the twisting part about the normal is not resisted; a wall's own angular velocity is
//     omega_j; Ai et al. take the rotation of i relative to j)
//   spring torque   M^k(t+dt) = M^k(t) - k_r w_r dt,  |M^k| <= M^m = mu_r R* |F_n|
//     (M^k is per-contact history, rotated into the current tangent plane every step like the
//     tangential spring; when the limit is exceeded it is truncated to M^m: fully mobilised)
//   rolling stiffness  k_r = rolling_stiffness_factor mu_r^2 k_n R*^2  (Ai et al. use the factor
//     2.25, after K. Iwashita, M. Oda, J. Eng. Mech. 124 (1998) 285-292), with k_n the current
//     normal tangent stiffness of the Hertzian law, S_n = 2 E* sqrt(R* delta_n) (JKR: 2 E* a), so
//     that k_r follows the contact as it stiffens
//   damping torque  M^d = -C_r w_r while |M^k| < M^m, and 0 once fully mobilised (Ai et al.'s
//     f = 0 choice), C_r = rolling_damping_ratio 2 sqrt(I_r k_r)
//   I_r, the equivalent moment of inertia for relative rotation about the contact point (Ai et
//     al.): 1/I_r = 1/(I_i + m_i R_i^2) + 1/(I_j + m_j R_j^2); for solid spheres I + m R^2 =
//     7/5 m R^2, and against a wall (infinite mass) I_r = 7/5 m_i R_i^2
//   torque on i: M^k + M^d; on j the opposite (an internal couple of the contact; a moving wall
//     receives it through the core's body torque).
// The batch gives m* but not m_i and m_j; they follow from m*, the radii and the two materials'
// densities (RollingInertia below), exactly for spheres of density rho V.
enum class RollingModel { constant, epsd, cdt };

struct RollingParameters {
  RollingModel model = RollingModel::constant;
  double friction = 0.0;           // mu_r (-)
  double stiffness_factor = 2.25;  // k_r / (mu_r^2 k_n R*^2) (-)
  double damping_ratio = 0.3;      // eta_r = C_r / (2 sqrt(I_r k_r)) (-)

  [[nodiscard]] bool epsd() const noexcept { return model == RollingModel::epsd; }
  [[nodiscard]] bool cdt() const noexcept { return model == RollingModel::cdt; }
};

// The rolling resistance's bit in a model's set of compiled options (the model numbers its own
// options from rolling_option_bits up): at most one of them; none when mu_r = 0 and not epsd.
inline constexpr unsigned epsd_rolling_option = 1U, cdt_rolling_option = 2U, constant_rolling_option = 4U, rolling_option_bits = 8U;
[[nodiscard]] inline unsigned rolling_option(const RollingParameters& rolling) noexcept {
  if (rolling.epsd()) return epsd_rolling_option;
  if (!(rolling.friction > 0.0)) return 0U;
  return rolling.cdt() ? cdt_rolling_option : constant_rolling_option;
}

// The names read_rolling_parameters accepts, for ParameterReader::finish's message.
inline constexpr const char* rolling_parameter_names = "rolling_friction, rolling_model, rolling_stiffness_factor, rolling_damping_ratio";

// rolling_friction (default 0), rolling_model ("constant", the default, "epsd" or "cdt"),
// rolling_stiffness_factor (> 0, default 2.25), rolling_damping_ratio (>= 0, default 0.3). The
// last two are read (and checked) with either model but only act with "epsd", so a study can
// switch the model without editing the other entries.
inline RollingParameters read_rolling_parameters(ParameterReader& parameters) {
  constexpr double huge = std::numeric_limits<double>::max();
  RollingParameters rolling;
  rolling.friction = parameters.number_or("rolling_friction", 0.0, 0.0, 1e6);
  if (parameters.has("rolling_model")) {
    std::string name;
    try {
      name = parameters.text("rolling_model");
    } catch (const ParameterError&) {  // given, but as a number
      throw ParameterError("parameter 'rolling_model' is a text: constant, epsd or cdt");
    }
    if (name == "epsd")
      rolling.model = RollingModel::epsd;
    else if (name == "cdt")
      rolling.model = RollingModel::cdt;
    else if (name != "constant")
      throw ParameterError("parameter 'rolling_model': '" + name + "' is not a rolling model (accepted: constant, epsd, cdt)");
  }
  rolling.stiffness_factor = parameters.number_or("rolling_stiffness_factor", 2.25, std::numeric_limits<double>::min(), huge);
  rolling.damping_ratio = parameters.number_or("rolling_damping_ratio", 0.3, 0.0, huge);
  return rolling;
}

// I_r (kg m^2) of a contact, from m*, the radii and the densities of the pair's two materials.
// The model does not know which body has which material, so for two different densities it
// takes the assignment whose m* = rho_i V_i rho_j V_j / (rho_i V_i + rho_j V_j) is the closer to
// the given m*; where the two assignments give the same m* (equal radii or equal densities) they
// also give the same I_r. Masses are then scaled to reproduce the given m* exactly.
class RollingInertia {
 public:
  RollingInertia() = default;
  RollingInertia(double density_a, double density_b) noexcept : density_a_(density_a), density_b_(density_b) {}

  [[nodiscard]] double operator()(double radius_i, double radius_j, double effective_mass) const noexcept {
    if (!(radius_j > 0.0)) return 1.4 * effective_mass * radius_i * radius_i;  // a wall: I_i + m_i R_i^2
    const double volume_i = radius_i * radius_i * radius_i, volume_j = radius_j * radius_j * radius_j;  // / (4/3 pi)
    double ratio = density_a_ * volume_i / (density_b_ * volume_j);  // m_i / m_j for material a on i
    if (density_a_ != density_b_) {
      const double swapped = density_b_ * volume_i / (density_a_ * volume_j);
      const double four_thirds_pi = 4.0 / 3.0 * std::numbers::pi;
      const double as_given = four_thirds_pi * density_a_ * volume_i / (1.0 + ratio);  // m* = m_i / (1 + m_i/m_j)
      const double as_swapped = four_thirds_pi * density_b_ * volume_i / (1.0 + swapped);
      if (std::abs(as_swapped - effective_mass) < std::abs(as_given - effective_mass)) ratio = swapped;
    }
    // m_i = m* (1 + m_i/m_j), m_j = m* (1 + m_j/m_i); I_r = 7/5 / (1/(m_i R_i^2) + 1/(m_j R_j^2)).
    const double about_contact_i = effective_mass * (1.0 + ratio) * radius_i * radius_i;
    const double about_contact_j = effective_mass * (1.0 + 1.0 / ratio) * radius_j * radius_j;
    return 1.4 * about_contact_i * about_contact_j / (about_contact_i + about_contact_j);
  }

 private:
  double density_a_ = 1.0, density_b_ = 1.0;  // kg/m^3
};

// One step of the EPSD rolling spring-dashpot. `spring`: M^k (history, 3 doubles, N m);
// `stiffness`: k_r (N m/rad); `damping`: C_r (N m s/rad); `limit`: M^m (N m). Writes the torque
// on i into torque_i and its opposite into torque_j.
inline void epsd_rolling_torque(const double n[3], const double omega_i[3], const double omega_j[3], double dt, double stiffness,
                                double damping, double limit, double* spring, double* torque_i, double* torque_j) noexcept {
  rotate_into_tangent_plane(n, spring);
  double w_r[3];
  for (int k = 0; k < 3; ++k) w_r[k] = omega_i[k] - omega_j[k];
  const double twist = w_r[0] * n[0] + w_r[1] * n[1] + w_r[2] * n[2];
  for (int k = 0; k < 3; ++k) w_r[k] -= twist * n[k];
  for (int k = 0; k < 3; ++k) spring[k] -= stiffness * dt * w_r[k];
  const double spring_sq = spring[0] * spring[0] + spring[1] * spring[1] + spring[2] * spring[2];
  if (spring_sq > limit * limit) {
    // Fully mobilised: the spring torque is held at the limit and the dashpot is off (f = 0).
    const double scale = limit / std::sqrt(spring_sq);
    for (int k = 0; k < 3; ++k) {
      spring[k] *= scale;
      torque_i[k] = spring[k];
      torque_j[k] = -spring[k];
    }
    return;
  }
  for (int k = 0; k < 3; ++k) {
    torque_i[k] = spring[k] - damping * w_r[k];
    torque_j[k] = -torque_i[k];
  }
}

// The EPSD step of one Hertzian contact of contact radius a (m), where the normal stiffness is
// S_n = 2 E* a: k_r = factor mu_r^2 S_n R*^2, C_r = eta_r 2 sqrt(I_r k_r), M^m = mu_r R* |F| for
// the normal force F (N) that also sets the Coulomb limit. `youngs`: E* (Pa); `inertia`: I_r.
inline void hertzian_epsd_rolling(const RollingParameters& rolling, double youngs, double contact_radius, double normal_force, double inertia,
                                  const ContactState& c, double* spring, ContactResult out) noexcept {
  const double r_star = c.effective_radius;
  const double stiffness = rolling.stiffness_factor * rolling.friction * rolling.friction * 2.0 * youngs * contact_radius * r_star * r_star;
  const double damping = rolling.damping_ratio * 2.0 * std::sqrt(inertia * stiffness);
  epsd_rolling_torque(c.normal, c.angular_velocity_i, c.angular_velocity_j, c.time_step, stiffness, damping,
                      rolling.friction * r_star * std::abs(normal_force), spring, out.torque_i, out.torque_j);
}

// ---------------------------------------------------------------------------------------------
// Capillary liquid bridge (pendular regime), an attractive normal force added to the contact law.
//
// Force: the closed-form approximation of C. D. Willett, M. J. Adams, S. A. Johnson, J. P. K.
// Seville, "Capillary bridges between two spherical bodies", Langmuir 16 (2000) 9396-9405, in its
// simple form for small contact angles (the one MercuryDPM's Willett bridge also uses):
//   F(S) = 2 pi R sigma cos(theta) / (1 + 1.05 S^ + 2.5 S^^2),   S^ = S sqrt(R / V),
// where S is the separation of the surfaces (m), V the bridge volume (m^3), sigma the surface
// tension (N/m), theta the contact angle (rad). R is Willett's radius: for unequal spheres the
// Derjaguin radius R = 2 R_i R_j / (R_i + R_j) = 2 R*, and for a sphere against a plate its
// limit R_j -> infinity, R = 2 R_i = 2 R* (R* = R_i against a wall). So at contact
//   F(0) = 2 pi (2 R*) sigma cos(theta) = 4 pi R* sigma cos(theta),
// i.e. 2 pi R sigma cos(theta) for two equal spheres of radius R and 4 pi R sigma cos(theta) for
// a sphere on a plate. While the spheres overlap (S <= 0) the force stays at F(0).
// Rupture: S_c = (1 + theta/2) V^(1/3), G. Lian, C. Thornton, M. J. Adams, "A theoretical study
// of the liquid bridge forces between two rigid spherical bodies", J. Colloid Interface Sci.
// 161 (1993) 138-147.
// Hysteresis: a bridge forms when the surfaces touch (S <= 0) and persists while they separate
// until S >= S_c; then there is no force until they touch again. State: one history double,
// 1 while a bridge exists, 0 otherwise (so a contact seen first across a gap has none).
// Volume: V = liquid_bridge_volume_ratio (V_i + V_j) / 2 for two spheres, ratio V_i against a wall
// (V_k = 4/3 pi R_k^3). The rupture test compares S^3 with (1 + theta/2)^3 V, without a cube root.
// The bridge does not raise the Coulomb or rolling limits, which use the contact's elastic force:
// in equilibrium that force already carries the bridge's pull, as the bridge presses the
// spheres into a larger overlap.
struct LiquidBridge {
  double volume_ratio = 0.0;      // V / (mean sphere volume) (-); 0: no bridges
  double surface_tension = 0.072;  // sigma (N/m), water at about 20 C
  double contact_angle = 0.0;      // theta (rad)

  [[nodiscard]] bool enabled() const noexcept { return volume_ratio > 0.0; }

  // F(0) / R* = 4 pi sigma cos(theta) (N/m).
  [[nodiscard]] double contact_force_per_radius() const noexcept {
    return 4.0 * std::numbers::pi * surface_tension * std::cos(contact_angle);
  }
  // (1 + theta/2)^3 (-).
  [[nodiscard]] double rupture_factor_cubed() const noexcept {
    const double f = 1.0 + 0.5 * contact_angle;
    return f * f * f;
  }
  // V (m^3) for a contact of spheres R_i, R_j (R_j = 0: a wall).
  [[nodiscard]] double volume(double radius_i, double radius_j) const noexcept {
    const double per_cube = volume_ratio * 4.0 / 3.0 * std::numbers::pi;
    const double cube_i = radius_i * radius_i * radius_i;
    return radius_j > 0.0 ? per_cube * 0.5 * (cube_i + radius_j * radius_j * radius_j) : per_cube * cube_i;
  }
  // S_c (m) of a contact.
  [[nodiscard]] double rupture_distance(double radius_i, double radius_j) const noexcept {
    return (1.0 + 0.5 * contact_angle) * std::cbrt(volume(radius_i, radius_j));
  }
  // The farthest any bridge reaches for spheres up to `largest_radius` (m): S_c of two such
  // spheres (or of one against a wall, the same volume).
  [[nodiscard]] double range(double largest_radius) const noexcept {
    return enabled() ? rupture_distance(largest_radius, largest_radius) : 0.0;
  }
};

// The names read_liquid_bridge accepts.
inline constexpr const char* liquid_bridge_parameter_names = "liquid_bridge_volume_ratio, surface_tension, liquid_contact_angle";

// liquid_bridge_volume_ratio (>= 0, default 0: off), surface_tension (N/m, >= 0, default 0.072),
// liquid_contact_angle (rad, in [0, pi/2], default 0; beyond pi/2 a bridge would push, which
// Willett's form does not describe). The last two are read and checked even when the ratio is 0.
inline LiquidBridge read_liquid_bridge(ParameterReader& parameters) {
  constexpr double huge = std::numeric_limits<double>::max();
  LiquidBridge bridge;
  bridge.volume_ratio = parameters.number_or("liquid_bridge_volume_ratio", 0.0, 0.0, huge);
  bridge.surface_tension = parameters.number_or("surface_tension", 0.072, 0.0, huge);
  bridge.contact_angle = parameters.number_or("liquid_contact_angle", 0.0, 0.0, 0.5 * std::numbers::pi);
  return bridge;
}

// Per-contact evaluation of a bridge with its cached constants. `state`: the history double.
class LiquidBridgeLaw {
 public:
  LiquidBridgeLaw() = default;
  explicit LiquidBridgeLaw(const LiquidBridge& bridge) noexcept
      : bridge_(bridge), force_per_radius_(bridge.contact_force_per_radius()), rupture_cubed_(bridge.rupture_factor_cubed()) {}

  // The attractive force (N, >= 0) at overlap delta_n (m; the separation is S = -delta_n), and
  // the bridge state updated: formed on touching, ruptured at S >= S_c.
  [[nodiscard]] double operator()(double overlap, double radius_i, double radius_j, double effective_radius,
                                  double& state) const noexcept {
    const double f_contact = force_per_radius_ * effective_radius;
    if (overlap >= 0.0) {
      state = 1.0;
      return f_contact;
    }
    if (state == 0.0) return 0.0;
    const double separation = -overlap;
    const double volume = bridge_.volume(radius_i, radius_j);
    if (separation * separation * separation >= rupture_cubed_ * volume) {
      state = 0.0;
      return 0.0;
    }
    const double s_scaled_sq = separation * separation * 2.0 * effective_radius / volume;
    return f_contact / (1.0 + 1.05 * std::sqrt(s_scaled_sq) + 2.5 * s_scaled_sq);
  }

 private:
  LiquidBridge bridge_{};
  double force_per_radius_ = 0.0;  // 4 pi sigma cos(theta) (N/m)
  double rupture_cubed_ = 1.0;     // (1 + theta/2)^3
};


}  // namespace tilth::plugin
