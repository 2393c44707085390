// SPDX-License-Identifier: MIT
#include "tilth/shapes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "builtins.hpp"
#include "tilth/error.hpp"
#include "tilth/plugin/plugin.hpp"

namespace tilth {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// Appends a contact unless one with the same point or element exists (an edge or vertex shared
// by two elements is one contact, not two). Returns the new count.
std::size_t add_contact(const Vec3& point, const Vec3& centre, double radius, std::uint32_t element,
                        abi::SurfaceContact* out, std::size_t capacity, std::size_t count, double tolerance) {
  for (std::size_t k = 0; k < std::min(count, capacity); ++k) {
    const Vec3 other(out[k].point[0], out[k].point[1], out[k].point[2]);
    if ((other - point).squaredNorm() <= tolerance * tolerance || out[k].element == element) return count;
  }
  if (count < capacity) {
    Vec3 offset = centre - point;
    const double distance = offset.norm();
    const Vec3 normal = distance > 0.0 ? Vec3(offset / distance) : Vec3::UnitZ();
    abi::SurfaceContact& contact = out[count];
    for (int k = 0; k < 3; ++k) {
      contact.point[k] = point[k];
      contact.normal[k] = normal[k];
    }
    contact.overlap = radius - distance;
    contact.element = element;
  }
  return count + 1;
}

// The part of a triangle a closest point lies on: a vertex (a, b, c), an edge (ab, bc, ca)
// or the face's interior.
enum class Feature : std::uint8_t { vertex_a, vertex_b, vertex_c, edge_ab, edge_bc, edge_ca, face };

struct ClosestPoint {
  Vec3 point;
  Feature feature;
};

// Closest point of a triangle to p (Voronoi regions of vertices, edges and face).
ClosestPoint closest_point_on_triangle(const Vec3& p, const Triangle& t) {
  const Vec3 ab = t.b - t.a, ac = t.c - t.a, ap = p - t.a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {t.a, Feature::vertex_a};
  const Vec3 bp = p - t.b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {t.b, Feature::vertex_b};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {t.a + ab * (d1 / (d1 - d3)), Feature::edge_ab};
  const Vec3 cp = p - t.c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {t.c, Feature::vertex_c};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {t.a + ac * (d2 / (d2 - d6)), Feature::edge_ca};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return {t.b + (t.c - t.b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), Feature::edge_bc};
  const double denominator = 1.0 / (va + vb + vc);
  return {t.a + ab * (vb * denominator) + ac * (vc * denominator), Feature::face};
}

std::size_t write_triangles(const std::vector<Triangle>& triangles, double* vertices, std::size_t capacity) {
  for (std::size_t k = 0; k < std::min(capacity, triangles.size()); ++k) {
    const Triangle& t = triangles[k];
    for (int d = 0; d < 3; ++d) {
      vertices[9 * k + d] = t.a[d];
      vertices[9 * k + 3 + d] = t.b[d];
      vertices[9 * k + 6 + d] = t.c[d];
    }
  }
  return triangles.size();
}

class Plane final : public abi::GeometryShape {
 public:
  void bounds(double lower[3], double upper[3]) const noexcept override {
    for (int k = 0; k < 3; ++k) {
      lower[k] = -infinity;
      upper[k] = infinity;
    }
    upper[2] = 0.0;
  }
  std::size_t find_contacts(const double centre[3], double radius, double range, abi::SurfaceContact* out,
                            std::size_t capacity) const noexcept override {
    // One-sided: a sphere whose centre went below the plane is lost to it, not pulled back.
    const double height = centre[2];
    if (height >= radius + range || height <= -radius) return 0;
    if (capacity == 0) return 1;
    out[0] = abi::SurfaceContact{{centre[0], centre[1], 0.0}, {0.0, 0.0, 1.0}, radius - height, 0};
    return 1;
  }
  std::size_t surface_triangles(double* vertices, std::size_t capacity) const noexcept override {
    const double h = 0.5;  // a 1 m square stands for the infinite plane in pictures
    return write_triangles({{{-h, -h, 0}, {h, -h, 0}, {h, h, 0}}, {{-h, -h, 0}, {h, h, 0}, {-h, h, 0}}}, vertices, capacity);
  }
};

class Rectangle final : public abi::GeometryShape {
 public:
  Rectangle(double length_x, double width_y) : half_x_(0.5 * length_x), half_y_(0.5 * width_y) {}
  void bounds(double lower[3], double upper[3]) const noexcept override {
    lower[0] = -half_x_, lower[1] = -half_y_, lower[2] = 0.0;
    upper[0] = half_x_, upper[1] = half_y_, upper[2] = 0.0;
  }
  std::size_t find_contacts(const double centre[3], double radius, double range, abi::SurfaceContact* out,
                            std::size_t capacity) const noexcept override {
    const Vec3 c(centre[0], centre[1], centre[2]);
    const Vec3 point(std::clamp(c.x(), -half_x_, half_x_), std::clamp(c.y(), -half_y_, half_y_), 0.0);
    Vec3 offset = c - point;
    const double distance = offset.norm();
    if (distance >= radius + range) return 0;
    if (capacity == 0) return 1;
    // On the face, the normal is the face's, on the side the sphere is.
    Vec3 normal = distance > 0.0 ? Vec3(offset / distance) : Vec3::UnitZ();
    out[0] = abi::SurfaceContact{{point.x(), point.y(), 0.0}, {normal.x(), normal.y(), normal.z()}, radius - distance, 0};
    return 1;
  }
  std::size_t surface_triangles(double* vertices, std::size_t capacity) const noexcept override {
    const double x = half_x_, y = half_y_;
    return write_triangles({{{-x, -y, 0}, {x, -y, 0}, {x, y, 0}}, {{-x, -y, 0}, {x, y, 0}, {-x, y, 0}}}, vertices, capacity);
  }

