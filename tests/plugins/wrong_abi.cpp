// SPDX-License-Identifier: MIT
// A plugin that claims a future major ABI version: the host must refuse it before registering.
#include "tilth/plugin/plugin.hpp"

namespace {
tilth::abi::Status register_nothing(tilth::abi::Registry&, tilth::abi::MessageBuffer) { return tilth::abi::Status::ok; }
const tilth::abi::PluginDescriptor* descriptor() {
  static const tilth::abi::PluginDescriptor d{tilth::abi::pack_version(99, 0, 0), TILTH_TOOLCHAIN_TAG, "wrong-abi", "1.0", register_nothing};
  return &d;
}
}  // namespace
BOOST_DLL_ALIAS(descriptor, tilth_plugin_descriptor)
