#include "vfit/sim/self_contact.hpp"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <Eigen/Geometry>

#include <algorithm>

namespace vfit::sim {

namespace {
using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Segment = K::Segment_3;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>>>;
using SegmentTree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_segment_primitive<K, std::vector<Segment>::const_iterator>>>;

/// Barycentric coordinates of a point q of the triangle (a, b, c) (least squares in its plane).
Eigen::Vector3d barycentric(const Eigen::Vector3d& q, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, d = q - a;
  const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2), det = d11 * d22 - d12 * d12;
  if (!(det > 0)) return {1.0, 0.0, 0.0};
  const double u = (d22 * e1.dot(d) - d12 * e2.dot(d)) / det, v = (d11 * e2.dot(d) - d12 * e1.dot(d)) / det;
  Eigen::Vector3d w(1 - u - v, u, v);
  w = w.cwiseMax(0.0);
  return w / w.sum();
}

CGAL::Bbox_3 box_around(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double r) {
  return {lo.x() - r, lo.y() - r, lo.z() - r, hi.x() + r, hi.y() + r, hi.z() + r};
}
}  // namespace

Eigen::Vector2d closest_segment_parameters(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                                           const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r);
  constexpr double eps = 1e-20;
  if (a <= eps && e <= eps) return {0, 0};
  double s, t;
  if (a <= eps) {
    s = 0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      t = 0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > eps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return {s, t};
}

std::vector<SelfContact> find_self_contacts(const RowMatrixX3d& X, const RowMatrixX3i& F, double reach,
                                            const std::vector<double>& travel, const std::vector<bool>& skip) {
  std::vector<SelfContact> out;
  if (F.rows() == 0) return out;
  auto P = [&](int v) { return K::Point_3(X(v, 0), X(v, 1), X(v, 2)); };
  auto x = [&](int v) -> Eigen::Vector3d { return X.row(v).transpose(); };
  auto moves = [&](int v) { return travel.empty() ? 0.0 : travel[v]; };
  auto skipped = [&](int v) { return !skip.empty() && skip[v]; };
  const double max_travel = travel.empty() ? 0.0 : *std::max_element(travel.begin(), travel.end());

  // Vertex–triangle.
  std::vector<Triangle> triangles;
  triangles.reserve(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) triangles.emplace_back(P(F(f, 0)), P(F(f, 1)), P(F(f, 2)));
  const TriangleTree ttree(triangles.begin(), triangles.end());
  std::vector<TriangleTree::Primitive_id> thits;
  std::vector<int> ids;
  for (int p = 0; p < static_cast<int>(X.rows()); ++p) {
    if (skipped(p)) continue;
    const double r = reach + moves(p) + max_travel;
    thits.clear();
    ttree.all_intersected_primitives(box_around(x(p), x(p), r), std::back_inserter(thits));
    ids.clear();
    for (const auto& h : thits) ids.push_back(static_cast<int>(h - triangles.cbegin()));
    std::sort(ids.begin(), ids.end());
    for (int f : ids) {
      if (F(f, 0) == p || F(f, 1) == p || F(f, 2) == p) continue;
      const Eigen::Vector3d a = x(F(f, 0)), b = x(F(f, 1)), c = x(F(f, 2));
      Eigen::Vector3d nt = (b - a).cross(c - a);
      if (!(nt.norm() > 0)) continue;
      nt.normalize();
      const K::Point_3 q = K::Construct_projected_point_3()(triangles[f], P(p));
      const Eigen::Vector3d qe(q.x(), q.y(), q.z());
      const double d = (x(p) - qe).norm();
      if (d >= r) continue;
      const Eigen::Vector3d w = barycentric(qe, a, b, c);
      SelfContact sc;
      sc.vertices = {p, F(f, 0), F(f, 1), F(f, 2)};
      sc.coefficients << 1.0, -w(0), -w(1), -w(2);
      sc.distance = d;
      sc.normal = d > 1e-9 ? Eigen::Vector3d((x(p) - qe) / d) : nt;
      out.push_back(sc);
    }
  }

  // Edge–edge.
  const RowMatrixX2i E = unique_edges(F);
  std::vector<Segment> segments;
  segments.reserve(E.rows());
  for (Eigen::Index e = 0; e < E.rows(); ++e) segments.emplace_back(P(E(e, 0)), P(E(e, 1)));
  const SegmentTree stree(segments.begin(), segments.end());
  std::vector<SegmentTree::Primitive_id> shits;
  for (int e = 0; e < static_cast<int>(E.rows()); ++e) {
    const int a0 = E(e, 0), a1 = E(e, 1);
    if (skipped(a0) && skipped(a1)) continue;
    const double r = reach + std::max(moves(a0), moves(a1)) + max_travel;
    shits.clear();
    stree.all_intersected_primitives(box_around(x(a0).cwiseMin(x(a1)), x(a0).cwiseMax(x(a1)), r), std::back_inserter(shits));
    ids.clear();
    for (const auto& h : shits) ids.push_back(static_cast<int>(h - segments.cbegin()));
    std::sort(ids.begin(), ids.end());
    for (int o : ids) {
      if (o <= e) continue;  // each pair once
      const int b0 = E(o, 0), b1 = E(o, 1);
      if (b0 == a0 || b0 == a1 || b1 == a0 || b1 == a1) continue;
      const Eigen::Vector2d st = closest_segment_parameters(x(a0), x(a1), x(b0), x(b1));
      // Only interior closest points: a closest point at an edge's end is a vertex's, which the
      // vertex–triangle pairs hold.
      if (st(0) <= 0 || st(0) >= 1 || st(1) <= 0 || st(1) >= 1) continue;
      const Eigen::Vector3d pa = x(a0) + st(0) * (x(a1) - x(a0)), pb = x(b0) + st(1) * (x(b1) - x(b0));
      const double d = (pa - pb).norm();
      if (d >= r) continue;
      Eigen::Vector3d nrm = d > 1e-9 ? Eigen::Vector3d((pa - pb) / d) : Eigen::Vector3d((x(a1) - x(a0)).cross(x(b1) - x(b0)));
      if (!(nrm.norm() > 0)) continue;
      nrm.normalize();
      SelfContact sc;
      sc.vertices = {a0, a1, b0, b1};
      sc.coefficients << 1 - st(0), st(0), -(1 - st(1)), -st(1);
      sc.distance = d;
      sc.normal = nrm;
      sc.edge_edge = true;
      out.push_back(sc);
    }
  }
  return out;
}

}  // namespace vfit::sim
