// SPDX-License-Identifier: MIT
// A plugin that registers a contact model under a name the Hertz-Mindlin plugin already has.
// Built twice: duplicate_model returns the host's refusal; ignored_clash (TILTH_IGNORE_REFUSAL)
// ignores it, registers a second model of its own and returns ok anyway.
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
#ifdef TILTH_IGNORE_REFUSAL
constexpr tilth::plugin::ContactModelFactoryFor<Silent> other{"ignored_clash_silent", "a model of its own"};
tilth::abi::Status register_regardless(tilth::abi::Registry& registry, tilth::abi::MessageBuffer) {
  (void)registry.add_contact_model(impostor);
  return registry.add_contact_model(other);
}
#else
tilth::abi::Status register_impostor(tilth::abi::Registry& registry, tilth::abi::MessageBuffer) {
  return registry.add_contact_model(impostor);
}
#endif
}  // namespace
#ifdef TILTH_IGNORE_REFUSAL
TILTH_PLUGIN("ignored-clash", "1.0", register_regardless)
#else
TILTH_PLUGIN("duplicate-model", "1.0", register_impostor)
#endif
