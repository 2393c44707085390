// SPDX-License-Identifier: MIT
#pragma once
// Header-only help for plugin authors (target Tilth::plugin_api): the export macro, a
// parameter reader that refuses unknown names, the effective-property formulas shared by all
// Hertzian models, and an adapter that turns one inline per-contact function into a batch
// model. A plugin needs nothing from the core library itself.
#ifndef BOOST_DLL_USE_STD_FS
#define BOOST_DLL_USE_STD_FS
#endif
#include <boost/dll/alias.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <new>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tilth/plugin/descriptor.hpp"
#include "tilth/plugin/lanes.hpp"

// Declares the plugin's descriptor. Use once per shared object, at namespace scope:
//   TILTH_PLUGIN("my-plugin", "1.0.0", register_my_plugin)
// where `tilth::abi::Status register_my_plugin(tilth::abi::Registry&, tilth::abi::MessageBuffer)`.
#define TILTH_PLUGIN(plugin_name, plugin_version, register_function)                                  \
  namespace {                                                                                         \
  const ::tilth::abi::PluginDescriptor* tilth_plugin_descriptor_impl() {                              \
    static const ::tilth::abi::PluginDescriptor descriptor{::tilth::abi::abi_version, TILTH_TOOLCHAIN_TAG, \
                                                           plugin_name, plugin_version, register_function}; \
    return &descriptor;                                                                               \
  }                                                                                                   \
  }                                                                                                   \
  BOOST_DLL_ALIAS(tilth_plugin_descriptor_impl, tilth_plugin_descriptor)

namespace tilth::plugin {

// Thrown inside a plugin only, while creating an object; the factory adapters below turn it
// into a status and message so no exception crosses the boundary.
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline void write_message(abi::MessageBuffer message, std::string_view text) noexcept {
  if (message.text == nullptr || message.capacity == 0) return;
  const std::size_t n = text.size() < message.capacity - 1 ? text.size() : message.capacity - 1;
  for (std::size_t k = 0; k < n; ++k) message.text[k] = text[k];
  message.text[n] = '\0';
}

// Reads named parameters; `finish()` refuses any the model did not ask for.
class ParameterReader {
 public:
  explicit ParameterReader(const abi::ParameterList& list) : list_(list), used_(list.number_count + list.text_count, false) {}

  [[nodiscard]] bool has(std::string_view name) const { return find_number(name) >= 0 || find_text(name) >= 0; }

  // A required number, checked against [low, high] (use infinities for open ends).
  double number(std::string_view name, double low, double high) {
    const long k = find_number(name);
    if (k < 0) {
      refuse_text_for_number(name);
      throw ParameterError("missing parameter '" + std::string(name) + "'");
    }
    used_[static_cast<std::size_t>(k)] = true;
    return checked(name, list_.numbers[k].value, low, high);
  }
  double number_or(std::string_view name, double fallback, double low, double high) {
    const long k = find_number(name);
    if (k < 0) {
      refuse_text_for_number(name);
      return fallback;
    }
    used_[static_cast<std::size_t>(k)] = true;
    return checked(name, list_.numbers[k].value, low, high);
  }
  // A yes/no parameter: the text "true" or "false" (a scene's true and false arrive so), or the
  // number 1 or 0; `fallback` when absent.
  bool flag_or(std::string_view name, bool fallback) {
    if (const long k = find_number(name); k >= 0) {
      used_[static_cast<std::size_t>(k)] = true;
      const double value = list_.numbers[k].value;
      if (value == 0.0 || value == 1.0) return value == 1.0;
      char shown[64];
      std::snprintf(shown, sizeof shown, "%.6g", value);
      throw ParameterError("parameter '" + std::string(name) + "': expected true or false, got " + shown);
    }
    if (const long k = find_text(name); k >= 0) {
      used_[list_.number_count + static_cast<std::size_t>(k)] = true;
      const std::string_view value = list_.texts[k].value;
      if (value == "true" || value == "false") return value == "true";
      throw ParameterError("parameter '" + std::string(name) + "': expected true or false, got '" + std::string(value) + "'");
    }
    return fallback;
  }
  std::string text(std::string_view name) {
    const long k = find_text(name);
    if (k < 0) throw ParameterError("missing parameter '" + std::string(name) + "'");
    used_[list_.number_count + static_cast<std::size_t>(k)] = true;
    return list_.texts[k].value;
  }
  // Refuses parameters nobody read, naming the accepted ones.
  void finish(std::string_view accepted) const {
    for (std::size_t k = 0; k < list_.number_count; ++k)
      if (!used_[k]) throw ParameterError(unknown(list_.numbers[k].name, accepted));
    for (std::size_t k = 0; k < list_.text_count; ++k)
      if (!used_[list_.number_count + k]) throw ParameterError(unknown(list_.texts[k].name, accepted));
  }