 private:
  double half_x_, half_y_;
};

// A mesh's triangles without those of no area (a sliver along a line, three equal corners),
// which CAD exports contain: they have no surface, and their edges would count as contact
// features. Throws for a non-finite vertex, and when no triangle is left.
std::vector<Triangle> without_degenerate(std::vector<Triangle> triangles) {
  if (triangles.empty()) throw Error("a mesh needs at least one triangle");
  Vec3 lower = Vec3::Constant(infinity), upper = Vec3::Constant(-infinity);
  for (std::size_t k = 0; k < triangles.size(); ++k)
    for (const Vec3* v : {&triangles[k].a, &triangles[k].b, &triangles[k].c}) {
      if (!v->allFinite())
        throw Error(fmt::format("triangle {} of the mesh has a non-finite vertex ({}, {}, {})", k + 1, v->x(), v->y(), v->z()));
      lower = lower.cwiseMin(*v);
      upper = upper.cwiseMax(*v);
    }
  const double size = (upper - lower).maxCoeff();
  std::erase_if(triangles, [&](const Triangle& t) { return !((t.b - t.a).cross(t.c - t.a).norm() > 1e-14 * size * size); });
  if (triangles.empty()) throw Error("the mesh has no triangle of non-zero area");
  return triangles;
}

// Triangles binned into a uniform grid, so a query tests only the triangles near it. The
// triangles' shared edges and vertices are found once (corners welded within a tolerance), so
// that a sphere is seen to touch an edge or vertex only where no triangle sharing it is nearer:
// a sphere on a face next to a coplanar neighbour touches the face, not also the shared edge.
class Mesh final : public abi::GeometryShape {
 public:
  explicit Mesh(std::vector<Triangle> triangles) : triangles_(without_degenerate(std::move(triangles))) {
    // Element ids (patches, then edges, then vertices) must fit the contact's 32-bit element.
    if (triangles_.size() > std::numeric_limits<std::uint32_t>::max() / 8)
      throw Error(fmt::format("a mesh of {} triangles is too large (at most {})", triangles_.size(),
                              std::numeric_limits<std::uint32_t>::max() / 8));
    lower_ = Vec3::Constant(infinity);
    upper_ = Vec3::Constant(-infinity);
    double edge_sum = 0.0;
    for (const auto& t : triangles_) {
      for (const Vec3* v : {&t.a, &t.b, &t.c}) {
        lower_ = lower_.cwiseMin(*v);
        upper_ = upper_.cwiseMax(*v);
      }
      edge_sum += (t.b - t.a).norm() + (t.c - t.b).norm() + (t.a - t.c).norm();
    }
    // Cells about two mean edges wide keep a handful of triangles each.
    const Vec3 extent = (upper_ - lower_).cwiseMax(1e-12);
    cell_ = std::max(2.0 * edge_sum / (3.0 * static_cast<double>(triangles_.size())), extent.maxCoeff() / 256.0);
    tolerance_ = 1e-9 * extent.maxCoeff();
    // At most a few bins per triangle: a few small triangles far apart would otherwise span a
    // 256^3 grid (400 MB of empty bins).
    const double bin_budget = std::max(4096.0, 16.0 * static_cast<double>(triangles_.size()));
    const auto grid_cells = [&] {
      double cells = 1.0;
      for (int d = 0; d < 3; ++d) cells *= std::max(1.0, std::ceil(extent[d] / cell_));
      return cells;
    };
    while (grid_cells() > bin_budget) cell_ *= 1.01 * std::cbrt(grid_cells() / bin_budget);
    for (int d = 0; d < 3; ++d) cells_[d] = std::max(1L, static_cast<long>(std::ceil(extent[d] / cell_)));
    bins_.assign(static_cast<std::size_t>(cells_[0] * cells_[1] * cells_[2]), {});
    for (std::uint32_t k = 0; k < triangles_.size(); ++k) {
      const Triangle& t = triangles_[k];
      const Vec3 lo = t.a.cwiseMin(t.b).cwiseMin(t.c), hi = t.a.cwiseMax(t.b).cwiseMax(t.c);
      const auto a = cell_of(lo), b = cell_of(hi);
      for (long x = a[0]; x <= b[0]; ++x)
        for (long y = a[1]; y <= b[1]; ++y)
          for (long z = a[2]; z <= b[2]; ++z) bins_[index(x, y, z)].push_back(k);
    }
    build_topology();
  }
  void bounds(double lower[3], double upper[3]) const noexcept override {
    for (int k = 0; k < 3; ++k) {
      lower[k] = lower_[k];
      upper[k] = upper_[k];
    }
  }
  std::size_t find_contacts(const double centre[3], double radius, double range, abi::SurfaceContact* out,
                            std::size_t capacity) const noexcept override {
    const Vec3 c(centre[0], centre[1], centre[2]);
    const double reach = radius + range;
    if (((c.array() + reach) < lower_.array()).any() || ((c.array() - reach) > upper_.array()).any()) return 0;
    const auto a = cell_of(c - Vec3::Constant(reach)), b = cell_of(c + Vec3::Constant(reach));
    std::size_t count = 0;
    // Visit each candidate triangle once, in increasing index, so results are deterministic.
    candidates_scratch().clear();
    for (long x = a[0]; x <= b[0]; ++x)
      for (long y = a[1]; y <= b[1]; ++y)
        for (long z = a[2]; z <= b[2]; ++z)
          for (std::uint32_t k : bins_[index(x, y, z)]) candidates_scratch().push_back(k);
    auto& candidates = candidates_scratch();
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    double nearest_squared = reach * reach;
    Vec3 nearest_point = Vec3::Zero();
    std::uint32_t nearest_element = 0;
    for (std::uint32_t k : candidates) {
      const auto [point, feature] = closest_point_on_triangle(c, triangles_[k]);
      const double squared = (c - point).squaredNorm();
      if (squared >= reach * reach) continue;
      if (squared < nearest_squared) nearest_squared = squared, nearest_point = point, nearest_element = element_of(k, feature);
      if (is_contact(c, k, feature, point))
        count = add_contact(point, c, radius, element_of(k, feature), out, capacity, count, tolerance_);
    }
    // The nearest point of the mesh touches whatever the test above decided (rounding cannot
    // lose the sphere's one certain contact); add_contact drops it when already there.
    if (nearest_squared < reach * reach) count = add_contact(nearest_point, c, radius, nearest_element, out, capacity, count, tolerance_);
    return count;
  }
  std::size_t surface_triangles(double* vertices, std::size_t capacity) const noexcept override {
    return write_triangles(triangles_, vertices, capacity);
  }

