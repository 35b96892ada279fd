#include "vfit/patterns/panel_mesh.hpp"

#include "vfit/core/error.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

namespace vfit::patterns {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;

/// One panel's triangulation, kept across seam-matching rounds: the boundary of each outline
/// edge is a chain of constrained segments whose vertices carry their normalised arc length.
class PanelMesher {
public:
  PanelMesher(const Panel& panel, const std::vector<std::vector<double>>& params, double h, double min_angle_deg)
      : m_panel(panel), m_criteria(std::pow(std::sin(min_angle_deg * M_PI / 180.0), 2), h) {
    std::vector<CDT::Vertex_handle> ring;
    for (size_t e = 0; e < panel.edges.size(); ++e) {
      m_boundary.emplace_back();
      for (size_t k = 0; k + 1 < params[e].size(); ++k) {
        const Eigen::Vector2d p = panel.edges[e].at(params[e][k]);
        ring.push_back(m_cdt.insert(K::Point_2(p.x(), p.y())));
        m_boundary[e].emplace_back(params[e][k], ring.back());
      }
    }
    for (size_t i = 0; i < ring.size(); ++i) m_cdt.insert_constraint(ring[i], ring[(i + 1) % ring.size()]);
    for (size_t e = 0; e < panel.edges.size(); ++e)
      m_boundary[e].emplace_back(1.0, m_boundary[(e + 1) % panel.edges.size()].front().second);
  }

  /// Delaunay refinement, then re-reads the boundary chains (refinement may split them).
  void refine() {
    CGAL::refine_Delaunay_mesh_2(m_cdt, m_criteria);
    for (auto& chain : m_boundary) {
      std::vector<std::pair<double, CDT::Vertex_handle>> out{chain.front()};
      for (size_t k = 0; k + 1 < chain.size(); ++k) {
        walk(chain[k], chain[k + 1], out);
        out.push_back(chain[k + 1]);
      }
      chain = std::move(out);
    }
  }

  std::vector<double> params(int e) const {
    std::vector<double> t;
    for (const auto& [tt, v] : m_boundary[e]) t.push_back(tt);
    return t;
  }

  /// Splits the boundary of edge `e` at parameter t (on the chord that contains it); returns
  /// false if a vertex is already there.
  bool split(int e, double t) {
    auto& chain = m_boundary[e];
    const auto it = std::lower_bound(chain.begin(), chain.end(), t, [](const auto& a, double x) { return a.first < x; });
    if (it == chain.begin() || it == chain.end() || std::abs(it->first - t) < 1e-9 || std::abs((it - 1)->first - t) < 1e-9)
      return false;
    const auto& [t0, a] = *(it - 1);
    const auto& [t1, b] = *it;
    const double s = (t - t0) / (t1 - t0);
    const K::Point_2 p(a->point().x() + s * (b->point().x() - a->point().x()),
                       a->point().y() + s * (b->point().y() - a->point().y()));
    CDT::Face_handle fh;
    int i;
    if (!m_cdt.is_edge(a, b, fh, i)) throw Error("meshing panel " + m_panel.name + ": boundary segment lost");
    const CDT::Vertex_handle v = m_cdt.insert(p, CDT::EDGE, fh, i);
    chain.insert(it, {t, v});
    return true;
  }