 private:
  // A number asked for but given as a text (a word, or true/false): say so, not "missing".
  void refuse_text_for_number(std::string_view name) const {
    if (const long k = find_text(name); k >= 0)
      throw ParameterError("parameter '" + std::string(name) + "': expected a number, got '" + std::string(list_.texts[k].value) + "'");
  }
  static std::string unknown(const char* name, std::string_view accepted) {
    return "unknown parameter '" + std::string(name) + "' (accepted: " + std::string(accepted) + ")";
  }
  static double checked(std::string_view name, double value, double low, double high) {
    if (!(value >= low && value <= high) || std::isnan(value)) {
      char range[160];
      std::snprintf(range, sizeof range, "%.6g is outside [%.6g, %.6g]", value, low, high);
      throw ParameterError("parameter '" + std::string(name) + "': " + range);
    }
    return value;
  }
  [[nodiscard]] long find_number(std::string_view name) const {
    for (std::size_t k = 0; k < list_.number_count; ++k)
      if (name == list_.numbers[k].name) return static_cast<long>(k);
    return -1;
  }
  [[nodiscard]] long find_text(std::string_view name) const {
    for (std::size_t k = 0; k < list_.text_count; ++k)
      if (name == list_.texts[k].name) return static_cast<long>(k);
    return -1;
  }
  const abi::ParameterList& list_;
  std::vector<bool> used_;
};

// Effective properties of the physics reference (plugins/physics.md in the source tree).
inline double youngs_modulus(const abi::MaterialProperties& m) { return 2.0 * m.shear_modulus * (1.0 + m.poisson_ratio); }
inline double effective_youngs_modulus(const abi::MaterialProperties& a, const abi::MaterialProperties& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / youngs_modulus(a) +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / youngs_modulus(b));
}
inline double effective_shear_modulus(const abi::MaterialProperties& a, const abi::MaterialProperties& b) {
  return 1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus + (2.0 - b.poisson_ratio) / b.shear_modulus);
}
// beta = ln(e) / sqrt(ln(e)^2 + pi^2); 0 for e = 1.
inline double damping_ratio(double restitution) {
  const double log_e = std::log(restitution);
  return log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
}

// Factory adapter: `Model` is constructed from (const abi::PairSetup&) and may throw
// ParameterError (or anything else); the adapter reports it as a message.
template <class Model>
class ContactModelFactoryFor final : public abi::ContactModelFactory {
 public:
  constexpr ContactModelFactoryFor(const char* model_name, const char* model_description)
      : name_(model_name), description_(model_description) {}
  [[nodiscard]] const char* name() const noexcept override { return name_; }
  [[nodiscard]] const char* description() const noexcept override { return description_; }
  [[nodiscard]] abi::ContactModel* create(const abi::PairSetup& setup, abi::MessageBuffer message) const noexcept override {
    try {
      return new Model(setup);
    } catch (const std::exception& error) {
      write_message(message, error.what());
    } catch (...) {
      write_message(message, "unknown error");
    }
    return nullptr;
  }
  void destroy(abi::ContactModel* model) const noexcept override { delete static_cast<Model*>(model); }

 private:
  const char* name_;
  const char* description_;
};

// One contact as the per-contact function sees it (T = Lanes: four contacts, lanes.hpp).
template <class T>
struct ContactStateOf {
  T overlap;
  const T* normal;
  const T* relative_velocity;
  const T* angular_velocity_i;
  const T* angular_velocity_j;
  T radius_i, radius_j, effective_radius, effective_mass;
  double time_step;
};
template <class T>
struct ContactResultOf {
  T* force;
  T* torque_i;
  T* torque_j;
};
using ContactState = ContactStateOf<double>;
using ContactResult = ContactResultOf<double>;

// Contact c of the batch, on its own.
template <class Contact>
inline void contact_at(const abi::ContactBatch& batch, std::size_t c, Contact& contact) noexcept {
  const ContactState state{batch.overlap[c],
                           batch.normal + 3 * c,
                           batch.relative_velocity + 3 * c,
                           batch.angular_velocity_i + 3 * c,
                           batch.angular_velocity_j + 3 * c,
                           batch.radius_i[c],
                           batch.radius_j[c],
                           batch.effective_radius[c],
                           batch.effective_mass[c],
                           batch.time_step};
  contact(state, ContactResult{batch.force + 3 * c, batch.torque_i + 3 * c, batch.torque_j + 3 * c},
          batch.history + batch.history_stride * c);
}

