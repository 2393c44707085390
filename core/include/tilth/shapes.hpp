// SPDX-License-Identifier: MIT
#pragma once
// The built-in shapes, usable directly from code (the scene file reaches them by `kind:`).
// Each is a thin, two-sided surface: a sphere on either side is pushed away from it.
#include <filesystem>
#include <memory>
#include <vector>

#include "tilth/plugin/geometry_shape.hpp"
#include "tilth/types.hpp"

namespace tilth {

// A triangle in the local frame.
struct Triangle {
  Vec3 a, b, c;
};

// Reads an STL file, ASCII or binary, into triangles (m, scaled by `scale`). Throws
// tilth::Error naming the file and what is wrong with it.
std::vector<Triangle> read_stl(const std::filesystem::path& file, double scale = 1.0);

// Factories for code that builds a world without a scene file. The shapes are owned by the
// core and need no plugin.
std::shared_ptr<abi::GeometryShape> make_plane();                                  // z = 0, normal +z, one-sided
std::shared_ptr<abi::GeometryShape> make_rectangle(double length_x, double width_y);  // centred, in z = 0
std::shared_ptr<abi::GeometryShape> make_mesh(std::vector<Triangle> triangles);
// Wall of a cylinder about +z from z = 0 to `height` (inside and outside), with optional
// bottom (z = 0) and top discs: a container, or closed at both ends, a rod.
std::shared_ptr<abi::GeometryShape> make_cylinder(double radius, double height, bool with_bottom, bool with_top = false);
// Cone frustum about +z: radius `bottom_radius` at z = 0, `top_radius` at z = `height` (a funnel
// when bottom < top).
std::shared_ptr<abi::GeometryShape> make_cone(double bottom_radius, double top_radius, double height);

}  // namespace tilth