  PanelMesh extract() const {
    PanelMesh out;
    out.panel = m_panel.name;
    std::map<CDT::Vertex_handle, int> index;
    std::vector<std::array<int, 3>> F;
    std::vector<Eigen::Vector2d> X;
    auto id = [&](CDT::Vertex_handle v) {
      auto [it, fresh] = index.emplace(v, static_cast<int>(X.size()));
      if (fresh) X.emplace_back(v->point().x(), v->point().y());
      return it->second;
    };
    for (auto f = m_cdt.finite_faces_begin(); f != m_cdt.finite_faces_end(); ++f)
      if (f->is_in_domain()) F.push_back({id(f->vertex(0)), id(f->vertex(1)), id(f->vertex(2))});
    out.X.resize(X.size(), 2);
    for (size_t i = 0; i < X.size(); ++i) out.X.row(i) = X[i].transpose();
    out.F.resize(F.size(), 3);
    for (size_t f = 0; f < F.size(); ++f)
      for (int k = 0; k < 3; ++k) out.F(f, k) = F[f][k];
    for (const auto& chain : m_boundary) {
      out.edge_vertices.emplace_back();
      for (const auto& [t, v] : chain) out.edge_vertices.back().push_back(index.at(v));
    }
    return out;
  }

private:
  /// Appends the vertices that refinement inserted on the constrained segment a–b, in order.
  void walk(const std::pair<double, CDT::Vertex_handle>& from, const std::pair<double, CDT::Vertex_handle>& to,
            std::vector<std::pair<double, CDT::Vertex_handle>>& out) const {
    const K::Point_2 a = from.second->point(), b = to.second->point();
    const double len = std::sqrt(CGAL::to_double(CGAL::squared_distance(a, b)));
    CDT::Vertex_handle cur = from.second;
    double scur = 0;
    while (true) {
      CDT::Face_handle fh;
      int i;
      if (m_cdt.is_edge(cur, to.second, fh, i) && m_cdt.is_constrained({fh, i})) return;
      CDT::Vertex_handle best;
      double best_s = 2;
      auto ec = m_cdt.incident_edges(cur), done = ec;
      do {
        if (m_cdt.is_infinite(ec) || !m_cdt.is_constrained(*ec)) continue;
        const auto f = ec->first;
        const int j = ec->second;
        const CDT::Vertex_handle w = f->vertex(f->cw(j)) == cur ? f->vertex(f->ccw(j)) : f->vertex(f->cw(j));
        const double s = std::sqrt(CGAL::to_double(CGAL::squared_distance(a, w->point()))) / len;
        const double off = std::sqrt(CGAL::to_double(CGAL::squared_distance(K::Segment_2(a, b), w->point())));
        if (off < 1e-7 * len + 1e-12 && s > scur + 1e-12 && s < best_s) {
          best_s = s;
          best = w;
        }
      } while (++ec != done);
      if (best_s > 1.5) throw Error("meshing panel " + m_panel.name + ": lost the boundary while walking it");
      out.emplace_back(from.first + best_s * (to.first - from.first), best);
      cur = best;
      scur = best_s;
    }
  }

  const Panel& m_panel;
  Criteria m_criteria;
  CDT m_cdt;
  std::vector<std::vector<std::pair<double, CDT::Vertex_handle>>> m_boundary;  // per edge, t ascending
};

std::vector<double> flip(const std::vector<double>& t) {
  std::vector<double> r;
  for (auto it = t.rbegin(); it != t.rend(); ++it) r.push_back(1.0 - *it);
  return r;
}

}  // namespace

MeshedPattern mesh_pattern(const Pattern& pat, const MeshOptions& opt) {
  const double h = opt.edge_length > 0 ? opt.edge_length : pat.edge_length;
  if (!(h >= 1e-3)) throw InputError(pat.source, "mesh edge length " + std::to_string(h) + " m: at least 0.001 m");
  {
    // Refused before meshing: a meshing that would need more than kMaxVertices vertices.
    constexpr double kMaxVertices = 2e6;
    double area = 0;
    for (const auto& panel : pat.panels) area += std::abs(panel.area());
    const double estimate = area / (0.433 * h * h);
    if (!(estimate <= kMaxVertices))
      throw InputError(pat.source, "meshing at " + std::to_string(h) + " m would need about " +
                                       std::to_string(static_cast<long long>(std::min(estimate, 9e18))) + " vertices; at most " +
                                       std::to_string(static_cast<long long>(kMaxVertices)));
  }
  // Initial discretisation: uniform, same count on both sides of each seam. The boundary
  // spacing is a little under h so that the boundary is rarely split.
  const double spacing = 0.85 * h;
  std::vector<std::vector<std::vector<double>>> params(pat.panels.size());
  for (size_t p = 0; p < pat.panels.size(); ++p)
    for (const auto& e : pat.panels[p].edges) {
      const int n = std::max(1, static_cast<int>(std::ceil(e.length() / spacing)));
      std::vector<double> t(n + 1);
      for (int k = 0; k <= n; ++k) t[k] = double(k) / n;
      params[p].push_back(t);
    }
  struct Side {
    int p, e;
  };
  std::vector<std::pair<Side, Side>> seams;
  std::vector<bool> rev;
  for (const auto& s : pat.seams) {
    const int pa = pat.panel_index(s.panel_a), pb = pat.panel_index(s.panel_b);
    seams.push_back({{pa, pat.panels[pa].edge_index(s.edge_a)}, {pb, pat.panels[pb].edge_index(s.edge_b)}});
    rev.push_back(s.reverse);
  }
  // Both sides of a seam get the larger of their two counts.
  for (const auto& [a, b] : seams) {
    auto& ta = params[a.p][a.e];
    auto& tb = params[b.p][b.e];
    const size_t n = std::max(ta.size(), tb.size());
    for (auto* t : {&ta, &tb}) {
      t->resize(n);
      for (size_t k = 0; k < n; ++k) (*t)[k] = double(k) / double(n - 1);
    }
  }

  std::vector<std::unique_ptr<PanelMesher>> meshers;
  for (size_t p = 0; p < pat.panels.size(); ++p)
    meshers.push_back(std::make_unique<PanelMesher>(pat.panels[p], params[p], h, opt.min_angle_deg));
  MeshedPattern out;
  for (int round = 1; round <= opt.max_rounds; ++round) {
    for (auto& m : meshers) m->refine();
    // Add to each seam side the boundary vertices its partner has and it lacks.
    int added = 0;
    for (size_t i = 0; i < seams.size(); ++i) {
      const auto& [a, b] = seams[i];
      const auto ta = meshers[a.p]->params(a.e), tb = meshers[b.p]->params(b.e);
      for (double t : rev[i] ? flip(ta) : ta) added += meshers[b.p]->split(b.e, t);
      for (double t : rev[i] ? flip(tb) : tb) added += meshers[a.p]->split(a.e, t);
    }
    if (added > 0) continue;
    out.rounds = round;
    for (auto& m : meshers) out.panels.push_back(m->extract());
    for (size_t i = 0; i < seams.size(); ++i) {
      const auto& [a, b] = seams[i];
      const auto& va = out.panels[a.p].edge_vertices[a.e];
      auto vb = out.panels[b.p].edge_vertices[b.e];
      if (rev[i]) std::reverse(vb.begin(), vb.end());
      if (va.size() != vb.size()) throw Error("meshing " + pat.source.string() + ": seam sides have different vertex counts");
      for (size_t k = 0; k < va.size(); ++k) out.stitches.push_back({a.p, va[k], b.p, vb[k]});
    }
    return out;
  }
  throw Error("meshing " + pat.source.string() + " (size " + pat.size + "): seams still unmatched after " +
              std::to_string(opt.max_rounds) + " refinement rounds");
}