 private:
  static std::vector<std::uint32_t>& candidates_scratch() {
    thread_local std::vector<std::uint32_t> scratch;  // queries may come from several threads
    return scratch;
  }
  [[nodiscard]] std::array<long, 3> cell_of(const Vec3& p) const {
    std::array<long, 3> cell{};
    for (int d = 0; d < 3; ++d)
      cell[d] = std::clamp(static_cast<long>(std::floor((p[d] - lower_[d]) / cell_)), 0L, cells_[d] - 1);
    return cell;
  }
  [[nodiscard]] std::size_t index(long x, long y, long z) const {
    return static_cast<std::size_t>((z * cells_[1] + y) * cells_[0] + x);
  }

  // Shared vertices (corners within tolerance_ of each other), edges (vertex pairs), the
  // triangles sharing each, and the flat patches (edge-connected coplanar triangles).
  void build_topology() {
    const std::size_t n = triangles_.size();
    // Weld corners through a hash of cells tolerance_ wide, searching the neighbouring cells.
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> weld_cells;
    std::vector<Vec3> vertices;
    auto weld_cell = [&](long x, long y, long z) {
      return (static_cast<std::uint64_t>(x) * 73856093U) ^ (static_cast<std::uint64_t>(y) * 19349663U) ^
             (static_cast<std::uint64_t>(z) * 83492791U);
    };
    corner_vertex_.resize(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      const Triangle& t = triangles_[k];
      const Vec3* corners[3] = {&t.a, &t.b, &t.c};
      for (std::size_t i = 0; i < 3; ++i) {
        const Vec3 q = (*corners[i] - lower_) / tolerance_;
        const long x = std::lround(q.x()), y = std::lround(q.y()), z = std::lround(q.z());
        std::uint32_t found = std::numeric_limits<std::uint32_t>::max();
        for (long dx = -1; dx <= 1 && found == std::numeric_limits<std::uint32_t>::max(); ++dx)
          for (long dy = -1; dy <= 1 && found == std::numeric_limits<std::uint32_t>::max(); ++dy)
            for (long dz = -1; dz <= 1 && found == std::numeric_limits<std::uint32_t>::max(); ++dz) {
              const auto bucket = weld_cells.find(weld_cell(x + dx, y + dy, z + dz));
              if (bucket == weld_cells.end()) continue;
              for (std::uint32_t v : bucket->second)
                if ((vertices[v] - *corners[i]).squaredNorm() <= tolerance_ * tolerance_) {
                  found = v;
                  break;
                }
            }
        if (found == std::numeric_limits<std::uint32_t>::max()) {
          found = static_cast<std::uint32_t>(vertices.size());
          vertices.push_back(*corners[i]);
          weld_cells[weld_cell(x, y, z)].push_back(found);
        }
        corner_vertex_[3 * k + i] = found;
      }
    }
    // Edges ab, bc, ca of each triangle, numbered in order of first appearance.
    std::unordered_map<std::uint64_t, std::uint32_t> edge_of_pair;
    triangle_edge_.resize(3 * n);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t i = 0; i < 3; ++i) {
        const std::uint32_t u = corner_vertex_[3 * k + i], w = corner_vertex_[3 * k + (i + 1) % 3];
        const std::uint64_t pair = (static_cast<std::uint64_t>(std::min(u, w)) << 32U) | std::max(u, w);
        triangle_edge_[3 * k + i] = edge_of_pair.try_emplace(pair, static_cast<std::uint32_t>(edge_of_pair.size())).first->second;
      }
    const std::size_t edge_count = edge_of_pair.size(), vertex_count = vertices.size();
    auto incidence = [n](const std::vector<std::uint32_t>& of_corner, std::size_t items, std::vector<std::uint32_t>& start,
                         std::vector<std::uint32_t>& sharing) {
      start.assign(items + 1, 0);
      for (std::size_t s = 0; s < 3 * n; ++s)
        if (s % 3 == 0 || of_corner[s] != of_corner[s - 1]) ++start[of_corner[s] + 1];
      for (std::size_t e = 0; e < items; ++e) start[e + 1] += start[e];
      sharing.resize(start[items]);
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t s = 0; s < 3 * n; ++s)
        if (s % 3 == 0 || of_corner[s] != of_corner[s - 1]) sharing[fill[of_corner[s]]++] = static_cast<std::uint32_t>(s / 3);
    };
    incidence(triangle_edge_, edge_count, edge_start_, edge_triangles_);
    incidence(corner_vertex_, vertex_count, vertex_start_, vertex_triangles_);

