# SPDX-License-Identifier: MIT
# Warning and floating-point flags for tilth's own targets (not imposed on consumers).
# -fno-math-errno: nothing reads errno, so a square root needs no check and call beside it;
# -ffp-contract=off: no fused multiply-adds, so the results are the same bit for bit whichever
# instruction set the compiler targets (the IEEE operations the source writes, in its order).
# GCC's -Wpsabi note on SIMD vectors passed by value is off, as for plugins (TilthPlugin.cmake).
function(tilth_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -fno-math-errno -ffp-contract=off
                                           $<$<CXX_COMPILER_ID:GNU>:-Wno-psabi>)
endfunction()
