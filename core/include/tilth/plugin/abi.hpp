// SPDX-License-Identifier: MIT
#pragma once
// The plugin ABI: plain data and status codes that cross the boundary between the core and a
// plugin shared object. Nothing here throws, allocates for the other side, or passes a
// standard-library container; C++ objects cross only as the versioned abstract interfaces of
// contact_model.hpp, geometry_shape.hpp and particle_source.hpp.
#include <cstddef>
#include <cstdint>

namespace tilth::abi {

// Version of the plugin ABI, packed as major (bits 20-31), minor (10-19), patch (0-9).
// The host loads a plugin whose major equals its own and whose minor is not newer.
inline constexpr std::uint32_t pack_version(std::uint32_t major, std::uint32_t minor, std::uint32_t patch) {
  return (major << 20U) | (minor << 10U) | patch;
}
inline constexpr std::uint32_t version_major(std::uint32_t packed) { return packed >> 20U; }
inline constexpr std::uint32_t version_minor(std::uint32_t packed) { return (packed >> 10U) & 0x3FFU; }
inline constexpr std::uint32_t version_patch(std::uint32_t packed) { return packed & 0x3FFU; }

inline constexpr std::uint32_t abi_version = pack_version(0, 1, 0);

// Compiler family, its major version and the C++ standard library, so that a plugin built by
// a toolchain whose vtable or exception layout may differ is refused instead of crashing.
#define TILTH_STRINGIFY_DETAIL(x) #x
#define TILTH_STRINGIFY(x) TILTH_STRINGIFY_DETAIL(x)
#if defined(__clang__)
#define TILTH_COMPILER_TAG "clang-" TILTH_STRINGIFY(__clang_major__)
#elif defined(__GNUC__)
#define TILTH_COMPILER_TAG "gcc-" TILTH_STRINGIFY(__GNUC__)
#else
#define TILTH_COMPILER_TAG "unknown"
#endif
#if defined(_LIBCPP_VERSION)
#define TILTH_STDLIB_TAG "libc++"
#else
#define TILTH_STDLIB_TAG "libstdc++"
#endif
// Itanium C++ ABI is shared by gcc and clang with libstdc++, so only the library is part of
// the tag that must match; the compiler is recorded for messages.
#define TILTH_TOOLCHAIN_TAG "itanium/" TILTH_STDLIB_TAG

enum class Status : std::int32_t {
  ok = 0,
  invalid_argument = 1,  // a parameter is unknown, missing or out of its physical range
  unsupported = 2,       // the request is valid but this plugin cannot serve it
  failed = 3,            // anything else; the message says what
};

// A buffer the core owns and a plugin writes a NUL-terminated message into on failure.
struct MessageBuffer {
  char* text;
  std::size_t capacity;
};

// Named scalar parameters from a scene or from code. A model gets exactly the parameters that
// the scene gave for its material pair and must refuse any name it does not know.
struct NumberParameter {
  const char* name;
  double value;
};
struct TextParameter {
  const char* name;
  const char* value;
};
struct ParameterList {
  const NumberParameter* numbers;
  std::size_t number_count;
  const TextParameter* texts;
  std::size_t text_count;
};

}  // namespace tilth::abi
