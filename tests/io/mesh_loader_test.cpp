// load_mesh: the shipped robot and obstacle meshes, and clear errors for bad files.
#include "covsim/io/mesh_loader.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace covsim {
namespace {

namespace fs = std::filesystem;

fs::path asset(const std::string& name) { return fs::path(COVSIM_ASSET_DIR) / name; }
fs::path bad(const std::string& name) { return fs::path(COVSIM_TEST_DIR) / "io" / "assets" / name; }

// Loads each shipped asset once for the whole suite.
const TriangleMesh& robot() {
  static const TriangleMesh mesh = load_mesh(asset("robot.obj"));
  return mesh;
}
const TriangleMesh& cylinder() {
  static const TriangleMesh mesh = load_mesh(asset("cylinder.obj"));
  return mesh;
}

float planar_radius(const TriangleMesh& mesh) {
  float r = 0.0F;
  for (const auto& v : mesh.vertices) r = std::max(r, v.head<2>().norm());
  return r;
}

float min_coord(const TriangleMesh& mesh, int axis) {
  float m = INFINITY;
  for (const auto& v : mesh.vertices) m = std::min(m, v[axis]);
  return m;
}

float max_coord(const TriangleMesh& mesh, int axis) {
  float m = -INFINITY;
  for (const auto& v : mesh.vertices) m = std::max(m, v[axis]);
  return m;
}

// Signed volume by the divergence theorem: positive when every face is wound
// counter-clockwise seen from outside.
double signed_volume(const TriangleMesh& mesh) {
  double total = 0.0;
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    const Eigen::Vector3d a = mesh.vertices[mesh.indices[t]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[mesh.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[mesh.indices[t + 2]].cast<double>();
    total += a.dot(b.cross(c));
  }
  return total / 6.0;
}

void expect_well_formed(const TriangleMesh& mesh) {
  ASSERT_FALSE(mesh.vertices.empty());
  ASSERT_FALSE(mesh.indices.empty());
  EXPECT_EQ(mesh.indices.size() % 3, 0U);
  for (const auto i : mesh.indices) ASSERT_LT(i, mesh.vertices.size());
  ASSERT_EQ(mesh.normals.size(), mesh.vertices.size());
  ASSERT_EQ(mesh.colours.size(), mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    EXPECT_TRUE(mesh.vertices[v].allFinite()) << "vertex " << v;
    EXPECT_NEAR(mesh.normals[v].norm(), 1.0F, 1e-4F) << "normal " << v;
    EXPECT_TRUE((mesh.colours[v].array() >= 0.0F).all() && (mesh.colours[v].array() <= 1.0F).all())
        << "colour " << v;
  }
}

// The message of the AssetError that loading `file` throws; fails the test if none.
std::string load_error(const fs::path& file) {
  try {
    load_mesh(file);
  } catch (const AssetError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no AssetError for " << file;
  return {};
}

TEST(MeshLoader, RobotIsAWellFormedMesh) {
  expect_well_formed(robot());
  EXPECT_GT(robot().triangles(), 50U);
}

TEST(MeshLoader, RobotHasItsFootprintAndHeight) {
  EXPECT_NEAR(planar_radius(robot()), 0.4F, 1e-4F);
  EXPECT_GE(min_coord(robot(), 2), 0.0F);
  EXPECT_NEAR(min_coord(robot(), 2), 0.0F, 1e-4F);  // the wheels touch the ground
  EXPECT_LE(max_coord(robot(), 2), 0.5F);
  EXPECT_GT(max_coord(robot(), 2), 0.3F);  // the camera stands on the chassis
  EXPECT_GT(signed_volume(robot()), 0.0);
}

TEST(MeshLoader, RobotCameraIsBlackAndAtTheFront) {
  const auto& mesh = robot();
  bool black_at_front = false;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if ((mesh.colours[v].array() < 0.1F).all()) {
      EXPECT_GT(mesh.vertices[v].x(), 0.0F) << "black vertex behind the centre";
      black_at_front = black_at_front || mesh.vertices[v].x() > 0.3F;
    }
  }
  EXPECT_TRUE(black_at_front);
}

TEST(MeshLoader, RobotCarriesItsMaterialColours) {
  const auto& mesh = robot();
  const auto has = [&](const Eigen::Vector3f& c) {
    return std::any_of(mesh.colours.begin(), mesh.colours.end(),
                       [&](const Eigen::Vector3f& x) { return (x - c).norm() < 1e-4F; });
  };
  EXPECT_TRUE(has(Eigen::Vector3f::Constant(0.8F)));   // chassis
  EXPECT_TRUE(has(Eigen::Vector3f::Constant(0.2F)));   // wheel
  EXPECT_TRUE(has(Eigen::Vector3f::Constant(0.05F)));  // camera
}

TEST(MeshLoader, CylinderIsAUnitCylinder) {
  const auto& mesh = cylinder();
  expect_well_formed(mesh);
  EXPECT_NEAR(planar_radius(mesh), 1.0F, 1e-5F);
  EXPECT_NEAR(min_coord(mesh, 2), 0.0F, 1e-6F);
  EXPECT_NEAR(max_coord(mesh, 2), 1.0F, 1e-6F);
  // A 32-gon prism of circumradius 1 and height 1, wound outward.
  const double pi = std::acos(-1.0);
  EXPECT_NEAR(signed_volume(mesh), 16.0 * std::sin(2.0 * pi / 32.0), 1e-4);
  for (const auto& c : mesh.colours) {
    EXPECT_NEAR((c - Eigen::Vector3f(0.55F, 0.47F, 0.38F)).norm(), 0.0F, 1e-4F);
  }
}

TEST(MeshLoader, CylinderNormalsAreSmoothOnTheSideAndFlatOnTheCaps) {
  const auto& mesh = cylinder();
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3f& p = mesh.vertices[v];
    const Eigen::Vector3f& n = mesh.normals[v];
    const bool cap = std::abs(std::abs(n.z()) - 1.0F) < 1e-4F;
    if (cap) {
      EXPECT_NEAR(p.z(), n.z() > 0.0F ? 1.0F : 0.0F, 1e-6F) << "vertex " << v;
    } else {
      const Eigen::Vector3f radial(p.x(), p.y(), 0.0F);
      EXPECT_GT(n.dot(radial.normalized()), 0.999F) << "vertex " << v;
    }
  }
}

TEST(MeshLoader, TriangleWithoutMaterialsGetsGreyAndItsFaceNormal) {
  const TriangleMesh mesh = load_mesh(bad("triangle.obj"));
  expect_well_formed(mesh);
  ASSERT_EQ(mesh.triangles(), 1U);
  ASSERT_EQ(mesh.vertices.size(), 3U);
  for (std::size_t v = 0; v < 3; ++v) {
    EXPECT_NEAR((mesh.normals[v] - Eigen::Vector3f::UnitZ()).norm(), 0.0F, 1e-6F);
    EXPECT_NEAR((mesh.colours[v] - Eigen::Vector3f::Constant(0.7F)).norm(), 0.0F, 1e-6F);
  }
}

TEST(MeshLoader, QuadIsTriangulatedAndSharesVertices) {
  const TriangleMesh mesh = load_mesh(bad("quad.obj"));
  expect_well_formed(mesh);
  EXPECT_EQ(mesh.triangles(), 2U);
  EXPECT_EQ(mesh.vertices.size(), 4U);
}

TEST(MeshLoader, MissingFileIsAnError) {
  const fs::path file = bad("no_such_mesh.obj");
  const std::string what = load_error(file);
  EXPECT_NE(what.find(file.string()), std::string::npos) << what;
  EXPECT_NE(what.find("no such file"), std::string::npos) << what;
}

TEST(MeshLoader, DirectoryIsAnError) {
  const fs::path dir = bad("");
  const std::string what = load_error(dir);
  EXPECT_NE(what.find(dir.string()), std::string::npos) << what;
  EXPECT_NE(what.find("not a regular file"), std::string::npos) << what;
}

TEST(MeshLoader, CorruptFileIsAnError) {
  const fs::path file = bad("corrupt.obj");
  const std::string what = load_error(file);
  EXPECT_NE(what.find(file.string()), std::string::npos) << what;
  EXPECT_TRUE(what.find("assimp") != std::string::npos ||
              what.find("no triangles") != std::string::npos)
      << what;
}

TEST(MeshLoader, FileWithoutFacesIsAnError) {
  for (const char* name : {"empty.obj", "lines.obj"}) {
    const fs::path file = bad(name);
    const std::string what = load_error(file);
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("the mesh has no triangles"), std::string::npos) << what;
  }
}

TEST(MeshLoader, NonFiniteCoordinateIsAnError) {
  const fs::path file = bad("nonfinite.obj");
  const std::string what = load_error(file);
  EXPECT_NE(what.find(file.string()), std::string::npos) << what;
  EXPECT_NE(what.find("not finite"), std::string::npos) << what;
}

TEST(MeshLoader, UnreadableFileIsAnError) {
  const fs::path file = fs::temp_directory_path() / "covsim_mesh_loader_unreadable.obj";
  fs::copy_file(bad("triangle.obj"), file, fs::copy_options::overwrite_existing);
  fs::permissions(file, fs::perms::none);
  const bool readable = static_cast<bool>(std::ifstream(file));
  if (readable) {
    fs::remove(file);
    GTEST_SKIP() << "permissions do not stop this user (root?)";
  }
  const std::string what = load_error(file);
  fs::remove(file);
  EXPECT_NE(what.find(file.string()), std::string::npos) << what;
  EXPECT_NE(what.find("not readable"), std::string::npos) << what;
}

}  // namespace
}  // namespace covsim
