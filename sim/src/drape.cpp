#include "vfit/sim/drape.hpp"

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
  std::unique_ptr<ClothStepper> stepper;
  if (opt.newton) {
    SimOptions so = opt.sim;
    so.damping = opt.damping;
    so.friction = g.fabric.friction;
    stepper = std::make_unique<ClothSimulator>(std::move(model), x0, std::vector<const Collider*>{&collider}, so);
  } else {
    ProjectiveOptions po = opt.projective;
    po.damping = opt.damping;
    po.friction = g.fabric.friction;
    stepper = std::make_unique<ProjectiveClothSimulator>(std::move(model), x0, std::vector<const Collider*>{&collider}, po);
  }
  ClothStepper& sim = *stepper;
  DrapeResult r;
  // Sewing: no gravity, stop when the seams are closed.
  sim.set_gravity_scale(0.0);
  RestRule sew;
  sew.max_time = opt.sew_time;
  sew.rest_speed = -1;  // never "at rest": the frame callback stops the phase
  auto stitch_scale = [](double gap) { return std::clamp(0.25 / std::max(gap, 1e-6), 1.0, 1000.0); };
  sim.set_stitch_scale(stitch_scale(sim.max_stitch_gap()));
  r.sewing = run_to_rest(sim, sew, [&](const ClothStepper& s) {
    if (frame) frame("sewing", s);
    sim.set_stitch_scale(stitch_scale(s.max_stitch_gap()));
    return s.max_stitch_gap() > opt.seam_gap;
  });
  r.seams_closed = sim.max_stitch_gap() <= opt.seam_gap;
  if (r.seams_closed) sim.weld_stitches();
  // Draping under gravity to rest, stitches at full strength.
  sim.set_gravity_scale(1.0);
  sim.set_stitch_scale(stitch_scale(0.0));
  r.draping = run_to_rest(sim, opt.rest, [&](const ClothStepper& s) {
    if (frame) frame("draping", s);
    return true;
  });
  r.converged = r.draping.converged;
  r.garment = TriMesh{sim.positions(), g.faces};
  r.max_seam_gap = sim.max_stitch_gap();
  r.penetrations = count_penetrations(sim.positions(), collider);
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