    // Patches: triangles joined across shared edges where their planes agree (within about
    // 1e-6 rad), by union-find, numbered in order of their lowest triangle.
    std::vector<std::uint32_t> parent(n);
    for (std::uint32_t k = 0; k < n; ++k) parent[k] = k;
    auto root = [&parent](std::uint32_t k) {
      while (parent[k] != k) k = parent[k] = parent[parent[k]];
      return k;
    };
    auto unit_normal = [this](std::uint32_t k) -> Vec3 {
      const Triangle& t = triangles_[k];
      const Vec3 normal = (t.b - t.a).cross(t.c - t.a);
      const double length = normal.norm();
      return length > 0.0 ? Vec3(normal / length) : Vec3::Zero();
    };
    for (std::size_t e = 0; e < edge_count; ++e)
      for (std::uint32_t s = edge_start_[e]; s + 1 < edge_start_[e + 1]; ++s)
        for (std::uint32_t r = s + 1; r < edge_start_[e + 1]; ++r) {
          const std::uint32_t i = edge_triangles_[s], j = edge_triangles_[r];
          if (std::abs(unit_normal(i).dot(unit_normal(j))) >= 1.0 - 1e-12) parent[std::max(root(i), root(j))] = std::min(root(i), root(j));
        }
    patch_.resize(n);
    std::uint32_t patches = 0;
    for (std::uint32_t k = 0; k < n; ++k) patch_[k] = root(k) == k ? patches++ : patch_[root(k)];

