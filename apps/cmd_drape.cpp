// `vfit drape`: physically based drape of one garment size on one body.
#include "commands.hpp"

#include "body_output.hpp"
#include "frame_writer.hpp"

#include "vfit/core/atomic_file.hpp"
#include "vfit/body/body_model.hpp"
#include "vfit/body/body_shape.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/mesh_io.hpp"
#include "vfit/core/progress.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/render/renderer.hpp"
#include "vfit/sim/continuation.hpp"
#include "vfit/sim/drape.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>

namespace vfit::app {


void add_drape_command(CLI::App& app) {
  struct Args {
    std::string pattern, size, body, output, frames, png, from;
    double edge_cm = 0, damping = sim::DrapeOptions{}.damping, max_drape = sim::DrapeOptions{}.rest.max_time;
    double coarse_cm = 100 * sim::DrapeOptions{}.coarse_edge;
    bool quiet = false;
    std::string integrator = "newton";
    bool transfer = false, self_contact = false, crossing_filter = false, direct_solve = false, coulomb_friction = false, fine_damper = false, no_untangle = false;
    double untangle_relax = sim::DrapeOptions{}.untangle_relax_time;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("drape", "Sew and drape one garment size on one body (physically based simulation).");
  cmd->footer(
      "Example: vfit drape --pattern patterns/tshirt.json --size M --body out/bodies/body_030.obj --edge-cm 3 \\\n"
      "             -o drape.ply --png drape.png\n"
      "At the default (full) resolution the garment is sewn and draped meshed at --coarse-cm, then relaxed at\n"
      "full resolution: about 13 s for the T-shirt XL (35k vertices), 6 s for the dress M; --edge-cm 3 takes 2-5 s.\n"
      "Frames (--frames) of the coarse phases have the coarse mesh.");
  cmd->add_option("--pattern", a->pattern, "pattern file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--size", a->size, "garment size (default: the file's default)");
  cmd->add_option("--body", a->body, "body mesh written by vfit body / vfit bodies (with its .json sidecar)")->required();
  cmd->add_option("-o,--output", a->output, "draped garment (.ply, .obj, .glb)")->required();
  cmd->add_option("--edge-cm", a->edge_cm, "mesh resolution in cm (default: the pattern's)")->check(in_range(0.2, 20.0));
  cmd->add_option("--frames", a->frames, "folder for intermediate frames (every 0.1 s)");
  cmd->add_option("--png", a->png, "also render the garment on the body, front and side");
  cmd->add_option("--integrator", a->integrator, "newton (Baraff-Witkin) or projective (local/global, experimental)")
      ->check(CLI::IsMember({"newton", "projective"}))
      ->capture_default_str();
  cmd->add_option("--damping", a->damping, "mass damping while sewing and draping, 1/s")->capture_default_str()->check(in_range(0.0, 1000.0));
  cmd->add_option("--max-drape-s", a->max_drape, "longest draping phase, simulated s")->capture_default_str()->check(in_range(0.1, 100.0));
  cmd->add_option("--coarse-cm", a->coarse_cm,
                  "sew and drape meshed at this edge length first, then relax at the garment's own mesh (0: off; "
                  "used when the coarse mesh has under half the vertices)")
      ->capture_default_str()
      ->check(in_range(0.0, 20.0));
  cmd->add_option("--from", a->from,
                  "continue from this reference drape (a vfit drape output of the same pattern and size; its sidecar names "
                  "its body): the body morphs from the reference's to --body with the cloth in contact, then settles")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--transfer", a->transfer,
                "with --from: start from the reference drape carried with the body (each vertex attached to the reference's skin "
                "and moved with it) instead of morphing the body under it, then settle (ContinuationOptions::transfer)");
  cmd->add_flag("--self-contact", a->self_contact,
                "cloth self-contact after the sewing (vertex-triangle repulsion, 2 mm thickness; sim/self_contact.hpp)");
  cmd->add_flag("--crossing-filter", a->crossing_filter,
                "experimental: after each step, hold back the vertices of triangle pairs that newly cross (SimOptions::crossing_filter; with --self-contact)");
  cmd->add_flag("--coulomb-friction", a->coulomb_friction,
                "Coulomb friction whatever the step (SimOptions::coulomb_friction: each vertex in contact sticks or slides by its solved velocity, the step solved again where that changes); the default's damper holds cloth far past the friction angle at the drapes' steps (bench_friction)");
  cmd->add_flag("--fine-damper-friction", a->fine_damper,
                "the fine relaxation of a coarse-to-fine drape keeps the damper friction of the draping instead of Coulomb friction (DrapeOptions::fine_coulomb_friction); for comparisons with drapes made before stop 39");
  cmd->add_flag("--no-untangle", a->no_untangle,
                "leave a coarse-to-fine drape as the dynamics left it: no untangling of its self-intersections on the garment's own mesh "
                "(DrapeOptions::fine_untangle; sim/untangle.hpp); for comparisons with drapes made before stop 40");
  cmd->add_option("--untangle-relax-s", a->untangle_relax,
                  "simulated s of relaxation with the crossing filter after the untangler moved a coarse-to-fine drape (DrapeOptions::untangle_relax_time; 0: none)")
      ->capture_default_str()->check(in_range(0.0, 10.0));
  cmd->add_flag("--direct-solve", a->direct_solve,
                "the fine relaxation of a coarse-to-fine drape factorises its steps' own matrix instead of their sparser "
                "majorant (DrapeOptions::fine_bending_solve: the same equilibria, a cheaper factorisation); for comparisons");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress bar");
  cmd->callback([a] {
    if (a->transfer && a->from.empty()) throw InputError("--transfer", "needs --from (a reference drape to carry)");
    refuse_overwrite("-o", a->output, {a->pattern, a->body, a->from});
    ensure_parent_dir(a->output);
    if (!a->png.empty()) ensure_parent_dir(a->png);
    if (!a->png.empty()) refuse_overwrite("--png", a->png, {a->pattern, a->body, a->from, a->output});
    const std::string size = a->size.empty() ? patterns::default_size(a->pattern) : a->size;
    const body::Body b = body::read_body(a->body);
    const sim::Garment g = sim::make_garment(a->pattern, size, a->edge_cm / 100.0);
    sim::DrapeOptions opt;
    opt.newton = a->integrator == "newton";
    opt.damping = a->damping;
    opt.rest.max_time = a->max_drape;
    opt.coarse_edge = a->coarse_cm / 100.0;
    opt.sim.self_contact = a->self_contact;
    opt.continuation.transfer = a->transfer;
    opt.sim.crossing_filter = a->crossing_filter;
    opt.sim.coulomb_friction = a->coulomb_friction;
    if (a->fine_damper) opt.fine_coulomb_friction = false;
    if (a->direct_solve) opt.fine_bending_solve = sim::BendingSolve::Direct;
    if (a->no_untangle) opt.fine_untangle = false;
    opt.untangle_relax_time = a->untangle_relax;
    ProgressBar bar("draping", static_cast<long>(1000 * (opt.sew_time + opt.rest.max_time + opt.fine_rest.max_time)), !a->quiet);
    long shown = 0;
    FrameWriter frames(a->frames);
    auto frame = [&](const char* phase, const sim::ClothStepper& s) {
      const long now = static_cast<long>(1000 * s.time());
      char status[96];
      std::snprintf(status, sizeof status, "%s, gap %.1f mm, v %.3f m/s", phase, 1000 * s.max_stitch_gap(), s.max_speed());
      bar.advance(now - shown, status);
      shown = now;
      frames(s);
    };
    sim::DrapeResult r;
    if (a->from.empty()) {
      r = sim::drape(g, body::body_shape(b), opt, frame);
    } else {
      const TriMesh ref_mesh = read_mesh_like(a->from, g.welded_faces, g.welded_vertices(),
                                              "the garment " + g.pattern.garment + " " + size + " at this resolution");
      const auto ref_sidecar = sidecar_path(a->from);
      if (!std::filesystem::exists(ref_sidecar)) throw InputError(a->from, "no sidecar naming its body (write it with vfit drape)");
      const nlohmann::json ref_side = read_json(ref_sidecar);
      if (!ref_side.contains("body")) throw InputError(ref_sidecar, "names no body (write the reference with vfit drape)");
      const body::Body ref_body = body::read_body(ref_side["body"].get<std::string>());
      const sim::DrapeReference ref = sim::reference_from_positions(g, ref_mesh.V, ref_body.skin, opt);
      r = sim::drape_from(g, ref, b.skin, opt, frame);
    }
    bar.finish();
    write_mesh(a->output, r.garment);
    nlohmann::json side = sim::to_json(r);
    side["pattern"] = a->pattern;
    side["size"] = size;
    side["body"] = a->body;
    side["vertices"] = r.garment.num_vertices();
    side["fabric"] = g.fabric.name;
    side["seed"] = nullptr;  // deterministic: no random numbers
    side["mode"] = a->from.empty() ? "from_scratch" : "continuation";
    if (!a->from.empty()) side["reference"] = a->from;
    side["options"] = sim::to_json(opt);
    write_sidecar(a->output, side);
    std::printf("%s %s on %s: %d vertices; ", g.pattern.garment.c_str(), size.c_str(), a->body.c_str(), r.garment.num_vertices());
    if (r.coarse_vertices > 0) std::printf("sewn and draped at %d vertices, ", r.coarse_vertices);
    std::printf("%s %.2f s (%s), %s %.2f s simulated", a->from.empty() ? "sewing" : "morphing", r.sewing.simulated_time, r.seams_closed ? "seams closed" : "SEAMS OPEN",
                a->from.empty() ? "draping" : "settling", r.draping.simulated_time);
    if (r.coarse_vertices > 0) std::printf(", fine relaxation %.2f s", r.fine.simulated_time);
    std::printf(" (%s); %d steps, %.1f s wall\n", r.converged ? "at rest" : "not converged",
                r.sewing.steps + r.draping.steps + r.fine.steps, r.wall_time);
    std::printf("max seam gap %.2f mm, %d penetrating vertices, strain max %.1f%% mean %.2f%%\n", 1000 * r.max_seam_gap,
                r.penetrations, 100 * r.max_strain, 100 * r.mean_strain);
    if (!a->png.empty()) {
      write_fit_png(a->png, b.skin, r.garment);
      std::printf("wrote %s\n", a->png.c_str());
    }
    std::printf("wrote %s\n", a->output.c_str());
  });
}

}  // namespace vfit::app
