#include "vfit/body/section.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <unordered_map>

namespace vfit::body {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

double SectionLoop::perimeter() const {
  double len = 0;
  for (size_t i = 1; i < points.size(); ++i) len += (points[i] - points[i - 1]).norm();
  if (closed && points.size() > 2) len += (points.front() - points.back()).norm();
  return len;
}

double SectionLoop::hull_perimeter() const {
  if (points.size() < 3) return perimeter();
  std::vector<Kernel::Point_2> in, out;
  in.reserve(points.size());
  for (const auto& p : points) in.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));
  double len = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    const auto& a = out[i];
    const auto& b = out[(i + 1) % out.size()];
    len += std::sqrt(CGAL::to_double(CGAL::squared_distance(a, b)));
  }
  return len;
}

double SectionLoop::min_x() const {
  double v = 1e30;
  for (const auto& p : points) v = std::min(v, p.x());
  return v;
}
double SectionLoop::max_x() const {
  double v = -1e30;
  for (const auto& p : points) v = std::max(v, p.x());
  return v;
}
double SectionLoop::max_z() const {
  double v = -1e30;
  for (const auto& p : points) v = std::max(v, p.y());
  return v;
}

Slicer::Slicer(const TriMesh& mesh, std::vector<bool> mask) : m_mesh(mesh) {
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (mask.empty() || mask[f]) m_faces.push_back(f);
  std::vector<double> lo(mesh.num_faces()), hi(mesh.num_faces());
  for (int f : m_faces) {
    lo[f] = std::min({mesh.V(mesh.F(f, 0), 1), mesh.V(mesh.F(f, 1), 1), mesh.V(mesh.F(f, 2), 1)});
    hi[f] = std::max({mesh.V(mesh.F(f, 0), 1), mesh.V(mesh.F(f, 1), 1), mesh.V(mesh.F(f, 2), 1)});
    m_max_extent = std::max(m_max_extent, hi[f] - lo[f]);
  }
  std::sort(m_faces.begin(), m_faces.end(), [&](int a, int b) { return lo[a] < lo[b]; });
  for (int f : m_faces) {
    m_ymin.push_back(lo[f]);
    m_ymax.push_back(hi[f]);
  }
}

std::vector<SectionLoop> Slicer::slice(double y) const {
  // Crossing points are identified by the mesh edge they lie on, so that segments of adjacent
  // faces chain exactly. Vertices exactly on the plane are nudged up by a tiny offset.
  const auto& V = m_mesh.V;
  const auto& F = m_mesh.F;
  auto height = [&](int v) {
    const double h = V(v, 1) - y;
    return h == 0.0 ? 1e-12 : h;
  };
  using Key = long long;
  auto key = [](int a, int b) { return (Key(std::min(a, b)) << 32) | Key(std::max(a, b)); };
  std::unordered_map<Key, std::vector<Key>> next;
  std::unordered_map<Key, Eigen::Vector2d> point;
  const auto begin = std::lower_bound(m_ymin.begin(), m_ymin.end(), y - m_max_extent) - m_ymin.begin();
  for (size_t i = begin; i < m_faces.size() && m_ymin[i] <= y; ++i) {
    if (m_ymax[i] < y) continue;
    const int f = m_faces[i];
    Key ends[2];
    int n = 0;
    for (int k = 0; k < 3 && n < 2; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      const double ha = height(a), hb = height(b);
      if ((ha < 0) == (hb < 0)) continue;
      const Key kk = key(a, b);
      if (!point.count(kk)) {
        const double t = ha / (ha - hb);
        point[kk] = Eigen::Vector2d(V(a, 0) + t * (V(b, 0) - V(a, 0)), V(a, 2) + t * (V(b, 2) - V(a, 2)));
      }
      ends[n++] = kk;
    }
    if (n == 2) {
      next[ends[0]].push_back(ends[1]);
      next[ends[1]].push_back(ends[0]);
    }
  }
  std::vector<SectionLoop> loops;
  std::unordered_map<Key, bool> used;
  // Chain open polylines first (start at ends of degree 1), then closed loops.
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& [start, nbrs] : next) {
      if (used[start] || (pass == 0 && nbrs.size() != 1)) continue;
      SectionLoop loop;
      Key prev = -1, cur = start;
      while (true) {
        used[cur] = true;
        loop.points.push_back(point[cur]);
        Key nxt = -1;
        for (Key c : next[cur])
          if (c != prev && !used[c]) {
            nxt = c;
            break;
          }
        if (nxt < 0) {
          for (Key c : next[cur])
            if (c == start && c != prev && loop.points.size() > 2) loop.closed = true;
          break;
        }
        prev = cur;
        cur = nxt;
      }
      loops.push_back(std::move(loop));
    }
  return loops;
}

SectionLoop Slicer::central_loop(double y) const {
  SectionLoop best;
  double best_extent = -1;
  for (auto& l : slice(y)) {
    if (l.points.size() < 3 || l.min_x() > 0 || l.max_x() < 0) continue;
    const double extent = l.max_x() - l.min_x();
    if (extent > best_extent) {
      best_extent = extent;
      best = std::move(l);
    }
  }
  return best;
}

}  // namespace vfit::body
