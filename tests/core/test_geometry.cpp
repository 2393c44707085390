// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "tilth/error.hpp"
#include "tilth/shapes.hpp"

using tilth::Vec3;

namespace {
std::vector<tilth::abi::SurfaceContact> contacts_of(const tilth::abi::GeometryShape& shape, const Vec3& centre, double radius,
                                                    double range = 0.0) {
  std::vector<tilth::abi::SurfaceContact> out(4);
  std::size_t count = shape.find_contacts(centre.data(), radius, range, out.data(), out.size());
  if (count > out.size()) {
    out.resize(count);
    count = shape.find_contacts(centre.data(), radius, range, out.data(), out.size());
  }
  out.resize(count);
  return out;
}
Vec3 normal_of(const tilth::abi::SurfaceContact& c) { return {c.normal[0], c.normal[1], c.normal[2]}; }

// A closed unit cube of 12 triangles, outward faces, side `a`.
std::vector<tilth::Triangle> cube(double a) {
  const Vec3 v[8] = {{0, 0, 0}, {a, 0, 0}, {a, a, 0}, {0, a, 0}, {0, 0, a}, {a, 0, a}, {a, a, a}, {0, a, a}};
  const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                            {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::vector<tilth::Triangle> triangles;
  for (const auto& f : faces) triangles.push_back({v[f[0]], v[f[1]], v[f[2]]});
  return triangles;
}
}  // namespace

TEST_SUITE("geometry") {
  TEST_CASE("plane: overlap and normal, one-sided") {
    auto plane = tilth::make_plane();
    auto c = contacts_of(*plane, Vec3(0.3, -0.2, 0.0009), 0.001);
    REQUIRE(c.size() == 1);
    CHECK(c[0].overlap == doctest::Approx(1e-4));
    CHECK(normal_of(c[0]).isApprox(Vec3::UnitZ()));
    CHECK(contacts_of(*plane, Vec3(0, 0, 0.0011), 0.001).empty());
    CHECK(contacts_of(*plane, Vec3(0, 0, 0.0011), 0.001, 2e-4).size() == 1);  // within range
    CHECK(contacts_of(*plane, Vec3(0, 0, -0.002), 0.001).empty());             // behind it
  }

  TEST_CASE("rectangle: face, edge and beyond") {
    auto rectangle = tilth::make_rectangle(0.1, 0.05);
    auto face = contacts_of(*rectangle, Vec3(0.01, 0.0, -0.0005), 0.001);
    REQUIRE(face.size() == 1);
    CHECK(normal_of(face[0]).isApprox(-Vec3::UnitZ()));  // two-sided: pushed away from below
    auto edge = contacts_of(*rectangle, Vec3(0.0505, 0.0, 0.0005), 0.001);
    REQUIRE(edge.size() == 1);
    CHECK(edge[0].overlap == doctest::Approx(0.001 - std::sqrt(2.0) * 0.0005));
    CHECK(contacts_of(*rectangle, Vec3(0.052, 0.0, 0.0), 0.001).empty());
  }

  TEST_CASE("cylinder: inner wall, bottom, and the corner gives two contacts") {
    auto cylinder = tilth::make_cylinder(0.03, 0.05, true);
    auto wall = contacts_of(*cylinder, Vec3(0.0, 0.0295, 0.02), 0.001);
    REQUIRE(wall.size() == 1);
    CHECK(wall[0].overlap == doctest::Approx(5e-4));
    CHECK(normal_of(wall[0]).isApprox(-Vec3::UnitY()));
    auto corner = contacts_of(*cylinder, Vec3(0.0295 / std::sqrt(2.0), 0.0295 / std::sqrt(2.0), 0.0008), 0.001);
    CHECK(corner.size() == 2);
    // Outside the wall a sphere is pushed outwards (thin, two-sided wall).
    auto outside = contacts_of(*cylinder, Vec3(0.0305, 0.0, 0.02), 0.001);
    REQUIRE(outside.size() == 1);
    CHECK(normal_of(outside[0]).isApprox(Vec3::UnitX()));
  }

  TEST_CASE("cone: a funnel's wall normal points inwards and upwards") {
    // Funnel: outlet radius 10 mm at z = 0, 40 mm at z = h with a 30 deg half angle.
    const double half_angle = std::numbers::pi / 6.0, h = 0.03 / std::tan(half_angle);
    auto cone = tilth::make_cone(0.01, 0.04, h);
    const double z = 0.5 * h, wall_radius = 0.01 + z * std::tan(half_angle);
    const double gap = 0.0005;  // centre-to-wall distance measured normal to the wall
    const Vec3 centre(wall_radius - gap / std::cos(half_angle), 0.0, z);
    auto c = contacts_of(*cone, centre, 0.001);
    REQUIRE(c.size() == 1);
    CHECK(c[0].overlap == doctest::Approx(0.001 - gap).epsilon(1e-9));
    CHECK(normal_of(c[0]).isApprox(Vec3(-std::cos(half_angle), 0.0, std::sin(half_angle)), 1e-9));
  }

  TEST_CASE("mesh: a cube's face, edge and vertex contacts are each reported once") {
    auto mesh = tilth::make_mesh(cube(0.1));
    auto face = contacts_of(*mesh, Vec3(0.03, 0.03, 0.1009), 0.001);  // near a face diagonal
    REQUIRE(face.size() == 1);
    CHECK(face[0].overlap == doctest::Approx(1e-4));
    auto edge = contacts_of(*mesh, Vec3(0.05, 0.1005, 0.1005), 0.001);
    REQUIRE(edge.size() == 1);
    CHECK(edge[0].overlap == doctest::Approx(0.001 - std::sqrt(2.0) * 0.0005));
    auto vertex = contacts_of(*mesh, Vec3(0.1004, 0.1004, 0.1004), 0.001);
    REQUIRE(vertex.size() == 1);
    CHECK(normal_of(vertex[0]).isApprox(Vec3::Ones().normalized(), 1e-9));
  }

  TEST_CASE("mesh: a sphere on a face beside a coplanar neighbour touches the face only") {
    auto mesh = tilth::make_mesh(cube(0.1));
    // Over triangle {4, 6, 7}, 0.2 mm from the diagonal it shares with {4, 5, 6}: that
    // neighbour's closest point on the diagonal is no second contact.
    auto beside = contacts_of(*mesh, Vec3(0.03, 0.0302, 0.1009), 0.001);
    REQUIRE(beside.size() == 1);
    CHECK(beside[0].overlap == doctest::Approx(1e-4));
    CHECK(normal_of(beside[0]).isApprox(Vec3::UnitZ(), 1e-12));
    // Across the diagonal the face is the same flat patch, so the element (the key of the
    // contact's history) does not change.
    auto across = contacts_of(*mesh, Vec3(0.0302, 0.03, 0.1009), 0.001);
    REQUIRE(across.size() == 1);
    CHECK(across[0].element == beside[0].element);
    // A nearly coplanar neighbour (a fold of 1 mrad along the diagonal) is no second contact either.
    const Vec3 low(0.1, 0.0, -1e-4), a(0, 0, 0), b(0.1, 0.1, 0), c(0, 0.1, 0);
    auto folded = tilth::make_mesh({{a, b, c}, {a, low, b}});
    auto near_fold = contacts_of(*folded, Vec3(0.03, 0.0302, 0.0009), 0.001);
    REQUIRE(near_fold.size() == 1);
    CHECK(near_fold[0].overlap == doctest::Approx(1e-4));
    CHECK(normal_of(near_fold[0]).isApprox(Vec3::UnitZ(), 1e-12));
  }

  TEST_CASE("mesh: triangles of no area are dropped, non-finite vertices refused") {
    // A floor of two triangles and, at the impact point, a sliver (three collinear corners) and a
    // point triangle, as CAD exports contain: the sphere touches the floor once, as without them.
    const Vec3 a(-0.1, -0.1, 0), b(0.1, -0.1, 0), c(0.1, 0.1, 0), d(-0.1, 0.1, 0);
    std::vector<tilth::Triangle> floor{{a, b, c}, {a, c, d}};
    const auto clean = contacts_of(*tilth::make_mesh(floor), Vec3(0.0, 0.0, 0.0009), 0.001);
    floor.push_back({Vec3(-0.01, 0, 0), Vec3(0.01, 0, 0), Vec3(0.0, 0, 0)});
    floor.push_back({Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0, 0, 0)});
    const auto with_degenerate = contacts_of(*tilth::make_mesh(floor), Vec3(0.0, 0.0, 0.0009), 0.001);
    REQUIRE(clean.size() == 1);
    REQUIRE(with_degenerate.size() == 1);
    CHECK(with_degenerate[0].overlap == doctest::Approx(clean[0].overlap));
    CHECK(normal_of(with_degenerate[0]).isApprox(Vec3::UnitZ(), 1e-12));
    CHECK_THROWS_WITH_AS(tilth::make_mesh({{Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 1, 1) * 0.0}}), doctest::Contains("no triangle of non-zero area"),
                         tilth::Error);
    floor.push_back({Vec3(0, 0, 0), Vec3(std::nan(""), 0, 0), Vec3(0, 1, 0)});
    CHECK_THROWS_WITH_AS(tilth::make_mesh(floor), doctest::Contains("triangle 5 of the mesh has a non-finite vertex"), tilth::Error);
  }

  TEST_CASE("mesh: a sphere near a vertex shared by coplanar triangles touches once") {
    // A flat hexagon of six triangles around the origin; the sphere is over sector 0 (0-60 deg)
    // close to the centre, where sectors 1 and 2 have closest points on their edges and sectors
    // 3-5 at the centre vertex, none of them a contact.
    std::vector<tilth::Triangle> fan;
    auto at = [](double degrees) {
      const double angle = degrees * std::numbers::pi / 180.0;
      return Vec3(0.01 * std::cos(angle), 0.01 * std::sin(angle), 0.0);
    };
    for (int k = 0; k < 6; ++k) fan.push_back({Vec3::Zero(), at(60.0 * k), at(60.0 * (k + 1))});
    auto mesh = tilth::make_mesh(fan);
    const double angle = 50.0 * std::numbers::pi / 180.0;
    for (const double r : {0.0, 1e-5, 2e-4}) {
      CAPTURE(r);
      auto c = contacts_of(*mesh, Vec3(r * std::cos(angle), r * std::sin(angle), 0.0009), 0.001);
      REQUIRE(c.size() == 1);
      CHECK(c[0].overlap == doctest::Approx(1e-4));
      CHECK(normal_of(c[0]).isApprox(Vec3::UnitZ(), 1e-12));
    }
    // Below it too (two-sided), and off the hexagon's outer corner at 60 deg, one contact.
    auto below = contacts_of(*mesh, Vec3(1e-5, 2e-5, -0.0009), 0.001);
    REQUIRE(below.size() == 1);
    CHECK(normal_of(below[0]).isApprox(-Vec3::UnitZ(), 1e-12));
    auto corner = contacts_of(*mesh, at(60.0) * 1.05, 0.001);
    REQUIRE(corner.size() == 1);
    CHECK(corner[0].overlap == doctest::Approx(0.001 - 0.0005));
  }

  TEST_CASE("mesh: a sphere over a convex edge or corner of a cube touches it once") {
    auto mesh = tilth::make_mesh(cube(0.1));
    // Top-back edge (y = z = 0.1), along which no diagonal runs.
    auto edge = contacts_of(*mesh, Vec3(0.05, 0.1005, 0.1005), 0.001);
    REQUIRE(edge.size() == 1);
    CHECK(edge[0].overlap == doctest::Approx(0.001 - std::sqrt(2.0) * 0.0005));
    CHECK(normal_of(edge[0]).isApprox(Vec3(0, 1, 1).normalized(), 1e-9));
    // Top-front edge (y = 0, z = 0.1), the end of the top face's and the front face's diagonals.
    auto diagonal_edge = contacts_of(*mesh, Vec3(0.02, -0.0005, 0.1005), 0.001);
    REQUIRE(diagonal_edge.size() == 1);
    CHECK(normal_of(diagonal_edge[0]).isApprox(Vec3(0, -1, 1).normalized(), 1e-9));
    // Corners shared by three, four or five triangles.
    for (const Vec3& corner : {Vec3(0.1, 0.1, 0.1), Vec3(0, 0, 0.1), Vec3(0.1, 0, 0)}) {
      CAPTURE(corner.transpose());
      const Vec3 outward = (corner - Vec3::Constant(0.05)).normalized();
      auto c = contacts_of(*mesh, corner + 0.0007 * outward, 0.001);
      REQUIRE(c.size() == 1);
      CHECK(c[0].overlap == doctest::Approx(0.0003));
      CHECK(normal_of(c[0]).isApprox(outward, 1e-9));
    }
    // Over the top face near the edge, the face alone (the edge's other face is below it).
    auto near_edge = contacts_of(*mesh, Vec3(0.05, 0.0998, 0.1009), 0.001);
    REQUIRE(near_edge.size() == 1);
    CHECK(normal_of(near_edge[0]).isApprox(Vec3::UnitZ(), 1e-12));
  }

  TEST_CASE("STL files, ASCII and binary, read the same triangles") {
    const auto directory = std::filesystem::path(TILTH_TEST_BINARY_DIR) / "scratch" / "stl";
    std::filesystem::create_directories(directory);
    const auto triangles = cube(0.1);
    {
      std::ofstream ascii(directory / "cube_ascii.stl");
      ascii << "solid cube\n";
      for (const auto& t : triangles) {
        ascii << " facet normal 0 0 0\n  outer loop\n";
        for (const Vec3* v : {&t.a, &t.b, &t.c}) ascii << "   vertex " << v->x() << ' ' << v->y() << ' ' << v->z() << '\n';
        ascii << "  endloop\n endfacet\n";
      }
      ascii << "endsolid cube\n";
      std::ofstream binary(directory / "cube_binary.stl", std::ios::binary);
      std::string header(80, ' ');
      header.replace(0, 5, "solid");  // some writers do this; the size must decide
      binary.write(header.data(), 80);
      const auto count = static_cast<std::uint32_t>(triangles.size());
      binary.write(reinterpret_cast<const char*>(&count), 4);
      for (const auto& t : triangles) {
        float record[12] = {};
        for (int d = 0; d < 3; ++d) {
          record[3 + d] = static_cast<float>(t.a[d]);
          record[6 + d] = static_cast<float>(t.b[d]);
          record[9 + d] = static_cast<float>(t.c[d]);
        }
        binary.write(reinterpret_cast<const char*>(record), sizeof record);
        const std::uint16_t attribute = 0;
        binary.write(reinterpret_cast<const char*>(&attribute), 2);
      }
    }
    const auto ascii = tilth::read_stl(directory / "cube_ascii.stl", 2.0);
    const auto binary = tilth::read_stl(directory / "cube_binary.stl", 2.0);
    REQUIRE(ascii.size() == 12);
    REQUIRE(binary.size() == 12);
    for (std::size_t k = 0; k < 12; ++k) {
      CHECK(ascii[k].b.isApprox(2.0 * triangles[k].b));
      CHECK(binary[k].c.isApprox(2.0 * triangles[k].c, 1e-6));
    }
    std::ofstream(directory / "broken.stl") << "solid broken\n vertex 1 2\n";
    CHECK_THROWS_WITH_AS(tilth::read_stl(directory / "broken.stl"), doctest::Contains("broken.stl"), tilth::Error);
    CHECK_THROWS_WITH_AS(tilth::read_stl(directory / "missing.stl"), doctest::Contains("cannot open"), tilth::Error);
    CHECK_THROWS_WITH_AS(tilth::read_stl(directory), doctest::Contains("is a folder, not an STL file"), tilth::Error);
  }
}
