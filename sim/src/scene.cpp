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
  panel.placement = {"torso_front", "cylinder_front"};
  const int n = static_cast<int>(ring.size());
  for (int e = 0; e < edges; ++e) {
    patterns::Edge edge;
    edge.name = "e" + std::to_string(e);
    edge.from = "p" + std::to_string(e);
    edge.to = "p" + std::to_string((e + 1) % edges);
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

/// The number j (field `key` of `file`), checked to be finite and in [lo, hi]: an InputError
/// "FILE: KEY = VALUE: allowed LO to HI" otherwise (json_fields.hpp).
double number(const json& j, const fs::path& file, const std::string& key, double lo, double hi) {
  return JsonFields(j, file, key).number(lo, hi);
}
/// The same for an optional field, `fallback` when absent.
double number(const json& parent, const char* key, double fallback, const fs::path& file, const std::string& path,
              double lo, double hi) {
  return parent.contains(key) ? number(parent[key], file, path + key, lo, hi) : fallback;
}

Eigen::Vector3d vec3(const json& j, const fs::path& file, const char* key) { return JsonFields(j, file, key).vec3(-1e3, 1e3, "m"); }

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

Scene load_scene(const fs::path& file) {
  const json j = read_json(file);
  Scene s;
  try {
    const json& c = j.at("cloth");
    const std::string type = c.at("type").get<std::string>();
    const double edge = number(c, "edge_length", 0.02, file, "cloth.", 0.001, 1.0);
    if (type == "rectangle") {
      const auto size = c.at("size");
      if (!size.is_array() || size.size() != 2) throw InputError(file, "cloth.size = " + size.dump() + ": must be [width, depth] in m");
      const double w = number(size[0], file, "cloth.size[0]", 0.005, 20.0), d = number(size[1], file, "cloth.size[1]", 0.005, 20.0);
      check_cloth_size(w * d, edge, file);
      make_rectangle(w, d, edge, s.rest, s.faces);
    } else if (type == "disc") {
      const double r = number(c.at("radius"), file, "cloth.radius", 0.005, 10.0);
      check_cloth_size(3.1416 * r * r, edge, file);
      make_disc(r, edge, s.rest, s.faces);
    } else if (type == "obj") {
      fs::path mesh = c.at("file").get<std::string>();
      if (mesh.is_relative()) mesh = file.parent_path() / mesh;
      const TriMesh m = read_mesh(mesh);
      s.rest = m.V;
      s.faces = m.F;
    } else {
      throw InputError(file, "cloth type must be rectangle, disc or obj (got '" + type + "')");
    }
    // Warp direction: generated cloths have their material +y along −z (from_panel).
    const Eigen::Vector3d grain = c.contains("grain") ? vec3(c["grain"], file, "grain")
                                  : type == "obj"     ? Eigen::Vector3d::UnitZ()
                                                      : Eigen::Vector3d(0, 0, -1);
    try {
      s.grain = grain_field(s.rest, s.faces, grain);
    } catch (const Error& e) {
      throw InputError(file, std::string("cloth.grain: ") + e.what() + "; give a \"grain\" tangent to the cloth");
    }
    s.start = s.rest;
    if (type != "obj") s.start.col(1).array() += number(c, "height", 1.0, file, "cloth.", -1e3, 1e3);
    if (j.contains("perturbation")) {
      // Seeded uniform jitter of the start along y: the imperfections that let a real specimen
      // buckle (a perfectly flat disc on a perfectly round support has no preferred fold).
      const json& p = j["perturbation"];
      const double a = number(p.at("amplitude"), file, "perturbation.amplitude", 0.0, 1.0);
      std::mt19937 rng(p.value("seed", 1u));
      std::uniform_real_distribution<double> u(-a, a);
      for (Eigen::Index i = 0; i < s.start.rows(); ++i) s.start(i, 1) += u(rng);
    }
    s.fabric = load_fabric(j.value("fabric", std::string("cotton_jersey")));
    s.options.damping = s.fabric.damping;
    s.options.friction = s.fabric.friction;
    if (j.contains("gravity")) s.options.gravity = vec3(j["gravity"], file, "gravity");
    s.options.dt = number(j, "dt", s.options.dt, file, "", 1e-5, 1.0);
    s.options.thickness = number(j, "thickness", s.options.thickness, file, "", 0.0, 0.1);
    s.options.damping = number(j, "damping", s.options.damping, file, "", 0.0, 1000.0);
    s.options.friction = number(j, "friction", s.options.friction, file, "", 0.0, 10.0);
    if (j.contains("solver")) {
      const std::string solver = j["solver"].get<std::string>();
      if (solver != "pcg" && solver != "cholmod") throw InputError(file, "solver must be pcg or cholmod");
      s.options.pcg_above = solver == "pcg" ? 0 : 1 << 30;
    }
    s.rule.max_time = number(j, "duration", 3.0, file, "", 0.0, 1e4);
    s.rule.rest_speed = number(j, "rest_speed", s.rule.rest_speed, file, "", 0.0, 100.0);
    s.stop_at_rest = j.value("stop_at_rest", true);
    for (const auto& o : j.value("obstacles", json::array())) {
      const std::string ot = o.at("type").get<std::string>();
      if (ot == "sphere") {
        s.obstacles.push_back(std::make_unique<SphereCollider>(vec3(o.at("centre"), file, "centre"),
                                                               number(o.at("radius"), file, "obstacle radius", 1e-4, 1e3)));
      } else if (ot == "box") {
        const Eigen::Vector3d lo = vec3(o.at("min"), file, "min"), hi = vec3(o.at("max"), file, "max");
        if (!(lo.array() < hi.array()).all())
          throw InputError(file, "box obstacle: min = " + o.at("min").dump() + " must be below max = " + o.at("max").dump() + " in x, y and z");
        s.obstacles.push_back(std::make_unique<BoxCollider>(lo, hi));
      } else if (ot == "cylinder") {
        s.obstacles.push_back(std::make_unique<MeshCollider>(
            make_cylinder(vec3(o.at("centre"), file, "centre"), number(o.at("radius"), file, "cylinder radius", 1e-3, 100.0),
                          number(o.at("height"), file, "cylinder height", 1e-3, 100.0))));
      } else if (ot == "mesh") {
        fs::path mesh = o.at("file").get<std::string>();
        if (mesh.is_relative()) mesh = file.parent_path() / mesh;
        s.obstacles.push_back(std::make_unique<MeshCollider>(read_mesh(mesh)));
      } else
        throw InputError(file, "obstacle type must be sphere, box, cylinder or mesh (got '" + ot + "')");
    }
    if (j.contains("clamp_radius")) {
      // The clamping top disc of ISO 9073-9: every cloth vertex within this horizontal distance
      // of the cloth's centre is held (the specimen is pressed flat between the two discs).
      const double r = number(j["clamp_radius"], file, "clamp_radius", 1e-4, 100.0);
      const Eigen::RowVector3d c = s.rest.colwise().mean();
      for (int i = 0; i < s.rest.rows(); ++i)
        if (std::hypot(s.rest(i, 0) - c.x(), s.rest(i, 2) - c.z()) <= r) s.pinned.push_back(i);
    }
    if (j.contains("pin")) {
      if (j["pin"].is_string() && j["pin"] == "corners") {
        // The vertices nearest to the four corners of the cloth's bounding box (x–z).
        const auto [lo, hi] = bounding_box(s.rest);
        int corners_done = 0;
        for (const Eigen::Vector2d& corner : {Eigen::Vector2d(lo.x(), lo.z()), Eigen::Vector2d(hi.x(), lo.z()),
                                             Eigen::Vector2d(hi.x(), hi.z()), Eigen::Vector2d(lo.x(), hi.z())}) {
          // A small clamp: the vertices within `pin_radius` (default 1.5 cm) of the corner, as a
          // clip holds cloth (a single pinned vertex concentrates the load on one triangle).
          const double radius = number(j, "pin_radius", 0.015, file, "", 1e-4, 10.0);
          for (int i = 0; i < s.rest.rows(); ++i)
            if ((Eigen::Vector2d(s.rest(i, 0), s.rest(i, 2)) - corner).norm() <= radius) s.pinned.push_back(i);
          if (++corners_done == static_cast<int>(number(j, "pin_count", 4, file, "", 1, 4))) break;
        }
      } else {
        for (const auto& v : j["pin"]) {
          const int i = v.get<int>();
          if (i < 0 || i >= s.rest.rows()) throw InputError(file, "pinned vertex " + std::to_string(i) + " out of range");
          s.pinned.push_back(i);
        }
      }
    }
  } catch (const json::exception& e) {
    throw InputError(file, std::string("malformed scene: ") + e.what());
  }
  return s;
}

}  // namespace vfit::sim
