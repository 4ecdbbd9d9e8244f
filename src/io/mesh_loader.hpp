// Mesh files (OBJ with materials, or anything assimp reads) to plain triangle meshes.
// assimp lives here and nowhere else.
#pragma once

#include <filesystem>
#include <stdexcept>

#include "covsim/core/mesh.hpp"

namespace covsim {

class AssetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads every mesh of the file into one triangulated, indexed mesh with smooth normals and
/// per-vertex material colours. Throws AssetError naming the file and the reason for a
/// missing, unreadable or corrupt file, or one with no triangles.
TriangleMesh load_mesh(const std::filesystem::path& file);

/// Throws AssetError naming `file` unless the mesh encloses a volume a rigid body can have:
/// extent in every direction (not flat, not a line or a point).
void require_solid(const TriangleMesh& mesh, const std::filesystem::path& file);

}  // namespace covsim
