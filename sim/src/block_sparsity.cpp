#include "vfit/sim/block_sparsity.hpp"

#include <algorithm>

namespace vfit::sim {

BlockSparsity::BlockSparsity(int n, const std::vector<std::pair<int, int>>& pairs) : m_n(n), m_lookup(n), m_vertex_blocks(n) {
  std::vector<std::vector<int>> rows(n);  // per column vertex: row vertices ≥ it
  for (int i = 0; i < n; ++i) rows[i].push_back(i);
  for (auto [a, b] : pairs) {
    if (a == b) continue;
    rows[std::min(a, b)].push_back(std::max(a, b));
  }
  std::vector<Eigen::Triplet<double>> trip;
  for (int j = 0; j < n; ++j) {
    auto& r = rows[j];
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    for (int i : r)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          if (3 * i + a >= 3 * j + b) trip.emplace_back(3 * i + a, 3 * j + b, 0.0);
  }
  m_pattern.resize(3 * n, 3 * n);
  m_pattern.setFromTriplets(trip.begin(), trip.end());
  m_pattern.makeCompressed();
  const int* outer = m_pattern.outerIndexPtr();
  const int* inner = m_pattern.innerIndexPtr();
  for (int j = 0; j < n; ++j)
    for (int i : rows[j]) {
      Slot s{i, j, {0, 0, 0}};
      for (int b = 0; b < 3; ++b) {
        const int col = 3 * j + b, first_row = i == j ? 3 * i + b : 3 * i;
        const int* lo = inner + outer[col];
        const int* hi = inner + outer[col + 1];
        s.start[b] = static_cast<int>(std::lower_bound(lo, hi, first_row) - inner);
      }
      m_lookup[j].emplace_back(i, static_cast<int>(m_slots.size()));
      m_vertex_blocks[j].push_back(static_cast<int>(m_slots.size()));
      if (i != j) m_vertex_blocks[i].push_back(static_cast<int>(m_slots.size()));
      m_slots.push_back(s);
    }
}

int BlockSparsity::block(int i, int j) const {
  const int c = std::min(i, j), r = std::max(i, j);
  for (const auto& [row, slot] : m_lookup[c])
    if (row == r) return slot;
  return -1;
}

void BlockSparsity::add(std::vector<double>& values, int blk, const Eigen::Matrix3d& H) const {
  const Slot& s = m_slots[blk];
  if (s.row_vertex == s.col_vertex) {
    for (int b = 0; b < 3; ++b)
      for (int a = b; a < 3; ++a) values[s.start[b] + (a - b)] += H(a, b);
  } else {
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) values[s.start[b] + a] += H(a, b);
  }
}

Eigen::Matrix3d BlockSparsity::get(const std::vector<double>& values, int blk) const {
  const Slot& s = m_slots[blk];
  Eigen::Matrix3d H;
  if (s.row_vertex == s.col_vertex) {
    for (int b = 0; b < 3; ++b)
      for (int a = b; a < 3; ++a) H(a, b) = H(b, a) = values[s.start[b] + (a - b)];
  } else {
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) H(a, b) = values[s.start[b] + a];
  }
  return H;
}

void BlockSparsity::set(std::vector<double>& values, int blk, const Eigen::Matrix3d& H) const {
  const Slot& s = m_slots[blk];
  if (s.row_vertex == s.col_vertex) {
    for (int b = 0; b < 3; ++b)
      for (int a = b; a < 3; ++a) values[s.start[b] + (a - b)] = H(a, b);
  } else {
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) values[s.start[b] + a] = H(a, b);
  }
}

}  // namespace vfit::sim
