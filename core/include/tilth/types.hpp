// SPDX-License-Identifier: MIT
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace tilth {

using Vec3 = Eigen::Vector3d;
using Quaternion = Eigen::Quaterniond;

// The library's classes hold Eigen types whose alignment Eigen derives from the instruction
// set (16 bytes for SSE2 or NEON, 32 for AVX, 64 for AVX-512): code built with -mavx2 or
// -march=native against a library built without would lay them out differently and read
// garbage. tilth fixes it at 16 bytes everywhere (the Tilth::core CMake target passes
// -DEIGEN_MAX_STATIC_ALIGN_BYTES=16 on to its users; without CMake, pass it yourself).
static_assert(alignof(Quaternion) == 16,
              "tilth is built with -DEIGEN_MAX_STATIC_ALIGN_BYTES=16: build code that includes its headers with it too");
using ParticleId = std::uint64_t;
using MaterialId = std::uint32_t;
using GeometryId = std::uint32_t;

}  // namespace tilth
