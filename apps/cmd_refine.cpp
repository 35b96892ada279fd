// `vfit refine`: DRAPE-style interpenetration removal of a garment against a body.
#include "commands.hpp"

#include "vfit/body/body_model.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/mesh_io.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/refine/refiner.hpp"
#include "vfit/sim/collider.hpp"
#include "vfit/sim/drape.hpp"

#include <cstdio>
#include <memory>

namespace vfit::app {

void add_refine_options(CLI::App& cmd, refine::RefineOptions& o) {
  cmd.add_option("--clearance-mm", o.clearance, "clearance ε kept from the body, mm")
      ->transform(thousandths(0.0, 50.0))
      ->default_str(std::to_string(1000 * o.clearance).substr(0, 3));
  cmd.add_option("--point-clearance-mm", o.point_clearance,
                 "clearance kept by the edge midpoints and face centroids, mm (below the vertices' own: over a convex "
                 "shoulder a straight edge's midpoint lies inside its vertices' offset surface)")
      ->transform(thousandths(0.0, 50.0))
      ->default_str(std::to_string(1000 * o.point_clearance).substr(0, 3));
  cmd.add_option("--w-penetration", o.w_penetration, "weight of the penetration term")->capture_default_str()->check(above(0.0, 1e12));
  cmd.add_option("--w-smoothness", o.w_smoothness, "weight of the smoothness term")->capture_default_str()->check(in_range(0.0, 1e12));
  cmd.add_option("--w-damping", o.w_damping, "weight of the damping term")->capture_default_str()->check(above(0.0, 1e12));
  cmd.add_option("--refine-iterations", o.iterations, "least-squares solves at most")->capture_default_str()->check(in_range(1, 100));
  cmd.add_flag_callback(
      "--vertex-contact-only",
      [&o] {
        o.edge_points = false;
        o.body_points = false;
      },
      "penetration term on the garment vertices only (default: also on every edge midpoint and boundary-edge "
      "eighth, so that no body feature passes between two vertices, and seen from the body)");
  cmd.add_flag("--face-points", o.face_points, "penetration term also on every face centroid");
  cmd.add_flag("!--no-body-points", o.body_points,
               "no contact seen from the body (default: every body vertex is held the edge points' clearance below "
               "the garment's faces, so that no body feature pierces a face between its vertices)");
}

void add_refine_command(CLI::App& app) {
  struct Args {
    std::string body, garment, reference, output;
    refine::RefineOptions opt;
    bool in_place = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("refine", "Move a garment just outside a body, keeping its shape (DRAPE refinement).");
  cmd->footer(
      "Example: vfit refine --body out/bodies/body_038.obj --garment pred.ply -o refined.ply\n"
      "The garment is refined with its own faces and written with them; the body must have the vfit topology.");
  cmd->add_option("--body", a->body, "body mesh (vfit topology)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--garment", a->garment, "garment mesh to refine")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->output, "refined garment")->required();
  cmd->add_flag("--in-place", a->in_place, "allow -o to be the --garment file itself (it is replaced)");
  add_refine_options(*cmd, a->opt);
  cmd->callback([a] {
    refuse_overwrite("-o", a->output, {a->body});
    if (!a->in_place) refuse_overwrite("-o", a->output, {a->garment});
    const TriMesh body = body::read_body_mesh(a->body);
    const TriMesh g = read_mesh(a->garment);
    if (!g.V.allFinite()) throw InputError(a->garment, "non-finite vertex positions");
    refine::Refiner refiner(g.F, body.F, a->opt);
    const auto r = refiner.refine(body.V, g.V);
    const sim::MeshCollider collider(body);
    const int exact_before = sim::count_penetrations(g.V, collider), exact_after = sim::count_penetrations(r.garment, collider);
    write_mesh(a->output, TriMesh{r.garment, g.F});
    write_sidecar(a->output, {{"body", a->body}, {"garment", a->garment}, {"clearance_m", a->opt.clearance},
                              {"w_penetration", a->opt.w_penetration}, {"w_smoothness", a->opt.w_smoothness},
                              {"w_damping", a->opt.w_damping}, {"iterations", a->opt.iterations},
                              {"inside_before", exact_before}, {"inside_after", exact_after}, {"active", r.active},
                              {"solves", r.solves}, {"time_s", r.time}, {"seed", nullptr}});
    std::printf("%d vertices inside the body before, %d after (winding-number test); %d pushed, %d solves, %.2f ms\n",
                exact_before, exact_after, r.active, r.solves, 1000 * r.time);
    std::printf("wrote %s\n", a->output.c_str());
  });
}

}  // namespace vfit::app
