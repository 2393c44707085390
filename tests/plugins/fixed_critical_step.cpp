// SPDX-License-Identifier: MIT
// A contact model whose critical time step is whatever its parameter `critical_step` (s) says,
// zero and negative included, or NaN where `not_a_number` is 1: the host must size the step by
// it and refuse one that is not positive, naming the model. It exerts no force. Optionally it
// asks for `history_slots` slots and reports `range` (m) as its interaction range (NaN where
// `range_not_a_number` is 1), for the host's checks of those.
#include <cstddef>
#include <limits>

#include "tilth/plugin/plugin.hpp"

namespace {
class FixedCriticalStep final : public tilth::plugin::PairwiseContactModel<FixedCriticalStep> {
 public:
  explicit FixedCriticalStep(const tilth::abi::PairSetup& setup) {
    tilth::plugin::ParameterReader parameters(setup.parameters);
    critical_step_ = parameters.number("critical_step", -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
    if (parameters.number_or("not_a_number", 0.0, 0.0, 1.0) == 1.0) critical_step_ = std::numeric_limits<double>::quiet_NaN();
    history_slots_ = static_cast<std::size_t>(parameters.number_or("history_slots", 0.0, 0.0, 1e9));
    range_ = parameters.number_or("range", 0.0, 0.0, 1.0);
    if (parameters.number_or("range_not_a_number", 0.0, 0.0, 1.0) == 1.0) range_ = std::numeric_limits<double>::quiet_NaN();
    parameters.finish("critical_step, not_a_number, history_slots, range, range_not_a_number");
  }
  [[nodiscard]] double critical_time_step(double /*radius*/, double /*mass*/) const noexcept override { return critical_step_; }
  [[nodiscard]] std::size_t history_slots() const noexcept override { return history_slots_; }
  [[nodiscard]] double interaction_range(double /*effective_radius*/) const noexcept override { return range_; }
  void contact(const tilth::plugin::ContactState&, tilth::plugin::ContactResult out, double*) const noexcept {
    for (int k = 0; k < 3; ++k) out.force[k] = out.torque_i[k] = out.torque_j[k] = 0.0;
  }

 private:
  double critical_step_;
  std::size_t history_slots_ = 0;
  double range_ = 0.0;
};
constexpr tilth::plugin::ContactModelFactoryFor<FixedCriticalStep> factory{"fixed_critical_step", "a critical step set by parameter"};
tilth::abi::Status register_models(tilth::abi::Registry& registry, tilth::abi::MessageBuffer) { return registry.add_contact_model(factory); }
}  // namespace
TILTH_PLUGIN("fixed-critical-step", "1.0", register_models)
