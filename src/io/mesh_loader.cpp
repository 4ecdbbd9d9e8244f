// Mesh files to TriangleMesh through assimp: read, check, post-process, merge with colours.
#include "covsim/io/mesh_loader.hpp"

#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <string>
#include <system_error>

namespace covsim {
namespace {

constexpr float kDefaultGrey = 0.7F;

// Faces meeting at more than this angle keep their own normals (a crisp edge between a
// cylinder's side and its caps); smaller angles (between a 24- or 32-gon's sides) are
// smoothed.
constexpr float kMaxSmoothingAngleDeg = 60.0F;

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& reason) {
  throw AssetError(file.string() + ": " + reason);
}

void check_readable(const std::filesystem::path& file) {
  std::error_code ec;
  const auto st = std::filesystem::status(file, ec);
  if (st.type() == std::filesystem::file_type::not_found) fail(file, "no such file");
  if (ec) fail(file, "cannot be accessed (" + ec.message() + ")");
  if (st.type() != std::filesystem::file_type::regular) fail(file, "not a regular file");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "not readable");
}

Eigen::Vector3f diffuse_colour(const aiScene& scene, unsigned material_index) {
  if (material_index >= scene.mNumMaterials || scene.mMaterials[material_index] == nullptr) {
    return Eigen::Vector3f::Constant(kDefaultGrey);
  }
  const aiMaterial& material = *scene.mMaterials[material_index];
  // Importers hand faces without a material assimp's own default (diffuse 0.6): use ours.
  aiString name;
  if (material.Get(AI_MATKEY_NAME, name) == aiReturn_SUCCESS &&
      std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME) {
    return Eigen::Vector3f::Constant(kDefaultGrey);
  }
  aiColor3D c(kDefaultGrey, kDefaultGrey, kDefaultGrey);
  if (material.Get(AI_MATKEY_COLOR_DIFFUSE, c) != aiReturn_SUCCESS) {
    return Eigen::Vector3f::Constant(kDefaultGrey);
  }
  const Eigen::Vector3f colour(c.r, c.g, c.b);
  if (!colour.allFinite()) return Eigen::Vector3f::Constant(kDefaultGrey);
  return colour.cwiseMax(0.0F).cwiseMin(1.0F);
}

std::string error_string(const Assimp::Importer& importer) {
  const std::string why = importer.GetErrorString();
  return why.empty() ? std::string("unknown error") : why;
}

// Whether any mesh has a face of three or more corners.
bool has_polygons(const aiScene& scene) {
  if (scene.mMeshes == nullptr) return false;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    if (mesh == nullptr || mesh->mFaces == nullptr) continue;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      if (mesh->mFaces[f].mNumIndices >= 3U) return true;
    }
  }
  return false;
}

}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& file) {
  check_readable(file);

  Assimp::Importer importer;
  importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, kMaxSmoothingAngleDeg);
  // Read first without post-processing so that a file with nothing to triangulate gets its
  // own message (the post-processing steps reject an empty scene with a vaguer one).
  const aiScene* scene = importer.ReadFile(file.string(), 0U);
  if (scene == nullptr) fail(file, "assimp cannot read it: " + error_string(importer));
  if (!has_polygons(*scene)) fail(file, "the mesh has no triangles");
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                                       aiProcess_JoinIdenticalVertices |
                                       aiProcess_PreTransformVertices);
  if (scene == nullptr) fail(file, "assimp cannot process it: " + error_string(importer));

  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    if (in == nullptr || in->mVertices == nullptr || in->mNumVertices == 0U) continue;
    const std::size_t base = mesh.vertices.size();
    if (base + in->mNumVertices > std::numeric_limits<std::uint32_t>::max()) {
      fail(file, "too many vertices for 32-bit indices");
    }
    const Eigen::Vector3f colour = diffuse_colour(*scene, in->mMaterialIndex);
    std::size_t triangles = 0;
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices != 3U) continue;  // points and lines left by triangulation
      for (unsigned k = 0; k < 3U; ++k) {
        if (face.mIndices[k] >= in->mNumVertices) fail(file, "a face index is out of range");
        mesh.indices.push_back(static_cast<std::uint32_t>(base + face.mIndices[k]));
      }
      ++triangles;
    }
    if (triangles == 0) continue;  // keep no vertices that no triangle uses
    for (unsigned v = 0; v < in->mNumVertices; ++v) {
      const aiVector3D& p = in->mVertices[v];
      const Eigen::Vector3f position(p.x, p.y, p.z);
      if (!position.allFinite()) fail(file, "a vertex coordinate is not finite");
      mesh.vertices.push_back(position);
      Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
      if (in->mNormals != nullptr) {
        const aiVector3D& n = in->mNormals[v];
        const Eigen::Vector3f raw(n.x, n.y, n.z);
        const float length = raw.norm();
        // Degenerate faces give zero or NaN normals: fall back to +z.
        if (std::isfinite(length) && length > 1e-12F) normal = raw / length;
      }
      mesh.normals.push_back(normal);
      mesh.colours.push_back(colour);
    }
  }
  if (mesh.indices.empty()) fail(file, "the mesh has no triangles");
  return mesh;
}

void require_solid(const TriangleMesh& mesh, const std::filesystem::path& file) {
  if (mesh.vertices.size() < 4)
    fail(file, "the mesh has fewer than 4 vertices: it encloses no volume");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& v : mesh.vertices) mean += v.cast<double>();
  mean /= static_cast<double>(mesh.vertices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& v : mesh.vertices) {
    const Eigen::Vector3d d = v.cast<double>() - mean;
    cov += d * d.transpose();
  }
  // The spread along the thinnest direction, relative to the widest: zero for a flat mesh
  // (in any orientation), a line or a point.
  const Eigen::Vector3d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();
  if (!(spread(2) > 0.0) || !(spread(0) > 1e-10 * spread(2))) {
    fail(file, "the mesh is flat (all its vertices lie in one plane): a robot body needs a volume");
  }
  double rmax = 0.0;
  double zmin = std::numeric_limits<double>::infinity();
  double zmax = -zmin;
  for (const Eigen::Vector3f& v : mesh.vertices) {
    rmax = std::max(rmax, std::hypot(static_cast<double>(v.x()), static_cast<double>(v.y())));
    zmin = std::min(zmin, static_cast<double>(v.z()));
    zmax = std::max(zmax, static_cast<double>(v.z()));
  }
  if (!(rmax > 1e-6 * (zmax - zmin)) || !(zmax - zmin > 1e-6 * rmax)) {
    fail(file, "the mesh has no planar extent or no height about its origin (z is up)");
  }
}

}  // namespace covsim
