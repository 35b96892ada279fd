#include "vfit/core/paths.hpp"
#include "vfit/patterns/panel_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace vfit;
using namespace vfit::patterns;

namespace {
Pattern load(const std::string& g, const std::string& s) { return load_pattern(pattern_dir() / (g + ".json"), s); }

/// Normalised arc-length position of a boundary vertex along an edge's dense curve.
double param_on(const Edge& e, const Eigen::Vector2d& x) {
  double best = 1e30, t = 0;
  for (size_t i = 0; i + 1 < e.dense.size(); ++i) {
    const Eigen::Vector2d a = e.dense[i], d = e.dense[i + 1] - a;
    const double s = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    const double dist = (a + s * d - x).norm();
    if (dist < best) {
      best = dist;
      t = (e.cumulative[i] + s * d.norm()) / e.length();
    }
  }
  return t;
}
}  // namespace

TEST(PanelMesh, QualityAndSeamPairingOnEverySizeAtCoarseResolution) {
  for (const char* g : {"tshirt", "dress"})
    for (const char* s : {"S", "M", "L", "XL"}) {
      const Pattern p = load(g, s);
      MeshOptions opt;
      opt.edge_length = 0.025;
      const MeshedPattern m = mesh_pattern(p, opt);
      const MeshQuality q = m.quality();
      EXPECT_GE(q.min_angle_deg, 25.0 - 1e-6) << g << " " << s;
      EXPECT_LE(q.max_edge, 0.025 * 1.001) << g << " " << s;
      double area = 0;
      for (const auto& pm : m.panels)
        for (Eigen::Index f = 0; f < pm.F.rows(); ++f) {
          const Eigen::Vector2d a = pm.X.row(pm.F(f, 0)), b = pm.X.row(pm.F(f, 1)), c = pm.X.row(pm.F(f, 2));
          const double cross = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
          EXPECT_GT(cross, 0);  // counter-clockwise, no flipped triangle
          area += 0.5 * cross;
        }
      double outline_area = 0;
      for (const auto& panel : p.panels) outline_area += panel.area();
      EXPECT_NEAR(area, outline_area, 0.01 * outline_area) << g << " " << s;
      // Every stitch joins points at the same normalised arc length of the two seam edges.
      size_t k = 0;
      for (const auto& seam : p.seams) {
        const int pa = p.panel_index(seam.panel_a), pb = p.panel_index(seam.panel_b);
        const Edge& ea = p.panels[pa].edges[p.panels[pa].edge_index(seam.edge_a)];
        const Edge& eb = p.panels[pb].edges[p.panels[pb].edge_index(seam.edge_b)];
        const size_t n = m.panels[pa].edge_vertices[p.panels[pa].edge_index(seam.edge_a)].size();
        for (size_t i = 0; i < n; ++i, ++k) {
          const Stitch& st = m.stitches[k];
          const double ta = param_on(ea, m.panels[st.pa].X.row(st.va).transpose());
          const double tb = param_on(eb, m.panels[st.pb].X.row(st.vb).transpose());
          EXPECT_NEAR(ta, seam.reverse ? 1 - tb : tb, 0.02) << g << " " << s << " " << seam.edge_a;
        }
      }
      EXPECT_EQ(k, m.stitches.size());
    }
}

TEST(PanelMesh, DefaultResolutionMatchesTheStudysVertexCounts) {
  const MeshedPattern t = mesh_pattern(load("tshirt", "XL"));
  EXPECT_NEAR(t.num_vertices(), 35000, 0.05 * 35000);
  const MeshedPattern d = mesh_pattern(load("dress", "M"));
  EXPECT_NEAR(d.num_vertices(), 19000, 0.05 * 19000);
  EXPECT_GE(t.quality().min_angle_deg, 25.0 - 1e-6);
}

TEST(PanelMesh, FinerResolutionGivesMoreVertices) {
  const Pattern p = load("dress", "S");
  MeshOptions a, b;
  a.edge_length = 0.04;
  b.edge_length = 0.02;
  const int na = mesh_pattern(p, a).num_vertices(), nb = mesh_pattern(p, b).num_vertices();
  EXPECT_GT(nb, 3 * na);  // ~4× for half the edge length
}

TEST(PanelMesh, FlatLayoutKeepsPanelsApartAndVertexOrder) {
  const MeshedPattern m = mesh_pattern(load("tshirt", "S"), {0.03});
  const TriMesh flat = m.flat_layout();
  EXPECT_EQ(flat.num_vertices(), m.num_vertices());
  const auto off = m.vertex_offsets();
  ASSERT_EQ(off.size(), 4u);
  EXPECT_EQ(off[1], m.panels[0].X.rows());
  EXPECT_EQ(flat.V.col(2).cwiseAbs().maxCoeff(), 0.0);
}
