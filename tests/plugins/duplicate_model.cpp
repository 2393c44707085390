// SPDX-License-Identifier: MIT
// A plugin that registers a contact model under a name the Hertz-Mindlin plugin already has.
#include "tilth/plugin/plugin.hpp"

namespace {
class Silent final : public tilth::plugin::PairwiseContactModel<Silent> {
 public:
  explicit Silent(const tilth::abi::PairSetup&) {}
  void contact(const tilth::plugin::ContactState&, tilth::plugin::ContactResult out, double*) const noexcept {
    for (int k = 0; k < 3; ++k) out.force[k] = out.torque_i[k] = out.torque_j[k] = 0.0;
  }
};
constexpr tilth::plugin::ContactModelFactoryFor<Silent> factory{"hertz_mindlin", "an impostor"};
tilth::abi::Status register_impostor(tilth::abi::Registry& registry, tilth::abi::MessageBuffer) {
  return registry.add_contact_model(factory);
}
}  // namespace
TILTH_PLUGIN("duplicate-model", "1.0", register_impostor)
