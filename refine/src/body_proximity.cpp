#include "vfit/refine/body_proximity.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/triangle_closest_point.hpp"

#include <Eigen/Geometry>
#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vfit::refine {

namespace {

/// nanoflann adaptor over the rows of a #V×3 matrix.
struct RowCloud {
  const RowMatrixX3d& V;
  size_t kdtree_get_point_count() const { return static_cast<size_t>(V.rows()); }
  double kdtree_get_pt(size_t i, size_t d) const { return V(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d)); }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, RowCloud>, RowCloud, 3>;
}  // namespace

/// Holds the surface it was built on, so that copies and moves of a BodyProximity may share it.
struct BodyProximity::SeedTree {
  std::shared_ptr<const BodySurface> surface;
  RowCloud cloud;
  KdTree tree;
  explicit SeedTree(std::shared_ptr<const BodySurface> s)
      : surface(std::move(s)), cloud{surface->V}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
};

BodyProximity::BodyProximity(const RowMatrixX3i& F) : m_faces(F) {
  const int nv = F.size() ? F.maxCoeff() + 1 : 0;
  m_vertex_neighbours.resize(nv);
  m_vertex_faces.resize(nv);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      m_vertex_faces[a].push_back(f);
      m_vertex_neighbours[a].push_back(b);
      m_vertex_neighbours[b].push_back(a);
    }
  for (auto& n : m_vertex_neighbours) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  // The walk's rings as flat arrays: the 1-ring, then the vertices two edges away (each once,
  // neither the vertex nor its 1-ring), so that a walk reads two contiguous runs per vertex.
  m_ring_start.assign(static_cast<size_t>(nv) + 1, 0);
  m_ring_mid.assign(static_cast<size_t>(nv), 0);
  std::vector<int> two;
  for (int v = 0; v < nv; ++v) {
    const auto& one = m_vertex_neighbours[v];
    two.clear();
    for (int u : one)
      for (int w : m_vertex_neighbours[u])
        if (w != v && !std::binary_search(one.begin(), one.end(), w)) two.push_back(w);
    std::sort(two.begin(), two.end());
    two.erase(std::unique(two.begin(), two.end()), two.end());
    m_ring.insert(m_ring.end(), one.begin(), one.end());
    m_ring_mid[v] = static_cast<int>(m_ring.size());
    m_ring.insert(m_ring.end(), two.begin(), two.end());
    m_ring_start[v + 1] = static_cast<int>(m_ring.size());
  }
}

std::shared_ptr<const BodySurface> BodyProximity::surface(const RowMatrixX3d& B) const {
  if (B.rows() != static_cast<Eigen::Index>(m_vertex_faces.size()))
    throw InputError("body proximity: the body has " + std::to_string(B.rows()) + " vertices, the topology " +
                     std::to_string(m_vertex_faces.size()));
  auto s = std::make_shared<BodySurface>();
  s->V = B;
  s->N = vertex_normals(B, m_faces);
  // How far the triangles around each vertex rise above or sink below its tangent plane: the
  // largest |(u − v)·n_v| over the corners u of v's faces, gathered face by face (each face's
  // corners read once; the vertex's own corner adds 0).
  s->radius = Eigen::VectorXd::Zero(B.rows());
  const double* P = B.data();
  const double* Nv = s->N.data();
  double* R = s->radius.data();
  for (Eigen::Index f = 0; f < m_faces.rows(); ++f) {
    const int c[3] = {m_faces(f, 0), m_faces(f, 1), m_faces(f, 2)};
    for (int k = 0; k < 3; ++k) {
      const double* pv = P + 3 * c[k];
      const double* nv = Nv + 3 * c[k];
      for (int o = 1; o < 3; ++o) {
        const double* pu = P + 3 * c[(k + o) % 3];
        const double h = std::abs((pu[0] - pv[0]) * nv[0] + (pu[1] - pv[1]) * nv[1] + (pu[2] - pv[2]) * nv[2]);
        if (h > R[c[k]]) R[c[k]] = h;
      }
    }
  }
  return s;
}

void BodyProximity::set_body(std::shared_ptr<const BodySurface> s) {
  const auto nv = static_cast<Eigen::Index>(m_vertex_faces.size());
  if (!s || s->V.rows() != nv || s->N.rows() != nv || s->radius.size() != nv)
    throw InputError("body proximity: the body has " + std::to_string(s ? s->V.rows() : 0) + " vertices, the topology " +
                     std::to_string(nv));
  m_surface = std::move(s);
  m_tree.reset();
}

void BodyProximity::set_hints(std::vector<int> hints) {
  const int nv = static_cast<int>(m_vertex_faces.size());
  for (int h : hints)
    if (h < 0 || h >= nv) throw Error("body proximity: hint " + std::to_string(h) + " is not a body vertex");
  m_hint = std::move(hints);
}

