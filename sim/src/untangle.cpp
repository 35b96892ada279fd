#include "vfit/sim/untangle.hpp"

#include "vfit/core/triangle_closest_point.hpp"
#include "vfit/sim/self_intersections.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>
#include <vector>

namespace vfit::sim {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

/// A cut: mesh edge `edge` pierces face `face`.
struct Cut {
  int edge, face;
  bool operator<(const Cut& o) const { return edge != o.edge ? edge < o.edge : face < o.face; }
  bool operator==(const Cut& o) const { return edge == o.edge && face == o.face; }
};

/// The point where segment (a, b) meets the plane of triangle (c0, c1, c2) (clamped to the segment).
Eigen::Vector3d piercing(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c0, const Eigen::Vector3d& c1,
                         const Eigen::Vector3d& c2) {
  const Eigen::Vector3d nrm = (c1 - c0).cross(c2 - c0);
  const double den = nrm.dot(b - a);
  const double s = std::abs(den) > 0 ? std::clamp(nrm.dot(c0 - a) / den, 0.0, 1.0) : 0.5;
  return a + s * (b - a);
}

/// One point of an intersection contour: edge (v[0], v[1]) through triangle (v[2], v[3], v[4]).
struct Piercing {
  std::array<int, 5> v;
};

/// The triangle pairs of (X, F) that intersect, searched among the faces whose bounding boxes
/// come within `margin` of a face of `near` (all faces when `near` is empty).
std::vector<std::pair<int, int>> pairs_near(const RowMatrixX3d& X, const RowMatrixX3i& F, const std::vector<std::pair<int, int>>& near,
                                            double margin) {
  if (near.empty()) return self_intersecting_pairs(TriMesh{X, F});
  auto box = [&](int f) {
    Eigen::Vector3d lo = X.row(F(f, 0)).transpose(), hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(X.row(F(f, k)).transpose());
      hi = hi.cwiseMax(X.row(F(f, k)).transpose());
    }
    return std::pair{lo, hi};
  };
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
  for (const auto& [a, b] : near)
    for (int f : {a, b}) {
      auto [lo, hi] = box(f);
      boxes.push_back({lo.array() - margin, hi.array() + margin});
    }
  std::vector<int> subset;
  for (int f = 0; f < static_cast<int>(F.rows()); ++f) {
    const auto [lo, hi] = box(f);
    for (const auto& [blo, bhi] : boxes)
      if ((lo.array() <= bhi.array()).all() && (hi.array() >= blo.array()).all()) {
        subset.push_back(f);
        break;
      }
  }
  RowMatrixX3i G(static_cast<Eigen::Index>(subset.size()), 3);
  for (size_t i = 0; i < subset.size(); ++i) G.row(static_cast<Eigen::Index>(i)) = F.row(subset[i]);
  std::vector<std::pair<int, int>> out;
  for (const auto& [a, b] : self_intersecting_pairs(TriMesh{X, G})) out.push_back({subset[static_cast<size_t>(a)], subset[static_cast<size_t>(b)]});
  std::sort(out.begin(), out.end());
  return out;
}

/// A cut edge seen from a region: its end `inside` in the region, `outside` in another one.
struct Border {
  int inside, outside, face;
};
}  // namespace

