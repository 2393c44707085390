// SPDX-License-Identifier: MIT
#pragma once
// Several contacts at once. A per-contact function written as a template on its number type T
// runs on T = double (one contact) and on T = Lanes (four contacts, one in each lane of a SIMD
// vector: the compiler's vector extensions, so two SSE2 operations each on any x86-64 and one
// AVX2 operation where the batch loop is compiled for AVX2). Such a function has no branch on a
// contact's data: both outcomes are computed and `select` picks one in each lane (an outcome
// that costs much and is seldom taken may be skipped when `any` says no lane takes it). Lane
// operations are the IEEE operations of the scalar code, in the same order (tilth builds with
// -ffp-contract=off: no fused multiply-adds), so the lanes give the same results bit for bit
// as one contact at a time.
#include <cmath>
#include <cstddef>

// A function that takes or returns Lanes by value must be inlined into its caller: code built
// for AVX2 (the batch loop's AVX2 form) passes a vector in a register where code built without
// AVX expects it in memory, so an out-of-line call between the two would garble it (what GCC's
// -Wpsabi note warns of). These helpers, and the templates of hertzian.hpp that take T by
// value, are therefore always inlined, and the note is off for them here and in plugin.hpp's
// loop; code that calls them itself turns it off (tilth_add_plugin does).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace tilth::plugin {

inline constexpr std::size_t lane_count = 4;
using Lanes = double __attribute__((vector_size(lane_count * sizeof(double))));
using LaneMask = decltype(Lanes{} < Lanes{});  // a comparison's result: all ones or zero in each lane

// `value` in every lane (T = double: the value).
template <class T>
[[nodiscard, gnu::always_inline]] inline T splat(double value) noexcept {
  if constexpr (sizeof(T) == sizeof(double)) {
    return value;
  } else {
    return T{value, value, value, value};
  }
}

// `a` where `condition` holds, else `b`; both are computed.
[[nodiscard, gnu::always_inline]] inline double select(bool condition, double a, double b) noexcept { return condition ? a : b; }
[[nodiscard, gnu::always_inline]] inline Lanes select(LaneMask condition, Lanes a, Lanes b) noexcept { return condition ? a : b; }

// Whether `condition` holds in any lane: work that only some lanes would select can be skipped
// when none does (the selected results are the same either way).
[[nodiscard, gnu::always_inline]] inline bool any(bool condition) noexcept { return condition; }
[[nodiscard, gnu::always_inline]] inline bool any(LaneMask condition) noexcept {
  bool found = false;
  for (std::size_t k = 0; k < lane_count; ++k) found = found || condition[k] != 0;
  return found;
}

[[nodiscard, gnu::always_inline]] inline double square_root(double x) noexcept { return std::sqrt(x); }
[[nodiscard, gnu::always_inline]] inline Lanes square_root(Lanes x) noexcept {
  Lanes root;
  for (std::size_t k = 0; k < lane_count; ++k) root[k] = std::sqrt(x[k]);
  return root;
}

[[nodiscard, gnu::always_inline]] inline double magnitude(double x) noexcept { return std::abs(x); }
[[nodiscard, gnu::always_inline]] inline Lanes magnitude(Lanes x) noexcept {
  Lanes result;
  for (std::size_t k = 0; k < lane_count; ++k) result[k] = std::abs(x[k]);
  return result;
}

}  // namespace tilth::plugin

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