    // An edge inside a patch, or a vertex whose triangles and edges are all inside one, is part
    // of the flat surface: a contact there is the patch's, so its history carries over as the
    // sphere rolls from one triangle onto the next. Other edges and vertices are their own.
    const auto flat = [&](std::uint32_t first, std::uint32_t last) {
      if (last - first < 2) return false;
      for (std::uint32_t s = first; s < last; ++s)
        if (patch_[edge_triangles_[s]] != patch_[edge_triangles_[first]]) return false;
      return true;
    };
    edge_element_.resize(edge_count);
    for (std::size_t e = 0; e < edge_count; ++e)
      edge_element_[e] = flat(edge_start_[e], edge_start_[e + 1]) ? patch_[edge_triangles_[edge_start_[e]]]
                                                                   : patches + static_cast<std::uint32_t>(e);
    vertex_element_.resize(vertex_count);
    for (std::size_t v = 0; v < vertex_count; ++v)
      vertex_element_[v] = patches + static_cast<std::uint32_t>(edge_count) + static_cast<std::uint32_t>(v);
    std::vector<std::uint8_t> vertex_flat(vertex_count, 1);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t i = 0; i < 3; ++i) {
        const std::uint32_t v = corner_vertex_[3 * k + i], w = corner_vertex_[3 * k + (i + 1) % 3];
        if (edge_element_[triangle_edge_[3 * k + i]] != patch_[k]) vertex_flat[v] = vertex_flat[w] = 0;
        if (patch_[k] != patch_[vertex_triangles_[vertex_start_[v]]]) vertex_flat[v] = 0;
      }
    for (std::size_t v = 0; v < vertex_count; ++v)
      if (vertex_flat[v] != 0) vertex_element_[v] = patch_[vertex_triangles_[vertex_start_[v]]];
  }

  // The element a contact on `feature` of triangle k reports (its history's key).
  [[nodiscard]] std::uint32_t element_of(std::uint32_t k, Feature feature) const {
    switch (feature) {
      case Feature::face: return patch_[k];
      case Feature::edge_ab: return edge_element_[triangle_edge_[3 * k]];
      case Feature::edge_bc: return edge_element_[triangle_edge_[3 * k + 1]];
      case Feature::edge_ca: return edge_element_[triangle_edge_[3 * k + 2]];
      case Feature::vertex_a: return vertex_element_[corner_vertex_[3 * k]];
      case Feature::vertex_b: return vertex_element_[corner_vertex_[3 * k + 1]];
      case Feature::vertex_c: return vertex_element_[corner_vertex_[3 * k + 2]];
    }
    return patch_[k];
  }

  // Whether triangle k's closest point to c, on its `feature`, is a contact. A face point
  // always is. An edge or vertex point is only where it is also the closest point of every
  // other triangle sharing that edge or vertex, and none of them has it inside its face:
  // otherwise one of them is nearer there (the sphere is over its face, or nearer its other
  // edge), so the point is no local minimum of the distance to the surface, and that nearer
  // point is the contact.
  [[nodiscard]] bool is_contact(const Vec3& c, std::uint32_t k, Feature feature, const Vec3& point) const {
    std::uint32_t first = 0, last = 0;
    switch (feature) {
      case Feature::face: return true;
      case Feature::edge_ab:
      case Feature::edge_bc:
      case Feature::edge_ca: {
        const std::uint32_t e = triangle_edge_[3 * k + static_cast<std::size_t>(feature) - static_cast<std::size_t>(Feature::edge_ab)];
        first = edge_start_[e], last = edge_start_[e + 1];
        for (std::uint32_t s = first; s < last; ++s)
          if (!agrees(c, k, edge_triangles_[s], point)) return false;
        return true;
      }
      case Feature::vertex_a:
      case Feature::vertex_b:
      case Feature::vertex_c: {
        const std::uint32_t v = corner_vertex_[3 * k + static_cast<std::size_t>(feature)];
        first = vertex_start_[v], last = vertex_start_[v + 1];
        for (std::uint32_t s = first; s < last; ++s)
          if (!agrees(c, k, vertex_triangles_[s], point)) return false;
        return true;
      }
    }
    return true;
  }
  // Whether triangle `other`'s closest point to c is `point`, off its face (k itself agrees).
  [[nodiscard]] bool agrees(const Vec3& c, std::uint32_t k, std::uint32_t other, const Vec3& point) const {
    if (other == k) return true;
    const auto [closest, feature] = closest_point_on_triangle(c, triangles_[other]);
    return feature != Feature::face && (closest - point).squaredNorm() <= tolerance_ * tolerance_;
  }

  std::vector<Triangle> triangles_;
  Vec3 lower_, upper_;
  double cell_{};
  double tolerance_{};  // m: corners this close are one vertex, points this close one contact
  std::array<long, 3> cells_{};
  std::vector<std::vector<std::uint32_t>> bins_;
  std::vector<std::uint32_t> corner_vertex_;   // vertex of corner i of triangle k, at 3k + i
  std::vector<std::uint32_t> triangle_edge_;   // edge ab, bc, ca of triangle k, at 3k + 0, 1, 2
  std::vector<std::uint32_t> edge_start_, edge_triangles_;      // triangles sharing each edge
  std::vector<std::uint32_t> vertex_start_, vertex_triangles_;  // triangles sharing each vertex
  std::vector<std::uint32_t> patch_;           // flat patch of each triangle
  std::vector<std::uint32_t> edge_element_, vertex_element_;
};

