#pragma once
/// \file block_sparsity.hpp
/// A fixed 3×3-block sparsity pattern for per-vertex systems (lower triangle, column-major),
/// built once, with direct value slots per block so that assembly never searches.
#include <Eigen/Core>
#include <Eigen/Sparse>

#include <utility>
#include <vector>

namespace vfit::sim {

class BlockSparsity {
public:
  /// `pairs` are vertex pairs (i, j) that interact; diagonal blocks are always present.
  BlockSparsity(int num_vertices, const std::vector<std::pair<int, int>>& pairs);
  /// The block id of (i, j) (either order); -1 if absent.
  int block(int i, int j) const;
  /// A zero matrix with the full pattern (3n × 3n, lower triangle stored).
  const Eigen::SparseMatrix<double>& pattern() const { return m_pattern; }
  /// Adds H (3×3, the block at row-vertex i, column-vertex j of the full symmetric matrix) into
  /// `values` (the value array of a matrix with this pattern). For i ≠ j, H is the (i, j) block
  /// with i the larger index stored; pass blocks through add().
  void add(std::vector<double>& values, int blk, const Eigen::Matrix3d& H) const;
  int num_vertices() const { return m_n; }
  /// The full 3×3 block stored in `slot` (diagonal blocks symmetrised from the lower part).
  Eigen::Matrix3d get(const std::vector<double>& values, int blk) const;
  /// Overwrites the block (the lower part for diagonal blocks).
  void set(std::vector<double>& values, int blk, const Eigen::Matrix3d& H) const;
  /// (row vertex, column vertex) of a block, row ≥ column.
  std::pair<int, int> vertices(int blk) const { return {m_slots[blk].row_vertex, m_slots[blk].col_vertex}; }
  /// Every block that involves vertex v.
  const std::vector<int>& blocks_of(int v) const { return m_vertex_blocks[v]; }

private:
  struct Slot {
    int row_vertex, col_vertex;  // row_vertex ≥ col_vertex
    int start[3];                // value index of the first stored row in each of the 3 columns
  };
  int m_n;
  Eigen::SparseMatrix<double> m_pattern;
  std::vector<Slot> m_slots;
  std::vector<std::vector<std::pair<int, int>>> m_lookup;  // per column vertex: (row vertex, slot)
  std::vector<std::vector<int>> m_vertex_blocks;
};

}  // namespace vfit::sim
