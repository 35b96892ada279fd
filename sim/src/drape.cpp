#include "vfit/sim/drape.hpp"

#include "vfit/sim/sewn_model.hpp"

#include <algorithm>
#include <chrono>
#include <memory>

namespace vfit::sim {

int count_penetrations(const RowMatrixX3d& X, const MeshCollider& body) {
  int n = 0;
  for (int i = 0; i < X.rows(); ++i)
    if (body.inside_by_parity(X.row(i).transpose()) && body.winding_number(X.row(i).transpose()) > 0.5) ++n;
  return n;
}

DrapeResult drape(const Garment& g, const body::Body& b, const DrapeOptions& opt,
                  const std::function<void(const char*, const ClothStepper&)>& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  const MeshCollider collider(b.skin);
  const RowMatrixX3d x0 = place_garment(g, b, opt.placement);
  ClothModel model = make_cloth_model(g.rest, g.faces, g.fabric, g.stitches, opt.stitch_stiffness);
  auto make_stepper = [&](ClothModel m, const RowMatrixX3d& x, double friction) -> std::unique_ptr<ClothStepper> {
    if (opt.newton) {
      SimOptions so = opt.sim;
      so.damping = opt.damping;
      so.friction = friction;
      return std::make_unique<ClothSimulator>(std::move(m), x, std::vector<const Collider*>{&collider}, so);
    }
    ProjectiveOptions po = opt.projective;
    po.damping = opt.damping;
    po.friction = friction;
    return std::make_unique<ProjectiveClothSimulator>(std::move(m), x, std::vector<const Collider*>{&collider}, po);
  };
  const SewnModel sewn = sew_model(model, g.rest, g.fabric);
  // Sewing without friction: stitches pull panel edges over the shoulders, and sticking skin
  // would hold them apart (as cloth is slid into place on a dress form before it is pinned).
  std::unique_ptr<ClothStepper> stepper = make_stepper(model, x0, 0.0);
  DrapeResult r;
  // Sewing: no gravity, stop when the seams are closed.
  stepper->set_gravity_scale(0.0);
  RestRule sew;
  sew.max_time = opt.sew_time;
  sew.rest_speed = -1;  // never "at rest": the frame callback stops the phase
  // Stitch stiffness: ×0.25 m / largest gap (wide gaps close gently, the last millimetres
  // quickly), doubled every 0.5 s of sewing (a seam held open by a snug fit still closes),
  // up to ×1000 (×10⁵ with the doubling).
  auto stitch_scale = [](double gap, double t = 0.0) {
    return std::clamp(0.25 / std::max(gap, 1e-6), 1.0, 1000.0) * std::min(100.0, std::exp2(t / 0.5));
  };
  stepper->set_stitch_scale(stitch_scale(stepper->max_stitch_gap()));
  r.sewing = run_to_rest(*stepper, sew, [&](const ClothStepper& s) {
    if (frame) frame("sewing", s);
    stepper->set_stitch_scale(stitch_scale(s.max_stitch_gap(), s.time()));
    return s.max_stitch_gap() > opt.seam_gap;
  });
  r.seams_closed = stepper->max_stitch_gap() <= opt.seam_gap;
  // Draping under gravity to rest, with the fabric's friction: on the sewn model (stitched
  // vertices merged, seams shut exactly) once the seams are closed, else on the stitched one
  // with stitches at full strength.
  {
    const RowMatrixX3d x = r.seams_closed ? sewn.gather(stepper->positions()) : stepper->positions();
    const RowMatrixX3d v = r.seams_closed ? sewn.gather(stepper->velocities()) : stepper->velocities();
    std::unique_ptr<ClothStepper> next = make_stepper(r.seams_closed ? sewn.model : model, x, g.fabric.friction);
    next->set_state(x, v, stepper->time());
    stepper = std::move(next);
  }
  ClothStepper& sim = *stepper;
  sim.set_gravity_scale(1.0);
  sim.set_stitch_scale(stitch_scale(0.0));
  r.draping = run_to_rest(sim, opt.rest, [&](const ClothStepper& s) {
    if (frame) frame("draping", s);
    return true;
  });
  const RowMatrixX3d X = r.seams_closed ? sewn.scatter(sim.positions()) : sim.positions();
  r.converged = r.draping.converged;
  r.garment = TriMesh{X, g.faces};
  r.max_seam_gap = 0;
  for (const auto& [i, j] : g.stitches) r.max_seam_gap = std::max(r.max_seam_gap, (X.row(i) - X.row(j)).norm());
  r.penetrations = count_penetrations(X, collider);
  std::tie(r.max_strain, r.mean_strain) = sim.strain();
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

nlohmann::json to_json(const DrapeResult& r) {
  return {{"converged", r.converged},
          {"seams_closed", r.seams_closed},
          {"max_seam_gap_mm", 1000 * r.max_seam_gap},
          {"penetrations", r.penetrations},
          {"max_strain", r.max_strain},
          {"mean_strain", r.mean_strain},
          {"wall_time_s", r.wall_time},
          {"sewing", to_json(r.sewing)},
          {"draping", to_json(r.draping)}};
}

}  // namespace vfit::sim
