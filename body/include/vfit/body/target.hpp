#pragma once
/// \file target.hpp
/// A MakeHuman morph target: a sparse field of vertex offsets on the hm08 base mesh.
///
/// File format (`.target`, UTF-8 text): `#` comment lines, then lines `index dx dy dz` with a
/// 0-based base-mesh vertex index and an offset in decimetres (the base mesh's unit).
#include <Eigen/Core>

#include <filesystem>
#include <vector>

namespace vfit::body {

struct Target {
  std::vector<int> index;  ///< base-mesh vertex indices, length #T
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> offset;  ///< #T×3 offsets, decimetres
};

/// Reads a `.target` file. Throws InputError naming the file and line for a malformed line, a
/// negative index or an index ≥ `num_vertices`, or a non-finite offset.
Target read_target(const std::filesystem::path& file, int num_vertices);

}  // namespace vfit::body
