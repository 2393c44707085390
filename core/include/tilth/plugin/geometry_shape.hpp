// SPDX-License-Identifier: MIT
#pragma once
// Geometry-kind interface of the plugin ABI. A shape is described in its own (local) frame;
// the core places it in the world with a pose, moves it, and transforms queries into that frame.
#include "tilth/plugin/abi.hpp"

namespace tilth::abi {

// One contact between a sphere and a shape, in the shape's local frame.
struct SurfaceContact {
  double point[3];      // m, the point of the surface closest to the sphere's centre
  double normal[3];     // unit, from the surface towards the sphere's centre
  double overlap;       // m, radius - distance; negative across a gap
  std::uint32_t element;  // the surface element touched (triangle, segment), keys the history
};

class GeometryShape {
 public:
  GeometryShape() = default;
  GeometryShape(const GeometryShape&) = delete;
  GeometryShape& operator=(const GeometryShape&) = delete;

  // Axis-aligned bounds in the local frame (m); infinite components are allowed (a plane).
  // Called at set-up.
  virtual void bounds(double lower[3], double upper[3]) const noexcept = 0;

  // Contacts of the sphere (centre in the local frame, radius) with the surface, including
  // those across a gap of up to `range` (m). Writes at most `capacity` contacts and returns how
  // many there are; the core calls again with a larger buffer when that exceeds `capacity`.
  // A contact through an edge or vertex shared by several elements is reported once.
  // Called every step for spheres near the shape, possibly from several threads at once.
  [[nodiscard]] virtual std::size_t find_contacts(const double centre[3], double radius, double range,
                                                  SurfaceContact* out, std::size_t capacity) const noexcept = 0;

  // Triangulated surface for output (VTK), in the local frame. Writes up to `capacity`
  // triangles (9 doubles each) into `vertices` and returns how many there are. Default: none.
  [[nodiscard]] virtual std::size_t surface_triangles(double* vertices, std::size_t capacity) const noexcept {
    (void)vertices;
    (void)capacity;
    return 0;
  }

 protected:
  virtual ~GeometryShape() = default;
};

class GeometryFactory {
 public:
  [[nodiscard]] virtual const char* name() const noexcept = 0;  // the scene's `kind:`
  [[nodiscard]] virtual const char* description() const noexcept = 0;
  // Creates a shape from its parameters, or returns nullptr and writes why into `message`.
  [[nodiscard]] virtual GeometryShape* create(const ParameterList& parameters, MessageBuffer message) const noexcept = 0;
  virtual void destroy(GeometryShape* shape) const noexcept = 0;

 protected:
  ~GeometryFactory() = default;
};

}  // namespace tilth::abi
