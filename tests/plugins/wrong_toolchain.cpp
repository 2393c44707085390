// SPDX-License-Identifier: MIT
// A plugin built (it claims) with another C++ standard library.
#include "tilth/plugin/plugin.hpp"

namespace {
tilth::abi::Status register_nothing(tilth::abi::Registry&, tilth::abi::MessageBuffer) { return tilth::abi::Status::ok; }
const tilth::abi::PluginDescriptor* descriptor() {
  static const tilth::abi::PluginDescriptor d{tilth::abi::abi_version, "itanium/some-other-stdlib", "wrong-toolchain", "1.0", register_nothing};
  return &d;
}
}  // namespace
BOOST_DLL_ALIAS(descriptor, tilth_plugin_descriptor)