// A surface of revolution about +z, given as segments of its profile in the (rho, z)
// half-plane: a cylinder wall, a funnel, a disc.
class Revolution final : public abi::GeometryShape {
 public:
  struct Segment {
    double rho0, z0, rho1, z1;
  };
  explicit Revolution(std::vector<Segment> profile) : profile_(std::move(profile)) {
    for (const auto& s : profile_) {
      max_rho_ = std::max({max_rho_, s.rho0, s.rho1});
      min_z_ = std::min({min_z_, s.z0, s.z1});
      max_z_ = std::max({max_z_, s.z0, s.z1});
    }
  }
  void bounds(double lower[3], double upper[3]) const noexcept override {
    lower[0] = lower[1] = -max_rho_, lower[2] = min_z_;
    upper[0] = upper[1] = max_rho_, upper[2] = max_z_;
  }
  std::size_t find_contacts(const double centre[3], double radius, double range, abi::SurfaceContact* out,
                            std::size_t capacity) const noexcept override {
    const Vec3 c(centre[0], centre[1], centre[2]);
    const double rho = std::hypot(c.x(), c.y());
    const double reach = radius + range;
    if (rho - reach > max_rho_ || c.z() + reach < min_z_ || c.z() - reach > max_z_) return 0;
    const Vec3 radial = rho > 0.0 ? Vec3(c.x() / rho, c.y() / rho, 0.0) : Vec3::UnitX();
    std::size_t count = 0;
    for (std::uint32_t k = 0; k < profile_.size(); ++k) {
      const Segment& s = profile_[k];
      const double dr = s.rho1 - s.rho0, dz = s.z1 - s.z0;
      const double length_sq = dr * dr + dz * dz;
      const double t = length_sq > 0.0 ? std::clamp(((rho - s.rho0) * dr + (c.z() - s.z0) * dz) / length_sq, 0.0, 1.0) : 0.0;
      const double q_rho = s.rho0 + t * dr, q_z = s.z0 + t * dz;
      if ((rho - q_rho) * (rho - q_rho) + (c.z() - q_z) * (c.z() - q_z) >= reach * reach) continue;
      count = add_contact(q_rho * radial + Vec3(0.0, 0.0, q_z), c, radius, k, out, capacity, count, 1e-12);
    }
    return count;
  }
  std::size_t surface_triangles(double* vertices, std::size_t capacity) const noexcept override {
    constexpr int sectors = 64;
    std::vector<Triangle> triangles;
    for (const auto& s : profile_)
      for (int k = 0; k < sectors; ++k) {
        const double a0 = 2.0 * std::numbers::pi * k / sectors, a1 = 2.0 * std::numbers::pi * (k + 1) / sectors;
        auto at = [](double rho, double z, double angle) { return Vec3(rho * std::cos(angle), rho * std::sin(angle), z); };
        triangles.push_back({at(s.rho0, s.z0, a0), at(s.rho0, s.z0, a1), at(s.rho1, s.z1, a1)});
        triangles.push_back({at(s.rho0, s.z0, a0), at(s.rho1, s.z1, a1), at(s.rho1, s.z1, a0)});
      }
    return write_triangles(triangles, vertices, capacity);
  }

