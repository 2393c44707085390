// SPDX-License-Identifier: MIT
// A plugin whose registration throws an exception of a type it defines itself (its type
// information lives in this library), or with TILTH_THROW_NON_STD one that is no std::exception.
#include <stdexcept>

#include "tilth/plugin/plugin.hpp"

namespace {
class LicenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

tilth::abi::Status register_throws(tilth::abi::Registry&, tilth::abi::MessageBuffer) {
#ifdef TILTH_THROW_NON_STD
  throw 42;
#else
  throw LicenceError("licence server unreachable");
#endif
}
}  // namespace
TILTH_PLUGIN("throwing-registration", "1.0", register_throws)
