# SPDX-License-Identifier: MIT
# Warning flags for tilth's own targets (not imposed on consumers).
function(tilth_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
endfunction()