 private:
  std::vector<Segment> profile_;
  double max_rho_ = 0.0, min_z_ = infinity, max_z_ = -infinity;
};

void require_positive(const char* what, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) throw Error(fmt::format("{} must be positive and finite, got {}", what, value));
}

}  // namespace

std::shared_ptr<abi::GeometryShape> make_plane() { return std::make_shared<Plane>(); }
std::shared_ptr<abi::GeometryShape> make_rectangle(double length_x, double width_y) {
  require_positive("rectangle length", length_x);
  require_positive("rectangle width", width_y);
  return std::make_shared<Rectangle>(length_x, width_y);
}
std::shared_ptr<abi::GeometryShape> make_mesh(std::vector<Triangle> triangles) { return std::make_shared<Mesh>(std::move(triangles)); }
std::shared_ptr<abi::GeometryShape> make_cylinder(double radius, double height, bool with_bottom, bool with_top) {
  require_positive("cylinder radius", radius);
  require_positive("cylinder height", height);
  std::vector<Revolution::Segment> profile{{radius, 0.0, radius, height}};
  if (with_bottom) profile.push_back({0.0, 0.0, radius, 0.0});
  if (with_top) profile.push_back({0.0, height, radius, height});
  return std::make_shared<Revolution>(std::move(profile));
}
std::shared_ptr<abi::GeometryShape> make_cone(double bottom_radius, double top_radius, double height) {
  require_positive("cone bottom radius", bottom_radius);
  require_positive("cone top radius", top_radius);
  require_positive("cone height", height);
  return std::make_shared<Revolution>(std::vector<Revolution::Segment>{{bottom_radius, 0.0, top_radius, height}});
}

std::vector<Triangle> read_stl(const std::filesystem::path& file, double scale) {
  // A folder opens as a stream on Linux and fails on the first read, in the library's words.
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw Error(fmt::format("{}: is a folder, not an STL file", file.string()));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open STL file", file.string()));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<Triangle> triangles;
  // Binary STL: 80-byte header, uint32 count, 50 bytes per triangle. Some binary files start
  // with "solid" too, so the size decides.
  if (bytes.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50ULL * count) {
      triangles.reserve(count);
      for (std::uint32_t k = 0; k < count; ++k) {
        float v[12];
        std::memcpy(v, bytes.data() + 84 + 50ULL * k, sizeof v);
        auto vertex = [&](int i) -> Vec3 { return Vec3(v[3 + 3 * i], v[4 + 3 * i], v[5 + 3 * i]) * scale; };
        triangles.push_back({vertex(0), vertex(1), vertex(2)});
      }
      if (triangles.empty()) throw Error(fmt::format("{}: binary STL file has no triangles", file.string()));
      return triangles;
    }
  }
  std::istringstream text(bytes);
  std::string word;
  std::vector<Vec3> vertices;
  text >> word;
  if (word != "solid") throw Error(fmt::format("{}: neither a binary STL (size does not match its count) nor ASCII STL (no 'solid')", file.string()));
  while (text >> word) {
    if (word == "vertex") {
      Vec3 v = Vec3::Zero();
      if (!(text >> v.x() >> v.y() >> v.z()))
        throw Error(fmt::format("{}: malformed vertex (vertex {} of the file)", file.string(), vertices.size() + 1));
      vertices.push_back(v * scale);
    }
  }
  if (vertices.empty() || vertices.size() % 3 != 0)
    throw Error(fmt::format("{}: ASCII STL has {} vertices, not a positive multiple of 3", file.string(), vertices.size()));
  for (std::size_t k = 0; k < vertices.size(); k += 3) triangles.push_back({vertices[k], vertices[k + 1], vertices[k + 2]});
  return triangles;
}