Proximity BodyProximity::query(const RowMatrixX3d& Y, double reach) {
  const int n = static_cast<int>(Y.rows());
  Proximity out;
  out.distance = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  out.point.resize(n, 3);
  out.normal.resize(n, 3);
  out.bound = Eigen::VectorXd::Zero(n);
  std::vector<int> rows(n);
  for (int i = 0; i < n; ++i) rows[i] = i;
  update(Y, reach, rows, out);
  return out;
}

void BodyProximity::update(const RowMatrixX3d& Y, double reach, const std::vector<int>& rows, Proximity& out) {
  if (!m_surface) throw Error("body proximity: no body set");
  const int n = static_cast<int>(Y.rows());
  if (static_cast<int>(m_hint.size()) != n) {
    if (!m_tree) m_tree = std::make_shared<SeedTree>(m_surface);
    const KdTree& tree = m_tree->tree;
    m_hint.resize(n);
    for (int i = 0; i < n; ++i) {
      unsigned idx = 0;
      double d2 = 0;
      tree.knnSearch(Y.row(i).data(), 1, &idx, &d2);
      m_hint[i] = static_cast<int>(idx);
    }
  }
  for (int i : rows) query_row(Y, i, reach, out);
}

void BodyProximity::query_row(const RowMatrixX3d& Y, int i, double reach, Proximity& out) {
  const RowMatrixX3d& B = m_surface->V;
  const RowMatrixX3d& N = m_surface->N;
  const Eigen::VectorXd& radius = m_surface->radius;
  const Eigen::Vector3d y = Y.row(i).transpose();
  int v = m_hint[i];
  double best = (B.row(v).transpose() - y).squaredNorm();
  for (bool moved = true; moved;) {
    moved = false;
    // `next`: the closest body vertex seen so far; the rings searched stay those of v.
    int next = v;
    auto consider = [&](int w) {
      const double d2 = (B.row(w).transpose() - y).squaredNorm();
      if (d2 < best) {
        best = d2;
        next = w;
        moved = true;
      }
    };
    const int* ring = m_ring.data();
    for (int k = m_ring_start[v]; k < m_ring_mid[v]; ++k) consider(ring[k]);
    // At a local minimum over the 1-ring, look one ring further before stopping: in folds (under
    // the bust) the 1-ring minimum is often on the wrong side.
    if (!moved)
      for (int k = m_ring_mid[v]; k < m_ring_start[v + 1]; ++k) consider(ring[k]);
    v = next;
  }
  m_hint[i] = v;
  out.distance[i] = std::numeric_limits<double>::infinity();
  // Every point p of the triangles around v has (p − v)·n_v ≤ radius[v], so |y − p| ≥
  // (y − v)·n_v − radius[v]: when that exceeds `reach`, none of them is within reach.
  const double above = (y - B.row(v).transpose()).dot(N.row(v).transpose()) - radius[v];
  if (above > reach) {
    out.bound[i] = above;
    return;
  }
  // Exact closest point on the triangles around the nearest vertex (Ericson's Voronoi-region
  // test, core/triangle_closest_point.hpp), then the normal there.
  double bd = std::numeric_limits<double>::infinity();
  Eigen::Vector3d bp = Eigen::Vector3d::Zero(), bn = Eigen::Vector3d::UnitY();
  int best_face = -1;
  for (int f : m_vertex_faces[v]) {
    const Eigen::Vector3d pe = closest_point_on_triangle(y, B.row(m_faces(f, 0)).transpose(), B.row(m_faces(f, 1)).transpose(),
                                                         B.row(m_faces(f, 2)).transpose());
    const double d2 = (pe - y).squaredNorm();
    if (d2 >= bd) continue;
    bd = d2;
    bp = pe;
    best_face = f;
  }
  if (best_face >= 0) {
    // Barycentric interpolation of the vertex normals at the closest point.
    const int a = m_faces(best_face, 0), b = m_faces(best_face, 1), c = m_faces(best_face, 2);
    const Eigen::Vector3d A = B.row(a), Bv = B.row(b), C = B.row(c);
    const Eigen::Vector3d nrm = (Bv - A).cross(C - A);
    const double area2 = nrm.squaredNorm();
    Eigen::Vector3d w(1.0 / 3, 1.0 / 3, 1.0 / 3);
    if (area2 > 0) {
      w[0] = (Bv - bp).cross(C - bp).dot(nrm) / area2;
      w[1] = (C - bp).cross(A - bp).dot(nrm) / area2;
      w[2] = 1 - w[0] - w[1];
    }
    bn = (w[0] * N.row(a) + w[1] * N.row(b) + w[2] * N.row(c)).transpose();
    if (bn.squaredNorm() < 1e-20) bn = nrm.normalized();
    bn.normalize();
  }
  const double d = std::sqrt(bd);
  out.distance[i] = (y - bp).dot(bn) < 0 ? -d : d;
  out.bound[i] = d;
  out.point.row(i) = bp.transpose();
  out.normal.row(i) = bn.transpose();
}

}  // namespace vfit::refine
