// SPDX-License-Identifier: MIT
#pragma once
// The core's own geometry kinds, registered through the same
// registry interface that plugins use.
#include "tilth/plugin/descriptor.hpp"

namespace tilth::detail {

abi::Status register_builtin_shapes(abi::Registry& registry);

}  // namespace tilth::detail