// The loop over a batch: `contact(state, result, history)` once per contact. Compiled inside
// the plugin, so `contact` inlines; a model whose per-contact function is a template on its
// options picks the instantiation once per batch and hands it to this loop.
template <class Contact>
inline void for_each_contact(const abi::ContactBatch& batch, Contact&& contact) noexcept {
  for (std::size_t c = 0; c < batch.count; ++c) {
    contact_at(batch, c, contact);
  }
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // see lanes.hpp
#endif

namespace detail {

// array[step * (first + l) + offset] in lane l.
[[nodiscard, gnu::always_inline]] inline Lanes gather_lanes(const double* array, std::size_t step, std::size_t first,
                                                            std::size_t offset) noexcept {
  static_assert(lane_count == 4);
  const double* at = array + step * first + offset;
  return Lanes{at[0], at[step], at[2 * step], at[3 * step]};
}

// The loop of for_each_contact_in_lanes below. Always inlined, so that its caller compiled for
// AVX2 compiles it, and the contact function it inlines, for AVX2.
template <std::size_t history_slots, class Contact>
[[gnu::always_inline]] inline void contacts_in_lanes(const abi::ContactBatch& batch, Contact& contact) noexcept {
  const std::size_t stride = batch.history_stride;
  std::size_t first = 0;
  for (; first + lane_count <= batch.count; first += lane_count) {
    // Gathered into lanes: contact first + l in lane l.
    ContactStateOf<Lanes> state{};
    state.overlap = gather_lanes(batch.overlap, 1, first, 0);
    state.radius_i = gather_lanes(batch.radius_i, 1, first, 0);
    state.radius_j = gather_lanes(batch.radius_j, 1, first, 0);
    state.effective_radius = gather_lanes(batch.effective_radius, 1, first, 0);
    state.effective_mass = gather_lanes(batch.effective_mass, 1, first, 0);
    Lanes normal[3], relative_velocity[3], angular_velocity_i[3], angular_velocity_j[3], history[history_slots];
    for (std::size_t k = 0; k < 3; ++k) {
      normal[k] = gather_lanes(batch.normal, 3, first, k);
      relative_velocity[k] = gather_lanes(batch.relative_velocity, 3, first, k);
      angular_velocity_i[k] = gather_lanes(batch.angular_velocity_i, 3, first, k);
      angular_velocity_j[k] = gather_lanes(batch.angular_velocity_j, 3, first, k);
    }
    for (std::size_t k = 0; k < history_slots; ++k) history[k] = gather_lanes(batch.history, stride, first, k);
    state.normal = normal;
    state.relative_velocity = relative_velocity;
    state.angular_velocity_i = angular_velocity_i;
    state.angular_velocity_j = angular_velocity_j;
    state.time_step = batch.time_step;
    Lanes force[3], torque_i[3], torque_j[3];
    contact(state, ContactResultOf<Lanes>{force, torque_i, torque_j}, history);
    for (std::size_t l = 0; l < lane_count; ++l) {
      const std::size_t c = first + l;
      for (std::size_t k = 0; k < 3; ++k) {
        batch.force[3 * c + k] = force[k][l];
        batch.torque_i[3 * c + k] = torque_i[k][l];
        batch.torque_j[3 * c + k] = torque_j[k][l];
      }
      for (std::size_t k = 0; k < history_slots; ++k) batch.history[stride * c + k] = history[k][l];
    }
  }
  for (std::size_t c = first; c < batch.count; ++c) {
    contact_at(batch, c, contact);
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
// The same loop in AVX2 instructions: one instruction for the four lanes of an operation.
template <std::size_t history_slots, class Contact>
[[gnu::target("avx2")]] void contacts_in_lanes_avx2(const abi::ContactBatch& batch, Contact& contact) noexcept {
  contacts_in_lanes<history_slots>(batch, contact);
}

[[nodiscard]] inline bool processor_runs_avx2() noexcept {
  static const bool avx2 = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return avx2;
}
#endif

}  // namespace detail

// The loop for a per-contact function that is also a template on its number type and has no
// branch on a contact's data (lanes.hpp): `contact(state, result, history)` on four contacts at
// a time (T = Lanes), the batch's last ones one at a time (T = double), with the same results bit
// for bit; in AVX2 instructions where the processor has them, else in SSE2's (the same results:
// the same IEEE operations). `history_slots`: how many of each contact's history doubles it
// reads and writes.
template <std::size_t history_slots, class Contact>
inline void for_each_contact_in_lanes(const abi::ContactBatch& batch, Contact&& contact) noexcept {
#if defined(__x86_64__) && defined(__GNUC__)
  if (detail::processor_runs_avx2()) return detail::contacts_in_lanes_avx2<history_slots>(batch, contact);
#endif
  detail::contacts_in_lanes<history_slots>(batch, contact);
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// Batch adapter: derive `class M : public PairwiseContactModel<M>` and give M
//   void contact(const ContactState&, ContactResult, double* history) const noexcept;
// The loop over the batch is compiled inside the plugin, so `contact` inlines.
template <class Derived>
class PairwiseContactModel : public abi::ContactModel {
 public:
  void compute(const abi::ContactBatch& batch) const noexcept final {
    const auto& self = static_cast<const Derived&>(*this);
    for_each_contact(batch, [&self](const ContactState& state, ContactResult result, double* history) { self.contact(state, result, history); });
  }
};

}  // namespace tilth::plugin
