#include "vfit/sim/garment.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/sidecar.hpp"

namespace vfit::sim {

Garment make_garment(const std::filesystem::path& file, const std::string& size, double edge_length) {
  return make_garment(patterns::load_pattern(file, size), edge_length);
}

Garment make_garment(const patterns::Pattern& pattern, double edge_length) {
  Garment g;
  g.pattern = pattern;
  patterns::MeshOptions opt;
  opt.edge_length = edge_length;
  g.meshed = patterns::mesh_pattern(g.pattern, opt);
  g.fabric = load_fabric(g.pattern.fabric);
  const auto offsets = g.meshed.vertex_offsets();
  const int nv = g.meshed.num_vertices();
  int nf = 0;
  for (const auto& p : g.meshed.panels) nf += static_cast<int>(p.F.rows());
  g.rest.resize(nv, 3);
  g.faces.resize(nf, 3);
  g.panel_of.resize(nv);
  g.grain.resize(nf, 3);
  int f0 = 0;
  for (size_t p = 0; p < g.meshed.panels.size(); ++p) {
    const auto& pm = g.meshed.panels[p];
    for (Eigen::Index i = 0; i < pm.X.rows(); ++i) {
      g.rest.row(offsets[p] + i) << pm.X(i, 0), pm.X(i, 1), 0.0;
      g.panel_of[offsets[p] + i] = static_cast<int>(p);
    }
    g.faces.middleRows(f0, pm.F.rows()) = pm.F.array() + offsets[p];
    // The panel's grain line (pattern `grain`, material +y when absent) is the warp direction.
    const auto& panel = g.pattern.panels[p];
    const Eigen::Vector2d d = panel.grain_to - panel.grain_from;
    if (!(d.norm() > 1e-6))
      throw InputError("pattern " + g.pattern.garment + ", panel " + panel.name + ": grain line has no length");
    for (Eigen::Index f = 0; f < pm.F.rows(); ++f) g.grain.row(f0 + f) << d.x() / d.norm(), d.y() / d.norm(), 0.0;
    f0 += static_cast<int>(pm.F.rows());
  }
  for (const auto& s : g.meshed.stitches) g.stitches.emplace_back(offsets[s.pa] + s.va, offsets[s.pb] + s.vb);
  g.welding = make_welding(nv, g.stitches);
  g.welded_faces = g.welding.weld_faces(g.faces);
  for (Eigen::Index f = 0; f < g.welded_faces.rows(); ++f) {
    const auto w = g.welded_faces.row(f);
    if (w(0) == w(1) || w(1) == w(2) || w(0) == w(2))
      throw InputError("pattern " + g.pattern.garment + ": a triangle of panel " + g.pattern.panels[g.panel_of[g.faces(f, 0)]].name +
                       " has two vertices sewn to each other (face " + std::to_string(f) + "); refine the mesh near its seam");
  }
  return g;
}

GarmentRest rest_shape(const Garment& g, const std::filesystem::path& pattern_file) {
  GarmentRest r;
  const RowMatrixX3i& W = g.welded_faces;
  r.rest.resize(W.rows(), 4);
  for (Eigen::Index f = 0; f < g.faces.rows(); ++f) {
    const Eigen::Vector2d u = g.grain.row(f).head<2>().transpose().normalized();
    const Eigen::Vector2d v(-u.y(), u.x());
    const Eigen::Vector2d x0 = g.rest.row(g.faces(f, 0)).head<2>().transpose();
    const Eigen::Vector2d e1 = g.rest.row(g.faces(f, 1)).head<2>().transpose() - x0;
    const Eigen::Vector2d e2 = g.rest.row(g.faces(f, 2)).head<2>().transpose() - x0;
    r.rest.row(f) << e1.dot(u), e1.dot(v), e2.dot(u), e2.dot(v);
  }
  r.feature = Eigen::VectorXi::Zero(g.welding.count);
  const auto offsets = g.meshed.vertex_offsets();
  for (size_t p = 0; p < g.meshed.panels.size(); ++p) {
    const auto& panel = g.pattern.panels[p];
    if (panel.placement.region == "arm_left" || panel.placement.region == "arm_right")
      for (Eigen::Index v = 0; v < g.meshed.panels[p].X.rows(); ++v)
        r.feature(g.welding.of[offsets[p] + v]) = static_cast<int>(GarmentFeature::SleevePanel);
  }
  for (size_t p = 0; p < g.meshed.panels.size(); ++p) {
    const auto& panel = g.pattern.panels[p];
    const int e = panel.edge_index("hem");
    if (e < 0) continue;
    const std::string& region = panel.placement.region;
    const GarmentFeature feature = region == "arm_left"    ? GarmentFeature::SleeveEndLeft
                                   : region == "arm_right" ? GarmentFeature::SleeveEndRight
                                                           : GarmentFeature::Hem;
    for (int v : g.meshed.panels[p].edge_vertices[e]) r.feature(g.welding.of[offsets[p] + v]) = static_cast<int>(feature);
  }
  r.fabric = g.fabric.name;
  r.stretch_warp = g.fabric.stretch_warp;
  r.stretch_weft = g.fabric.stretch_weft;
  r.shear = g.fabric.shear;
  r.stretch_limit = g.fabric.stretch_limit;
  if (!pattern_file.empty()) {
    r.pattern_hash = file_hash(pattern_file);
    const auto doc = read_json(pattern_file);
    if (doc.contains("size_chart_cm") && doc["size_chart_cm"].contains(g.pattern.size)) r.size_chart = doc["size_chart_cm"][g.pattern.size];
  }
  return r;
}

}  // namespace vfit::sim
