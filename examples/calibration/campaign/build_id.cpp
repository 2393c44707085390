// SPDX-License-Identifier: MIT
// The one file that includes the generated build id, so a new commit recompiles only this.
#include "build_id.hpp"

#include "store.hpp"

namespace tilth::calibration::campaign {

const char* program_build() { return build_id; }

}  // namespace tilth::calibration::campaign