namespace detail {

namespace {

// Built-in shapes are created through the same factory interface as a plugin's; the
// shared_ptr the make_* functions return owns the shape, so a factory product is a heap
// copy of that handle.
struct BuiltinShape final : public abi::GeometryShape {
  explicit BuiltinShape(std::shared_ptr<abi::GeometryShape> owned) : shape(std::move(owned)) {}
  void bounds(double lower[3], double upper[3]) const noexcept override { shape->bounds(lower, upper); }
  std::size_t find_contacts(const double centre[3], double radius, double range, abi::SurfaceContact* out,
                            std::size_t capacity) const noexcept override {
    return shape->find_contacts(centre, radius, range, out, capacity);
  }
  std::size_t surface_triangles(double* vertices, std::size_t capacity) const noexcept override {
    return shape->surface_triangles(vertices, capacity);
  }
  std::shared_ptr<abi::GeometryShape> shape;
};

using ShapeMaker = std::shared_ptr<abi::GeometryShape> (*)(plugin::ParameterReader&);

class BuiltinShapeFactory final : public abi::GeometryFactory {
 public:
  constexpr BuiltinShapeFactory(const char* kind, const char* text, const char* accepted, ShapeMaker maker)
      : kind_(kind), text_(text), accepted_(accepted), maker_(maker) {}
  const char* name() const noexcept override { return kind_; }
  const char* description() const noexcept override { return text_; }
  abi::GeometryShape* create(const abi::ParameterList& parameters, abi::MessageBuffer message) const noexcept override {
    try {
      plugin::ParameterReader reader(parameters);
      auto shape = maker_(reader);
      reader.finish(accepted_);
      return new BuiltinShape(std::move(shape));
    } catch (const std::exception& error) {
      plugin::write_message(message, error.what());
    }
    return nullptr;
  }
  void destroy(abi::GeometryShape* shape) const noexcept override { delete static_cast<BuiltinShape*>(shape); }

 private:
  const char* kind_;
  const char* text_;
  const char* accepted_;
  ShapeMaker maker_;
};

constexpr double huge = 1e300;

const BuiltinShapeFactory plane_factory{"plane", "infinite plane z = 0 (local), one-sided, normal +z", "(none)",
                                        [](plugin::ParameterReader&) { return make_plane(); }};
const BuiltinShapeFactory rectangle_factory{
    "rectangle", "bounded rectangle in z = 0 (local), centred, two-sided", "length, width",
    [](plugin::ParameterReader& p) {
      const double length = p.number("length", 0.0, huge);
      return make_rectangle(length, p.number("width", 0.0, huge));
    }};
const BuiltinShapeFactory cylinder_factory{
    "cylinder", "cylinder wall about +z from z = 0 to height, optional bottom and top discs", "radius, height, bottom, top",
    [](plugin::ParameterReader& p) {
      const double radius = p.number("radius", 0.0, huge);
      const double height = p.number("height", 0.0, huge);
      const bool bottom = p.flag_or("bottom", false);
      return make_cylinder(radius, height, bottom, p.flag_or("top", false));
    }};
const BuiltinShapeFactory cone_factory{
    "cone", "cone frustum about +z (a funnel when bottom_radius < top_radius)", "bottom_radius, top_radius, height",
    [](plugin::ParameterReader& p) {
      const double bottom_radius = p.number("bottom_radius", 0.0, huge);
      const double top_radius = p.number("top_radius", 0.0, huge);
      return make_cone(bottom_radius, top_radius, p.number("height", 0.0, huge));
    }};
const BuiltinShapeFactory mesh_factory{"mesh", "triangle mesh from an ASCII or binary STL file", "file, scale",
                                       [](plugin::ParameterReader& p) {
                                         const double scale = p.number_or("scale", 1.0, 0.0, huge);
                                         if (!(scale > 0.0)) throw Error(fmt::format("mesh: scale must be positive, got {}", scale));
                                         const std::string file = p.text("file");
                                         std::vector<Triangle> triangles = read_stl(file, scale);
                                         try {
                                           return make_mesh(std::move(triangles));
                                         } catch (const Error& e) {
                                           throw Error(fmt::format("{}: {}", file, e.what()));
                                         }
                                       }};

}  // namespace

abi::Status register_builtin_shapes(abi::Registry& registry) {
  for (const abi::GeometryFactory* factory :
       {static_cast<const abi::GeometryFactory*>(&plane_factory), static_cast<const abi::GeometryFactory*>(&rectangle_factory),
        static_cast<const abi::GeometryFactory*>(&cylinder_factory), static_cast<const abi::GeometryFactory*>(&cone_factory),
        static_cast<const abi::GeometryFactory*>(&mesh_factory)})
    if (auto status = registry.add_geometry_kind(*factory); status != abi::Status::ok) return status;
  return abi::Status::ok;
}

}  // namespace detail

}  // namespace tilth
