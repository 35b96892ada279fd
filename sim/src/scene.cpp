#include "vfit/sim/scene.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/mesh_io.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/patterns/panel_mesh.hpp"

#include <cmath>
#include <random>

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

Eigen::Vector3d vec3(const json& j, const fs::path& file, const char* key) {
  if (!j.is_array() || j.size() != 3) throw InputError(file, std::string("'") + key + "' must be [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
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
    if (type == "rectangle") {
      const auto size = c.at("size");
      make_rectangle(size.at(0).get<double>(), size.at(1).get<double>(), c.value("edge_length", 0.02), s.rest, s.faces);
    } else if (type == "disc") {
      make_disc(c.at("radius").get<double>(), c.value("edge_length", 0.02), s.rest, s.faces);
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
    if (type != "obj") s.start.col(1).array() += c.value("height", 1.0);
    if (j.contains("perturbation")) {
      // Seeded uniform jitter of the start along y: the imperfections that let a real specimen
      // buckle (a perfectly flat disc on a perfectly round support has no preferred fold).
      const json& p = j["perturbation"];
      const double a = p.at("amplitude").get<double>();
      std::mt19937 rng(p.value("seed", 1u));
      std::uniform_real_distribution<double> u(-a, a);
      for (Eigen::Index i = 0; i < s.start.rows(); ++i) s.start(i, 1) += u(rng);
    }
    s.fabric = load_fabric(j.value("fabric", std::string("cotton_jersey")));
    s.options.damping = s.fabric.damping;
    s.options.friction = s.fabric.friction;
    if (j.contains("gravity")) s.options.gravity = vec3(j["gravity"], file, "gravity");
    s.options.dt = j.value("dt", s.options.dt);
    s.options.thickness = j.value("thickness", s.options.thickness);
    if (j.contains("damping")) s.options.damping = j["damping"].get<double>();
    if (j.contains("friction")) s.options.friction = j["friction"].get<double>();
    if (j.contains("solver")) {
      const std::string solver = j["solver"].get<std::string>();
      if (solver != "pcg" && solver != "cholmod") throw InputError(file, "solver must be pcg or cholmod");
      s.options.pcg_above = solver == "pcg" ? 0 : 1 << 30;
    }
    s.rule.max_time = j.value("duration", 3.0);
    s.rule.rest_speed = j.value("rest_speed", s.rule.rest_speed);
    s.stop_at_rest = j.value("stop_at_rest", true);
    for (const auto& o : j.value("obstacles", json::array())) {
      const std::string ot = o.at("type").get<std::string>();
      if (ot == "sphere")
        s.obstacles.push_back(std::make_unique<SphereCollider>(vec3(o.at("centre"), file, "centre"), o.at("radius").get<double>()));
      else if (ot == "box")
        s.obstacles.push_back(std::make_unique<BoxCollider>(vec3(o.at("min"), file, "min"), vec3(o.at("max"), file, "max")));
      else if (ot == "cylinder") {
        s.obstacles.push_back(std::make_unique<MeshCollider>(
            make_cylinder(vec3(o.at("centre"), file, "centre"), o.at("radius").get<double>(), o.at("height").get<double>())));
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
      const double r = j["clamp_radius"].get<double>();
      if (!(r > 0)) throw InputError(file, "clamp_radius must be positive");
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
          const double radius = j.value("pin_radius", 0.015);
          for (int i = 0; i < s.rest.rows(); ++i)
            if ((Eigen::Vector2d(s.rest(i, 0), s.rest(i, 2)) - corner).norm() <= radius) s.pinned.push_back(i);
          if (++corners_done == j.value("pin_count", 4)) break;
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
