// A triangle mesh as plain data (metres, z up), for collision shapes and rendering.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace covsim {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> normals;  ///< one per vertex, may be empty
  std::vector<std::uint32_t> indices;    ///< three per triangle
  std::vector<Eigen::Vector3f> colours;  ///< one per vertex (material diffuse), may be empty

  std::size_t triangles() const { return indices.size() / 3; }
};

}  // namespace covsim
