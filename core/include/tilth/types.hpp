// SPDX-License-Identifier: MIT
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace tilth {

using Vec3 = Eigen::Vector3d;
using Quaternion = Eigen::Quaterniond;
using ParticleId = std::uint64_t;
using MaterialId = std::uint32_t;
using GeometryId = std::uint32_t;

}  // namespace tilth
