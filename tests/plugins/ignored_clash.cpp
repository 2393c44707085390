// SPDX-License-Identifier: MIT
// A plugin that registers a contact model under a name the Hertz-Mindlin plugin already has,
// ignores the refusal, registers a second model and returns ok anyway.
#include "tilth/plugin/plugin.hpp"

namespace {
class Silent final : public tilth::plugin::PairwiseContactModel<Silent> {
 public:
  explicit Silent(const tilth::abi::PairSetup&) {}
  void contact(const tilth::plugin::ContactState&, tilth::plugin::ContactResult out, double*) const noexcept {
    for (int k = 0; k < 3; ++k) out.force[k] = out.torque_i[k] = out.torque_j[k] = 0.0;
  }
};
constexpr tilth::plugin::ContactModelFactoryFor<Silent> impostor{"hertz_mindlin", "an impostor"};
constexpr tilth::plugin::ContactModelFactoryFor<Silent> other{"ignored_clash_silent", "a model of its own"};
tilth::abi::Status register_regardless(tilth::abi::Registry& registry, tilth::abi::MessageBuffer) {
  (void)registry.add_contact_model(impostor);
  return registry.add_contact_model(other);
}
}  // namespace
TILTH_PLUGIN("ignored-clash", "1.0", register_regardless)
