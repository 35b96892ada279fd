#include "vfit/sim/scene.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/json_fields.hpp"
#include "vfit/core/mesh_io.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/patterns/panel_mesh.hpp"

#include <cmath>
#include <random>
#include <sstream>

namespace vfit::sim {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// A one-panel pattern from a closed counter-clockwise polyline (split into `edges` edges).
patterns::Pattern polygon_pattern(const std::vector<Eigen::Vector2d>& ring, int edges, double h) {
  patterns::Pattern p;
  p.garment = "sheet";
  p.edge_length = h;
  patterns::Panel panel;
  panel.name = "sheet";
  panel.placement = {"front", "flat", "", 0.0};
  const int n = static_cast<int>(ring.size());
  for (int e = 0; e < edges; ++e) {
    patterns::Edge edge;
    // Appended rather than "e" + std::to_string(e): GCC 12 warns falsely (-Wrestrict) on that.
    (edge.name = "e") += std::to_string(e);
    (edge.from = "p") += std::to_string(e);
    (edge.to = "p") += std::to_string((e + 1) % edges);
    for (int k = e * n / edges; k <= (e + 1) * n / edges; ++k) edge.dense.push_back(ring[k % n]);
    edge.cumulative.assign(1, 0.0);
    for (size_t k = 1; k < edge.dense.size(); ++k) edge.cumulative.push_back(edge.cumulative.back() + (edge.dense[k] - edge.dense[k - 1]).norm());
    panel.edges.push_back(edge);
  }
  p.panels.push_back(panel);
  return p;
}

void from_panel(const patterns::PanelMesh& m, RowMatrixX3d& V, RowMatrixX3i& F) {
  V.resize(m.X.rows(), 3);
  for (Eigen::Index i = 0; i < m.X.rows(); ++i) V.row(i) << m.X(i, 0), 0.0, -m.X(i, 1);  // x–z plane, normals up
  F = m.F;
}

/// Generated cloths: refuse a meshing that would need more than this many vertices (a huge
/// cloth or a tiny edge), before meshing.
constexpr double kMaxClothVertices = 2e6;
void check_cloth_size(double area, double edge, const fs::path& file) {
  const double estimate = area / (0.433 * edge * edge);  // equilateral triangles, one vertex per two
  if (estimate > kMaxClothVertices) {
    std::ostringstream m;
    m << "cloth: about " << static_cast<long long>(estimate) << " vertices at edge_length " << edge
      << " m; at most " << static_cast<long long>(kMaxClothVertices) << " (use a longer edge_length or a smaller cloth)";
    throw InputError(file, m.str());
  }
}

}  // namespace

void make_rectangle(double w, double d, double h, RowMatrixX3d& V, RowMatrixX3i& F) {
  const std::vector<Eigen::Vector2d> ring = {{-w / 2, -d / 2}, {w / 2, -d / 2}, {w / 2, d / 2}, {-w / 2, d / 2}};
  const auto m = patterns::mesh_pattern(polygon_pattern(ring, 4, h));
  from_panel(m.panels[0], V, F);
}

void make_disc(double r, double h, RowMatrixX3d& V, RowMatrixX3i& F) {
  std::vector<Eigen::Vector2d> ring;
  const int n = std::max(64, static_cast<int>(2 * M_PI * r / (0.25 * h)));
  for (int k = 0; k < n; ++k) ring.emplace_back(r * std::cos(2 * M_PI * k / n), r * std::sin(2 * M_PI * k / n));
  const auto m = patterns::mesh_pattern(polygon_pattern(ring, 4, h));
  from_panel(m.panels[0], V, F);
}

TriMesh make_cylinder(const Eigen::Vector3d& c0, double r, double hgt) {
  const int n = 128;
  TriMesh m;
  m.V.resize(2 * n + 2, 3);
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    m.V.row(k) << c0.x() + r * std::cos(a), c0.y() - hgt, c0.z() + r * std::sin(a);
    m.V.row(n + k) << c0.x() + r * std::cos(a), c0.y(), c0.z() + r * std::sin(a);
  }
  m.V.row(2 * n) << c0.x(), c0.y() - hgt, c0.z();
  m.V.row(2 * n + 1) << c0.x(), c0.y(), c0.z();
  m.F.resize(4 * n, 3);
  for (int k = 0; k < n; ++k) {
    const int l = (k + 1) % n;
    m.F.row(4 * k) << k, n + l, l;
    m.F.row(4 * k + 1) << k, n + k, n + l;
    m.F.row(4 * k + 2) << 2 * n, k, l;
    m.F.row(4 * k + 3) << 2 * n + 1, n + l, n + k;
  }
  return m;
}

