// SPDX-License-Identifier: MIT
// A plugin whose registration reports an error with a message.
#include "tilth/plugin/plugin.hpp"

namespace {
tilth::abi::Status register_fails(tilth::abi::Registry&, tilth::abi::MessageBuffer message) {
  tilth::plugin::write_message(message, "licence file missing");
  return tilth::abi::Status::failed;
}
}  // namespace
TILTH_PLUGIN("failing-registration", "1.0", register_fails)
