#pragma once
/// \file scene.hpp
/// General simulation scenes (`vfit sim SCENE.json`): a cloth (an OBJ, or a generated rectangle
/// or disc), static obstacles (sphere, box, mesh), pinned vertices, a fabric, gravity and a
/// duration. The validation scenes (free fall, pinned sheet, sphere drop, Cusick drape test)
/// are such files.
///
/// ```json
/// {"cloth": {"type": "rectangle", "size": [0.5, 0.5], "edge_length": 0.02, "height": 1.0},
///  "fabric": "cotton_jersey",
///  "obstacles": [{"type": "sphere", "centre": [0, 0.6, 0], "radius": 0.2}],
///  "pin": "corners" | [vertex, …], "clamp_radius": 0.09, "pin_count": 2, "pin_radius": 0.015, "gravity": [0, -9.81, 0],
///  "duration": 3.0, "stop_at_rest": true, "rest_speed": 0.001, "dt": 0.0333, "thickness": 0.003,
///  "damping": 0.5, "friction": 0.5, "solver": "cholmod" | "pcg",
///  "perturbation": {"amplitude": 0.001, "seed": 1}}
/// ```
/// Generated cloths lie horizontally (in the x–z plane) at `height`, centred on x = z = 0, their
/// warp along −z (the rectangle's `size[1]` side); `"grain": [x, y, z]` sets another warp
/// direction (projected onto each face; an OBJ cloth's default is +z);
/// `"type": "disc"` takes `"radius"`; `"type": "obj"` takes `"file"` (its positions are the rest
/// shape and the start). `perturbation` jitters the start heights uniformly within ±amplitude
/// (seeded): the imperfections that let a flat specimen choose its folds. `clamp_radius` holds
/// every vertex within that horizontal distance of the cloth's centre (Cusick's top disc). Lengths in m, time in s.
#include "vfit/sim/cloth_sim.hpp"
#include "vfit/sim/sim_loop.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>

namespace vfit::sim {

struct Scene {
  RowMatrixX3d rest;   ///< rest shape (m)
  RowMatrixX3d start;  ///< initial positions (m)
  RowMatrixX3i faces;
  RowMatrixX3d grain;  ///< #F×3 warp direction per face in rest space (grain_field)
  Fabric fabric;
  std::vector<std::unique_ptr<Collider>> obstacles;
  std::vector<int> pinned;
  SimOptions options;
  RestRule rule;
  bool stop_at_rest = true;
};

/// Throws InputError naming the file and key for a malformed scene.
Scene load_scene(const std::filesystem::path& file);
/// The same from a parsed document; `file` names it in messages and anchors relative paths
/// (e.g. a scene file read and then varied, as bench_cusick varies the edge length).
Scene scene_from_json(const nlohmann::json& doc, const std::filesystem::path& file);
/// The scene's simulator: its cloth model (rest shape, grain, fabric), start, obstacles (`scene`
/// must outlive it) and pinned vertices.
std::unique_ptr<ClothSimulator> make_simulator(const Scene& scene);
/// The rest rule the scene runs under: its own, with the rest test off when it runs its whole
/// duration (`"stop_at_rest": false`).
RestRule run_rule(const Scene& scene);
/// A horizontal rectangle (w along x, d along z) or disc meshed with CGAL at `edge_length`.
void make_rectangle(double w, double d, double edge_length, RowMatrixX3d& V, RowMatrixX3i& F);
void make_disc(double radius, double edge_length, RowMatrixX3d& V, RowMatrixX3i& F);
/// A closed vertical cylinder (axis +y) of `radius` whose top cap is centred at `top`, `height`
/// tall, as a 128-gon prism (the Cusick support).
TriMesh make_cylinder(const Eigen::Vector3d& top, double radius, double height);

}  // namespace vfit::sim