Scene load_scene(const fs::path& file) { return scene_from_json(read_json(file), file); }

std::unique_ptr<ClothSimulator> make_simulator(const Scene& s) {
  std::vector<const Collider*> colliders;
  for (const auto& o : s.obstacles) colliders.push_back(o.get());
  auto sim = std::make_unique<ClothSimulator>(make_cloth_model(s.rest, s.faces, s.grain, s.fabric), s.start, colliders, s.options);
  for (int p : s.pinned) sim->pin(p);
  return sim;
}

RestRule run_rule(const Scene& s) {
  RestRule rule = s.rule;
  if (!s.stop_at_rest) rule.rest_speed = -1;
  return rule;
}

Scene scene_from_json(const json& doc, const fs::path& file) {
  const JsonFields j(doc, file);
  Scene s;
  const JsonFields c = j.at("cloth");
  const std::string type = c.at("type").one_of({"rectangle", "disc", "obj"});
  const double edge = c.number("edge_length", 0.001, 1.0, 0.02, "m");
  if (type == "rectangle") {
    const JsonFields size = c.at("size");
    if (!size.json().is_array() || size.json().size() != 2) size.fail("must be [width, depth] in m");
    const double w = size.at(0).number(0.005, 20.0, "m"), d = size.at(1).number(0.005, 20.0, "m");
    check_cloth_size(w * d, edge, file);
    make_rectangle(w, d, edge, s.rest, s.faces);
  } else if (type == "disc") {
    const double r = c.at("radius").number(0.005, 10.0, "m");
    check_cloth_size(3.1416 * r * r, edge, file);
    make_disc(r, edge, s.rest, s.faces);
  } else {
    fs::path mesh = c.at("file").string(4096);
    if (mesh.is_relative()) mesh = file.parent_path() / mesh;
    const TriMesh m = read_mesh(mesh);
    s.rest = m.V;
    s.faces = m.F;
  }
  // Warp direction: generated cloths have their material +y along −z (from_panel).
  const Eigen::Vector3d grain = c.has("grain") ? c.at("grain").vec3(-1e3, 1e3)
                                : type == "obj" ? Eigen::Vector3d::UnitZ()
                                                : Eigen::Vector3d(0, 0, -1);
  try {
    s.grain = grain_field(s.rest, s.faces, grain);
  } catch (const Error& e) {
    throw InputError(file, std::string("cloth.grain: ") + e.what() + "; give a \"grain\" tangent to the cloth");
  }
  s.start = s.rest;
  if (type != "obj") s.start.col(1).array() += c.number("height", -1e3, 1e3, 1.0, "m");
  const Eigen::VectorXd flat_y = s.start.col(1);  // the heights before any jitter
  if (j.has("perturbation")) {
    // Seeded uniform jitter of the start along y: the imperfections that let a real specimen
    // buckle (a perfectly flat disc on a perfectly round support has no preferred fold).
    const JsonFields p = j.at("perturbation");
    const double a = p.at("amplitude").number(0.0, 1.0, "m");
    std::mt19937 rng(static_cast<std::uint32_t>(p.integer("seed", 0, 4294967295LL, 1)));
    std::uniform_real_distribution<double> u(-a, a);
    for (Eigen::Index i = 0; i < s.start.rows(); ++i) s.start(i, 1) += u(rng);
  }
  s.fabric = load_fabric(j.string("fabric", "cotton_jersey", 4096));
  s.options.damping = s.fabric.damping;
  s.options.friction = s.fabric.friction;
  if (j.has("gravity")) s.options.gravity = j.at("gravity").vec3(-1e3, 1e3, "m/s²");
  s.options.dt = j.number("dt", 1e-5, 1.0, s.options.dt, "s");
  s.options.thickness = j.number("thickness", 0.0, 0.1, s.options.thickness, "m");
  s.options.damping = j.number("damping", 0.0, 1000.0, s.options.damping, "1/s");
  s.options.friction = j.number("friction", 0.0, 10.0, s.options.friction);
  if (j.has("solver")) s.options.pcg_above = j.at("solver").one_of({"pcg", "cholmod"}) == std::string("pcg") ? 0 : 1 << 30;
  s.rule.max_time = j.number("duration", 0.0, 1e4, 3.0, "s");
  s.rule.rest_speed = j.number("rest_speed", 0.0, 100.0, s.rule.rest_speed, "m/s");
  s.stop_at_rest = j.boolean("stop_at_rest", true);
  if (j.has("obstacles")) {
    const JsonFields obstacles = j.at("obstacles");
    for (std::size_t k = 0, n = obstacles.array_size(1000); k < n; ++k) {
      const JsonFields o = obstacles.at(k);
      const std::string ot = o.at("type").one_of({"sphere", "box", "cylinder", "mesh"});
      if (ot == "sphere") {
        s.obstacles.push_back(std::make_unique<SphereCollider>(o.at("centre").vec3(-1e3, 1e3, "m"), o.at("radius").number(1e-4, 1e3, "m")));
      } else if (ot == "box") {
        const Eigen::Vector3d lo = o.at("min").vec3(-1e3, 1e3, "m"), hi = o.at("max").vec3(-1e3, 1e3, "m");
        if (!(lo.array() < hi.array()).all())
          o.at("min").fail("must be below max = " + o.at("max").json().dump() + " in x, y and z");
        s.obstacles.push_back(std::make_unique<BoxCollider>(lo, hi));
      } else if (ot == "cylinder") {
        s.obstacles.push_back(std::make_unique<MeshCollider>(make_cylinder(
            o.at("centre").vec3(-1e3, 1e3, "m"), o.at("radius").number(1e-3, 100.0, "m"), o.at("height").number(1e-3, 100.0, "m"))));
      } else {
        fs::path mesh = o.at("file").string(4096);
        if (mesh.is_relative()) mesh = file.parent_path() / mesh;
        s.obstacles.push_back(std::make_unique<MeshCollider>(read_mesh(mesh)));
      }
    }
  }
  if (j.has("clamp_radius")) {
    // The clamping top disc of ISO 9073-9: every cloth vertex within this horizontal distance
    // of the cloth's centre is held, flat: the specimen is pressed between the two discs, so the
    // start's jitter does not apply there (held at jittered heights, the clamped springs were
    // strained up to 38 % at 4 mm edges).
    const double r = j.at("clamp_radius").number(1e-4, 100.0, "m");
    const Eigen::RowVector3d centre = s.rest.colwise().mean();
    for (int i = 0; i < s.rest.rows(); ++i)
      if (std::hypot(s.rest(i, 0) - centre.x(), s.rest(i, 2) - centre.z()) <= r) {
        s.pinned.push_back(i);
        s.start(i, 1) = flat_y[i];
      }
  }
  if (j.has("pin")) {
    const JsonFields pin = j.at("pin");
    if (pin.json().is_string()) {
      pin.one_of({"corners"});
      // The vertices nearest to the four corners of the cloth's bounding box (x–z).
      const auto [lo, hi] = bounding_box(s.rest);
      // A small clamp: the vertices within `pin_radius` (default 1.5 cm) of the corner, as a
      // clip holds cloth (a single pinned vertex concentrates the load on one triangle).
      const double radius = j.number("pin_radius", 1e-4, 10.0, 0.015, "m");
      const int count = static_cast<int>(j.integer("pin_count", 1, 4, 4));
      int corners_done = 0;
      for (const Eigen::Vector2d& corner : {Eigen::Vector2d(lo.x(), lo.z()), Eigen::Vector2d(hi.x(), lo.z()),
                                           Eigen::Vector2d(hi.x(), hi.z()), Eigen::Vector2d(lo.x(), hi.z())}) {
        for (int i = 0; i < s.rest.rows(); ++i)
          if ((Eigen::Vector2d(s.rest(i, 0), s.rest(i, 2)) - corner).norm() <= radius) s.pinned.push_back(i);
        if (++corners_done == count) break;
      }
    } else {
      for (std::size_t k = 0, n = pin.array_size(static_cast<std::size_t>(s.rest.rows())); k < n; ++k)
        s.pinned.push_back(static_cast<int>(pin.at(k).integer(0, s.rest.rows() - 1)));
    }
  }
  return s;
}

}  // namespace vfit::sim