UntangleResult untangle(RowMatrixX3d& X, const RowMatrixX3i& F, const UntangleOptions& o, const MeshCollider* body) {
  UntangleResult r;
  const int n = static_cast<int>(X.rows());
  if (F.rows() == 0 || n == 0) return r;
  const RowMatrixX3d X0 = X;
  const RowMatrixX2i E = unique_edges(F);
  const int ne = static_cast<int>(E.rows());
  std::unordered_map<long long, int> edge_of;
  edge_of.reserve(static_cast<size_t>(2 * ne));
  auto key = [n](int a, int b) { return static_cast<long long>(std::min(a, b)) * n + std::max(a, b); };
  for (int e = 0; e < ne; ++e) edge_of[key(E(e, 0), E(e, 1))] = e;
  std::vector<std::vector<std::pair<int, int>>> adjacent(static_cast<size_t>(n));  // (neighbour, edge)
  for (int e = 0; e < ne; ++e) {
    adjacent[static_cast<size_t>(E(e, 0))].push_back({E(e, 1), e});
    adjacent[static_cast<size_t>(E(e, 1))].push_back({E(e, 0), e});
  }
  auto P = [&](int v) { return K::Point_3(X(v, 0), X(v, 1), X(v, 2)); };
  auto x = [&](int v) -> Eigen::Vector3d { return X.row(v).transpose(); };
  auto triangle = [&](int f) { return K::Triangle_3(P(F(f, 0)), P(F(f, 1)), P(F(f, 2))); };
  const size_t max_region = static_cast<size_t>(std::max(1.0, o.max_region_share * n));

  // Moves into the body are not made: a vertex that would come closer than body_clearance (and
  // closer than it was), or one of whose edges would newly pass through the body, moves along
  // the body instead (its move less the part towards the nearest body point) or stays. True when
  // some vertex still moves.
  auto keep_out = [&](RowMatrixX3d& moved) {
    bool kept = false;
    if (!body) {
      for (int u = 0; u < n && !kept; ++u) kept = moved.row(u) != X.row(u);
      return kept;
    }
    auto clearance = [&](const Eigen::Vector3d& p) {
      Contact c;
      return body->query(p, o.body_clearance, c) ? c.distance : o.body_clearance;
    };
    auto refused = [&](int u, const Eigen::Vector3d& now) {
      if (clearance(now) < std::min(o.body_clearance, clearance(x(u)))) return true;
      for (const auto& [w, e] : adjacent[static_cast<size_t>(u)])
        if (body->crossed_by(now, moved.row(w).transpose()) && !body->crossed_by(x(u), x(w))) return true;
      return false;
    };
    for (int u = 0; u < n; ++u) {
      if (moved.row(u) == X.row(u)) continue;
      Eigen::Vector3d now = moved.row(u).transpose();
      if (refused(u, now)) {
        Contact c;
        const Eigen::Vector3d d = now - x(u);
        if (body->query(x(u), 0.01, c)) now = x(u) + d - std::min(0.0, d.dot(c.normal)) * c.normal;
        if (refused(u, now)) now = x(u);
      }
      moved.row(u) = now.transpose();
      kept = kept || now != x(u);
    }
    return kept;
  };

  std::vector<std::pair<int, int>> pairs = self_intersecting_pairs(TriMesh{X, F});
  double step = o.contour_step;
  r.pairs_before = static_cast<int>(pairs.size());
  std::vector<char> cut(static_cast<size_t>(ne));
  std::vector<int> comp(static_cast<size_t>(n));
  for (int round = 0; round < o.max_rounds && !pairs.empty(); ++round) {
    ++r.rounds;
    // The edges of each pair's triangles that pierce the other triangle.
    std::vector<Cut> cuts;
    std::vector<std::vector<Piercing>> contour(pairs.size());  // each pair's contour points
    for (size_t q = 0; q < pairs.size(); ++q) {
      const auto [fa, fb] = pairs[q];
      for (const auto& [f, g] : {std::pair{fa, fb}, std::pair{fb, fa}}) {
        const K::Triangle_3 t = triangle(g);
        for (int k = 0; k < 3; ++k) {
          const int a = F(f, k), b = F(f, (k + 1) % 3);
          if (!CGAL::do_intersect(K::Segment_3(P(a), P(b)), t)) continue;
          cuts.push_back({edge_of.at(key(a, b)), g});
          contour[q].push_back({{a, b, F(g, 0), F(g, 1), F(g, 2)}});
        }
      }
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    std::fill(cut.begin(), cut.end(), 0);
    for (const Cut& c : cuts) cut[static_cast<size_t>(c.edge)] = 1;
    // Regions: flood fill over the uncut edges.
    std::fill(comp.begin(), comp.end(), -1);
    std::vector<size_t> size;
    std::vector<int> stack;
    for (int s = 0; s < n; ++s) {
      if (comp[static_cast<size_t>(s)] >= 0) continue;
      const int id = static_cast<int>(size.size());
      size.push_back(0);
      stack.assign(1, s);
      comp[static_cast<size_t>(s)] = id;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        ++size.back();
        for (const auto& [w, e] : adjacent[static_cast<size_t>(v)])
          if (!cut[static_cast<size_t>(e)] && comp[static_cast<size_t>(w)] < 0) {
            comp[static_cast<size_t>(w)] = id;
            stack.push_back(w);
          }
      }
    }
    const int legal = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
    // Each small region's cut edges to other regions, with the face they pierce.
    std::vector<std::vector<Border>> borders(size.size());
    for (const Cut& c : cuts) {
      const int a = E(c.edge, 0), b = E(c.edge, 1);
      const int ca = comp[static_cast<size_t>(a)], cb = comp[static_cast<size_t>(b)];
      if (ca == cb) continue;  // a cut the region does not close off
      for (const auto& [u, w, cu] : {std::tuple{a, b, ca}, std::tuple{b, a, cb}})
        if (cu != legal && size[static_cast<size_t>(cu)] <= max_region) borders[static_cast<size_t>(cu)].push_back({u, w, c.face});
    }
    std::vector<std::vector<int>> members(size.size());
    for (int v = 0; v < n; ++v)
      if (!borders[static_cast<size_t>(comp[static_cast<size_t>(v)])].empty()) members[static_cast<size_t>(comp[static_cast<size_t>(v)])].push_back(v);
    // A closed contour closes off a region on both layers: the pushed-through cap and the patch
    // of the other layer around it. The cap is the one that stands out of its own layer: each
    // region's mean distance from the plane of its rim (the legal ends of its cut edges, the
    // plane by least squares), and the regions in decreasing order of it.
    std::vector<int> order;
    std::vector<double> relief(size.size(), 0.0);
    for (int c = 0; c < static_cast<int>(size.size()); ++c) {
      const auto& bs = borders[static_cast<size_t>(c)];
      if (bs.empty()) continue;
      order.push_back(c);
      Eigen::Vector3d mid = Eigen::Vector3d::Zero();
      for (const Border& b : bs) mid += x(b.outside);
      mid /= static_cast<double>(bs.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (const Border& b : bs) cov += (x(b.outside) - mid) * (x(b.outside) - mid).transpose();
      const Eigen::Vector3d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
      double sum = 0;
      for (int u : members[static_cast<size_t>(c)]) sum += std::abs(normal.dot(x(u) - mid));
      relief[static_cast<size_t>(c)] = sum / static_cast<double>(members[static_cast<size_t>(c)].size());
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return relief[static_cast<size_t>(a)] > relief[static_cast<size_t>(b)]; });
    std::vector<char> settled(size.size(), 0);
    RowMatrixX3d moved = X;
    bool any = false, contour_round = false;
    for (int c : order) {
      if (settled[static_cast<size_t>(c)]) continue;
      // The pierced faces (none with a corner in the region) and the legal side of each: the
      // side the cut edges' outer ends are on, by majority.
      std::vector<std::pair<int, double>> planes;  // (face, side ±1)
      for (const Border& b : borders[static_cast<size_t>(c)]) {
        bool own = false;
        for (int k = 0; k < 3; ++k) own = own || comp[static_cast<size_t>(F(b.face, k))] == c;
        if (own) continue;
        const Eigen::Vector3d a0 = x(F(b.face, 0));
        const Eigen::Vector3d nf = (x(F(b.face, 1)) - a0).cross(x(F(b.face, 2)) - a0);
        const double side = nf.dot(x(b.outside) - a0);
        auto it = std::find_if(planes.begin(), planes.end(), [&](const auto& p) { return p.first == b.face; });
        if (it == planes.end())
          planes.push_back({b.face, side});
        else
          it->second += side;
      }
      if (planes.empty()) continue;
      settled[static_cast<size_t>(c)] = 1;
      // The regions on the other side of this contour are resolved with it.
      for (const auto& [f, side] : planes)
        for (int k = 0; k < 3; ++k) settled[static_cast<size_t>(comp[static_cast<size_t>(F(f, k))])] = 1;
      for (int u : members[static_cast<size_t>(c)]) {
        const Eigen::Vector3d p = x(u);
        int best = -1;
        double best_d = 0;
        for (size_t q = 0; q < planes.size(); ++q) {
          const int f = planes[q].first;
          const double d = (closest_point_on_triangle(p, x(F(f, 0)), x(F(f, 1)), x(F(f, 2))) - p).squaredNorm();
          if (best < 0 || d < best_d) {
            best = static_cast<int>(q);
            best_d = d;
          }
        }
        const int f = planes[static_cast<size_t>(best)].first;
        const Eigen::Vector3d a0 = x(F(f, 0));
        Eigen::Vector3d nf = (x(F(f, 1)) - a0).cross(x(F(f, 2)) - a0);
        if (!(nf.norm() > 0)) continue;
        nf.normalize();
        if (planes[static_cast<size_t>(best)].second < 0) nf = -nf;
        const double deficit = o.thickness - nf.dot(p - a0);
        if (deficit <= 0) continue;
        moved.row(u) += std::min(deficit, o.max_move) * nf.transpose();
        any = true;
      }
    }
    if (!any || !keep_out(moved)) {
      // No region closed off (or none that can move): shrink the contours instead (Volino & Magnenat-Thalmann 2006,
      // "Resolving surface collisions through intersection contour minimization"): the contour
      // is the polyline through each intersecting pair's two piercing points, and its length's
      // gradient (by central differences of the piercing points in the six vertices of the
      // pair) moves the vertices the way that shortens it, the fastest by the round's step.
      RowMatrixX3d G = RowMatrixX3d::Zero(n, 3);
      for (const auto& pts : contour) {
        if (pts.size() != 2) continue;  // a degenerate (touching, coplanar) pair
        std::array<int, 10> ids{};
        for (int k = 0; k < 5; ++k) {
          ids[static_cast<size_t>(k)] = pts[0].v[static_cast<size_t>(k)];
          ids[static_cast<size_t>(5 + k)] = pts[1].v[static_cast<size_t>(k)];
        }
        auto length = [&](const RowMatrixX3d& Y) {
          auto pt = [&](const Piercing& p) {
            return piercing(Y.row(p.v[0]).transpose(), Y.row(p.v[1]).transpose(), Y.row(p.v[2]).transpose(), Y.row(p.v[3]).transpose(),
                            Y.row(p.v[4]).transpose());
          };
          return (pt(pts[0]) - pt(pts[1])).norm();
        };
        std::sort(ids.begin(), ids.end());
        const auto last = std::unique(ids.begin(), ids.end());
        constexpr double h = 1e-7;
        for (auto it = ids.begin(); it != last; ++it)
          for (int k = 0; k < 3; ++k) {
            const double keep = X(*it, k);
            X(*it, k) = keep + h;
            const double up = length(X);
            X(*it, k) = keep - h;
            const double down = length(X);
            X(*it, k) = keep;
            G(*it, k) += (up - down) / (2 * h);
          }
      }
      const double gmax = G.rowwise().norm().maxCoeff();
      if (!(gmax > 0)) break;
      moved = X - (step / gmax) * G;
      contour_round = true;
      if (!keep_out(moved)) break;
    }
    X = moved;
    const size_t had = pairs.size();
    pairs = pairs_near(X, F, pairs, o.max_move + 0.01);
    // A contour round that removed no pair doubles the next one's step (a deep tangle), up to
    // contour_step_growth × contour_step; one that did goes back to contour_step.
    if (contour_round) step = pairs.size() < had ? o.contour_step : std::min(2 * step, o.contour_step_growth * o.contour_step);
  }
  // The rounds searched near the last pairs only: the count after is a search of the whole cloth
  // (unless nothing moved, when it is the first search's).
  r.pairs_after = X == X0 ? r.pairs_before : count_self_intersections(TriMesh{X, F});
  double sum = 0;
  for (int v = 0; v < n; ++v) {
    const double d = (X.row(v) - X0.row(v)).norm();
    if (d > 0) {
      ++r.moved_vertices;
      sum += d;
      r.max_move = std::max(r.max_move, d);
    }
  }
  r.mean_move = r.moved_vertices ? sum / r.moved_vertices : 0.0;
  return r;
}

}  // namespace vfit::sim
