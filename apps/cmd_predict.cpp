// `vfit predict`: a garment size on a body by its learned rule (the fitting service's path).
#include "commands.hpp"

#include "body_output.hpp"

#include "vfit/core/atomic_file.hpp"
#include "vfit/body/body_fit.hpp"
#include "vfit/body/body_model.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/mesh_io.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/learn/rule.hpp"
#include "vfit/refine/refiner.hpp"
#include "vfit/render/renderer.hpp"
#include "vfit/sim/collider.hpp"
#include "vfit/sim/untangle.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

namespace vfit::app {

void add_predict_command(CLI::App& app) {
  struct Args {
    std::string rule, body, output, png;
    MeasurementOptions m;
    bool no_refine = false, untangle = false;
    refine::RefineOptions refine;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("predict", "Predict the draped garment on a body with a learned rule.");
  cmd->footer(
      "Examples:\n"
      "  vfit predict --rule rules/tshirt-XL.rule --body out/bodies/body_038.obj -o garment.ply\n"
      "  vfit predict --rule rules/tshirt-XL.rule --height 1.60 --bust 84 --waist 66 --hips 92 -o garment.ply --png fit.png\n"
      "The body must have the vfit body topology (from vfit body / vfit bodies).");
  cmd->add_option("--rule", a->rule, "rule file (from vfit train)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--body", a->body, "body mesh (vfit topology)");
  add_measurement_options(*cmd, a->m, "body height in metres, instead of --body");
  cmd->add_option("-o,--output", a->output, "predicted garment (.ply, .obj, .glb)")->required();
  cmd->add_option("--png", a->png, "also render garment on body, front and side");
  cmd->add_flag("--no-refine", a->no_refine, "skip the interpenetration removal");
  add_refine_options(*cmd, a->refine);
  cmd->add_flag("--untangle", a->untangle,
                "then move the garment's layers apart where it passes through itself (sim/untangle.hpp: a few vertices by a few "
                "millimetres, kept out of the body; one self-intersection search where it does not cross, about 5 ms at 5 cm and 0.1-0.25 s at full resolution, more where it does)");
  cmd->callback([a] {
    const bool by_measure = a->m.given();
    if (by_measure == !a->body.empty()) throw CLI::ValidationError("body", "give either --body or measurements (--height --bust …)");
    refuse_overwrite("-o", a->output, {a->rule, a->body});
    ensure_parent_dir(a->output);
    if (!a->png.empty()) ensure_parent_dir(a->png);
    if (!a->png.empty()) refuse_overwrite("--png", a->png, {a->rule, a->body, a->output});
    const learn::Rule rule = learn::read_rule(a->rule);
    TriMesh body;
    nlohmann::json side = {{"rule", a->rule}, {"garment", rule.garment}, {"size", rule.size}};
    if (by_measure) {
      const body::FitTargets t = a->m.targets();
      const auto f = body::fit_body(t);
      body = f.body.skin;
      side["measurements_cm"] = {{"height", a->m.height ? *a->m.height * 100 : -1}, {"bust", a->m.bust.value_or(-1)},
                                 {"waist", a->m.waist.value_or(-1)}, {"hips", a->m.hips.value_or(-1)}};
      side["fit_residual_cm"] = 100 * f.max_residual;
    } else {
      body = body::read_body_mesh(a->body);
      side["body"] = a->body;
    }
    const auto t0 = std::chrono::steady_clock::now();
    TriMesh garment{rule.predict(body.V), rule.garment_faces};
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s %s: %d vertices predicted in %.3f ms\n", rule.garment.c_str(), rule.size.c_str(), garment.num_vertices(), 1000 * dt);
    if (!a->no_refine) {
      refine::Refiner refiner(rule.garment_faces, body.F, a->refine);
      const auto r = refiner.refine(body.V, garment.V);
      garment.V = r.garment;
      side["refine"] = {{"inside_before", r.inside_before}, {"inside_after", r.inside_after}, {"active", r.active},
                        {"solves", r.solves}, {"time_s", r.time}, {"clearance_m", a->refine.clearance}};
      std::printf("refined: %d vertices inside the body before, %d after; %d pushed out in %.2f ms\n", r.inside_before,
                  r.inside_after, r.active, 1000 * r.time);
    }
    if (a->untangle) {
      const sim::MeshCollider collider(body);
      const auto t_u = std::chrono::steady_clock::now();
      const sim::UntangleResult u = sim::untangle(garment.V, garment.F, {}, &collider);
      const double du = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_u).count();
      side["untangle"] = {{"pairs_before", u.pairs_before}, {"pairs_after", u.pairs_after}, {"rounds", u.rounds},
                          {"moved_vertices", u.moved_vertices}, {"max_move_mm", 1000 * u.max_move}, {"time_s", du}};
      std::printf("untangled: %d self-intersecting triangle pairs before, %d after; %d vertices moved (at most %.1f mm) in %.1f ms\n",
                  u.pairs_before, u.pairs_after, u.moved_vertices, 1000 * u.max_move, 1000 * du);
    }
    write_mesh(a->output, garment);
    side["prediction_time_s"] = dt;
    side["vertices"] = garment.num_vertices();
    side["seed"] = nullptr;
    write_sidecar(a->output, side);
    if (!a->png.empty()) {
      write_fit_png(a->png, body, garment);
      std::printf("wrote %s\n", a->png.c_str());
    }
    std::printf("wrote %s\n", a->output.c_str());
  });
}

}  // namespace vfit::app
