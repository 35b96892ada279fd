#pragma once
/// \file base_mesh.hpp
/// The MakeHuman hm08 base mesh (`data/makehuman/3dobjs/base.obj`, CC0).
///
/// Read with tinyobjloader rather than assimp because the morph targets address vertices by their
/// index in the file, and assimp rebuilds vertices from face corners (losing that order).
/// Units: decimetres, +Y up, +Z forward, +X the character's left, A-pose.
#include "vfit/core/mesh.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace vfit::body {

/// Number of skin vertices (indices 0..13379, group `body`).
inline constexpr int kSkinVertices = 13380;

struct BaseMesh {
  RowMatrixX3d V;  ///< all 19,158 base vertices, decimetres
  Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor> skin_quads;  ///< the `body` group, #Q×4
  std::map<std::string, std::vector<int>> joint_vertices;  ///< `joint-*` group → vertex indices
};

/// Reads base.obj; throws InputError if the file is malformed or its skin is not the hm08 skin.
BaseMesh read_base_mesh(const std::filesystem::path& file);

}  // namespace vfit::body