std::vector<int> MeshedPattern::vertex_offsets() const {
  std::vector<int> off;
  int n = 0;
  for (const auto& p : panels) {
    off.push_back(n);
    n += static_cast<int>(p.X.rows());
  }
  return off;
}

int MeshedPattern::num_vertices() const {
  int n = 0;
  for (const auto& p : panels) n += static_cast<int>(p.X.rows());
  return n;
}

TriMesh MeshedPattern::flat_layout(double gap) const {
  TriMesh m;
  int nv = 0, nf = 0;
  for (const auto& p : panels) {
    nv += static_cast<int>(p.X.rows());
    nf += static_cast<int>(p.F.rows());
  }
  m.V.resize(nv, 3);
  m.F.resize(nf, 3);
  int v0 = 0, f0 = 0;
  double x = 0;
  for (const auto& p : panels) {
    const double xmin = p.X.col(0).minCoeff(), xmax = p.X.col(0).maxCoeff();
    for (Eigen::Index i = 0; i < p.X.rows(); ++i) m.V.row(v0 + i) << p.X(i, 0) - xmin + x, p.X(i, 1), 0.0;
    m.F.middleRows(f0, p.F.rows()) = p.F.array() + v0;
    x += xmax - xmin + gap;
    v0 += static_cast<int>(p.X.rows());
    f0 += static_cast<int>(p.F.rows());
  }
  return m;
}

MeshQuality MeshedPattern::quality(double bound_deg) const {
  MeshQuality q;
  q.min_angle_deg = 180;
  double sum_min = 0, sum_edge = 0;
  int below = 0, edges = 0;
  for (const auto& p : panels) {
    q.vertices += static_cast<int>(p.X.rows());
    q.triangles += static_cast<int>(p.F.rows());
    for (Eigen::Index f = 0; f < p.F.rows(); ++f) {
      double amin = 180;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d a = p.X.row(p.F(f, k)), b = p.X.row(p.F(f, (k + 1) % 3)), c = p.X.row(p.F(f, (k + 2) % 3));
        const Eigen::Vector2d u = b - a, v = c - a;
        const double ang = std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0)) * 180 / M_PI;
        amin = std::min(amin, ang);
        q.max_edge = std::max(q.max_edge, u.norm());
        sum_edge += u.norm();
        ++edges;
      }
      q.min_angle_deg = std::min(q.min_angle_deg, amin);
      sum_min += amin;
      below += amin < bound_deg - 1e-9;
    }
  }
  q.mean_min_angle_deg = q.triangles ? sum_min / q.triangles : 0;
  q.below_bound_fraction = q.triangles ? double(below) / q.triangles : 0;
  q.mean_edge = edges ? sum_edge / edges : 0;
  return q;
}

}  // namespace vfit::patterns
