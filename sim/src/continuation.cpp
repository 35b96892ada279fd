#include "vfit/sim/continuation.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/mesh.hpp"
#include "vfit/sim/garment_upsampling.hpp"
#include "vfit/sim/sewn_model.hpp"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>

namespace vfit::sim {

namespace {
using Clock = std::chrono::steady_clock;

/// Steps `sim` for `time` seconds (a fixed span, whatever the motion), then, only if the rest
/// rule does not hold over its last window, on under `rule` until it does or rule.max_time.
RunStats settle(ClothStepper& sim, double time, const RestRule& rule,
                const std::function<bool(const ClothStepper&)>& frame) {
  RestRule fixed = rule;
  fixed.rest_speed = -1;  // never stops early: the span is part of the fixed schedule
  fixed.max_time = time - 1e-9;
  RunStats s = run_to_rest(sim, fixed, frame);
  s.converged = s.window_speed < rule.rest_speed;
  if (s.converged) return s;
  RestRule more = rule;
  more.max_time = std::max(0.0, rule.max_time - s.simulated_time);
  const RunStats m = run_to_rest(sim, more, frame);
  s.converged = m.converged;
  s.window_speed = m.window_speed;
  s.steps += m.steps;
  s.rollbacks += m.rollbacks;
  s.simulated_time += m.simulated_time;
  s.wall_time += m.wall_time;
  s.max_speed = m.max_speed;
  s.median_speed = m.median_speed;
  s.p99_speed = m.p99_speed;
  s.timers.assembly += m.timers.assembly;
  s.timers.factorization += m.timers.factorization;
  s.timers.solve += m.timers.solve;
  s.timers.collision += m.timers.collision;
  return s;
}

}  // namespace

SimOptions continued_stepper_options(const DrapeOptions& opt, const Fabric& fabric) {
  SimOptions so = opt.sim;
  so.damping = opt.damping;
  so.friction = fabric.friction;
  so.contact_ramp = opt.continuation.contact_ramp;
  so.edge_contact = opt.continuation.edge_contact;
  so.body_point_contact = opt.continuation.body_point_contact;
  so.contact_rate = std::max(opt.sim.contact_rate, opt.continuation.contact_rate);  // the fine relaxation has its own, stiffer
  return so;
}

RowMatrixX3d transfer_drape(const RowMatrixX3d& garment, const TriMesh& from, const RowMatrixX3d& to) {
  if (to.rows() != from.V.rows()) throw Error("transfer_drape: the target skin has another vertex count than the reference skin");
  const MeshCollider reference(from);
  const auto& neighbours = reference.vertex_neighbours();
  const RowMatrixX3d n_from = vertex_normals(from.V, from.F), n_to = vertex_normals(to, from.F);
  // Each skin vertex's frame on a skin (its normal, and the direction to its first neighbour by
  // index, made tangent; chosen by index, not by geometry, so that no tie between neighbours can
  // flip it), and the rotation from the reference's frame to the target's.
  auto frame = [&](const RowMatrixX3d& V, const RowMatrixX3d& N, int v) {
    const Eigen::Vector3d n = N.row(v).transpose().normalized();
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    for (int w : neighbours[static_cast<std::size_t>(v)]) {
      Eigen::Vector3d d = (V.row(w) - V.row(v)).transpose();
      const double l = d.norm();
      d -= d.dot(n) * n;
      if (d.norm() > 0.1 * l) {
        t = d;
        break;
      }
    }
    if (!(t.squaredNorm() > 0)) t = n.unitOrthogonal();
    t.normalize();
    Eigen::Matrix3d m;
    m.col(0) = t;
    m.col(1) = n.cross(t);
    m.col(2) = n;
    return m;
  };
  std::vector<Eigen::Matrix3d> rotation(static_cast<std::size_t>(from.V.rows()));
  for (Eigen::Index v = 0; v < from.V.rows(); ++v)
    rotation[static_cast<std::size_t>(v)] = frame(to, n_to, static_cast<int>(v)) * frame(from.V, n_from, static_cast<int>(v)).transpose();
  RowMatrixX3d out(garment.rows(), 3);
  for (Eigen::Index i = 0; i < garment.rows(); ++i) {
    const Eigen::Vector3d p = garment.row(i).transpose();
    Contact c;
    reference.query(p, std::numeric_limits<double>::infinity(), c);
    const int f = c.face;
    const Eigen::Vector3d a = from.V.row(from.F(f, 0)).transpose(), b = from.V.row(from.F(f, 1)).transpose(),
                          d = from.V.row(from.F(f, 2)).transpose();
    // Barycentric weights of the closest point q on (a, b, d).
    const Eigen::Vector3d v0 = b - a, v1 = d - a, v2 = c.point - a;
    const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
    const double den = d00 * d11 - d01 * d01;
    const double wb = (d11 * d20 - d01 * d21) / den, wd = (d00 * d21 - d01 * d20) / den, wa = 1 - wb - wd;
    const double w[3] = {wa, wb, wd};
    Eigen::Vector3d base = Eigen::Vector3d::Zero();
    Eigen::Matrix3d turn = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const int v = from.F(f, k);
      base += w[k] * to.row(v).transpose();
      turn += w[k] * rotation[static_cast<std::size_t>(v)];
    }
    out.row(i) = (base + turn * (p - c.point)).transpose();
  }
  return out;
}


Garment continued_garment(const Garment& g, const DrapeOptions& opt) {
  auto coarse = coarse_garment(g, opt);
  return coarse ? std::move(*coarse) : g;
}

DrapeReference make_drape_reference(const Garment& g, const BodyShape& reference_body, const DrapeOptions& opt) {
  DrapeOptions copt = opt;
  copt.coarse_edge = 0;
  // The reference is draped once per garment size and must be at rest: it may settle for up to
  // 60 s simulated (the 3 cm T-shirt XL on the default body creeps at 1.8 mm/s after 20 s and
  // rests at 22 s). A drape at rest sooner stops there, so the longer limit changes no reference
  // that the usual one already accepted.
  copt.rest.max_time = std::max(opt.rest.max_time, 60.0);
  DrapeReference ref;
  ref.continued = continued_garment(g, opt);
  ref.drape = drape(ref.continued, reference_body, copt);
  if (!ref.drape.seams_closed || !ref.drape.converged || ref.drape.penetrations > 0 || !ref.drape.garment.V.allFinite())
    throw Error("reference drape of " + g.pattern.garment + " on the reference body is not usable (seams " +
                (ref.drape.seams_closed ? "closed" : "open") + ", " + (ref.drape.converged ? "at rest" : "not at rest") +
                ", " + std::to_string(ref.drape.penetrations) + " vertices inside)");
  ref.body = reference_body.skin;
  ref.garment = ref.drape.garment.V;
  return ref;
}

DrapeReference reference_from_positions(const Garment& g, const RowMatrixX3d& X, const TriMesh& body,
                                        const DrapeOptions& opt) {
  DrapeReference ref;
  ref.body = body;
  ref.continued = continued_garment(g, opt);
  const Garment& c = ref.continued;
  if (X.rows() == c.welded_vertices()) {
    ref.garment = X;
  } else if (X.rows() == g.welded_vertices()) {
    // Least squares: the coarse positions whose barycentric carry is closest to X.
    const Eigen::SparseMatrix<double> U = welded_upsampling_matrix(c, g);
    const Eigen::SparseMatrix<double> UtU = U.transpose() * U;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(UtU);
    if (ldlt.info() != Eigen::Success) throw Error("reference drape: cannot carry it to the coarse mesh");
    ref.garment = ldlt.solve(RowMatrixX3d(U.transpose() * X));
  } else {
    throw Error("reference drape has " + std::to_string(X.rows()) + " vertices; the welded garment has " +
                std::to_string(g.welded_vertices()) + " (" + std::to_string(c.welded_vertices()) + " at the continued mesh)");
  }
  check_finite(ref.garment, "reference drape");
  return ref;
}

DrapeResult drape_from(const Garment& g, const DrapeReference& ref, const TriMesh& target, const DrapeOptions& opt,
                       const std::function<void(const char*, const ClothStepper&)>& frame) {
  const auto t0 = Clock::now();
  const Garment& c = ref.continued;
  if (ref.garment.rows() != c.welded_vertices())
    throw Error("reference drape has " + std::to_string(ref.garment.rows()) + " vertices; the continued (welded) garment " +
                std::to_string(c.welded_vertices()));
  if (ref.body.V.rows() != target.V.rows() || ref.body.F.rows() != target.F.rows())
    throw Error("reference body and target body have different topologies");
  const bool coarse_to_fine = c.rest.rows() != g.rest.rows();
  if (c.pattern.garment != g.pattern.garment || (!coarse_to_fine && c.faces != g.faces))
    throw Error("reference drape is of another garment or meshing than " + g.pattern.garment);
  DrapeResult r;
  r.seams_closed = true;  // continued on the sewn model: seams are merged vertices
  r.coarse_vertices = coarse_to_fine ? static_cast<int>(c.rest.rows()) : 0;

  // The simulation runs in the target's centroid frame, the reference centred on its own body's
  // centroid: the morph carries shape only, and a shifted body gets the same drape, shifted.
  const Eigen::RowVector3d centre = target.V.colwise().mean(), ref_centre = ref.body.V.colwise().mean();
  const RowMatrixX3d ref_body = ref.body.V.rowwise() - ref_centre, ref_garment = ref.garment.rowwise() - ref_centre;
  const TriMesh target_skin{target.V.rowwise() - centre, target.F};
  // Morph the body from the reference to the target with the cloth in contact.
  const ClothModel model = make_cloth_model(c.rest, c.faces, c.grain, c.fabric, c.stitches, opt.stitch_stiffness);
  const SewnModel sewn = sew_model(model, c.rest, c.fabric);
  auto collider = std::make_unique<MeshCollider>(TriMesh{ref_body, target.F});
  if (sewn.welding.count != c.welded_vertices() || sewn.welding.of != c.welding.of)
    throw Error("internal: the sewn model's welding differs from the garment's");
  const bool transfer = opt.continuation.transfer;
  if (transfer) collider = std::make_unique<MeshCollider>(target_skin, *collider);
  ClothSimulator sim(sewn.model, transfer ? transfer_drape(ref_garment, TriMesh{ref_body, target.F}, target_skin.V) : ref_garment,
                     {collider.get()}, continued_stepper_options(opt, c.fabric));
  const auto t_morph = Clock::now();
  const int stages = transfer ? 0 : std::max(1, opt.continuation.stages);
  for (int k = 1; k <= stages; ++k) {
    const double t = static_cast<double>(k) / stages;
    // Each stage's body has the same topology: its collider shares the last one's adjacency.
    auto next = k == stages ? std::make_unique<MeshCollider>(target_skin, *collider)
                            : std::make_unique<MeshCollider>(TriMesh{(1 - t) * ref_body + t * target_skin.V, target.F}, *collider);
    sim.set_colliders({next.get()});
    collider = std::move(next);
    for (int s = 0; s < opt.continuation.steps_per_stage; ++s) {
      sim.step();
      if (frame) frame("morphing", sim);
    }
  }
  r.sewing.steps = sim.steps();  // the morph takes the place of sewing in the statistics
  r.sewing.simulated_time = sim.time();
  r.sewing.wall_time = std::chrono::duration<double>(Clock::now() - t_morph).count();
  r.sewing.rollbacks = sim.rollbacks();
  r.sewing.timers = sim.timers();  // the simulator's timers start at the morph
  r.draping = settle(sim, opt.continuation.settle_time, opt.rest, [&](const ClothStepper& s) {
    if (frame) frame("settling", s);
    return true;
  });
  r.converged = r.draping.converged;
  // Statistics in the centroid frame (the last collider is the centred target), then back.
  auto finish = [&](const RowMatrixX3d& X, const ClothStepper& s) {
    finish_drape(r, g, X, s, *collider);
    r.garment.V.rowwise() += centre;
  };
  if (!coarse_to_fine) finish_at_rest(r, sim, continued_stepper_options(opt, c.fabric), c.fabric.friction, opt, *collider);
  const RowMatrixX3d X = sewn.scatter(sim.positions());
  if (!coarse_to_fine) {
    finish(X, sim);
    r.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  }
  // Coarse to fine: carry to the garment's own mesh and relax there (fixed span, then the rule).
  const RowMatrixX3d Xf = upsample(upsampling_matrix(c, g), X);
  const ClothModel fmodel = make_cloth_model(g.rest, g.faces, g.grain, g.fabric, g.stitches, opt.stitch_stiffness);
  const SewnModel fsewn = sew_model(fmodel, g.rest, g.fabric);
  const DrapeOptions fopt = fine_relaxation_options(opt);
  ClothSimulator fine(fsewn.model, fsewn.gather(Xf), {collider.get()}, continued_stepper_options(fopt, g.fabric));
  r.untangle_carried = untangle_state(fine, opt, *collider);
  r.fine = settle(fine, opt.continuation.fine_settle_time, opt.fine_rest, [&](const ClothStepper& s) {
    if (frame) frame("fine", s);
    return true;
  });
  r.converged = r.converged && r.fine.converged;
  // The final untangle (and its relaxation) before the residual, which is then of the final state.
  r.untangle_final = untangle_state(fine, opt, *collider);
  const auto relaxed = relax_untangled(r, fine, continued_stepper_options(fopt, g.fabric), *collider, opt, frame);
  ClothStepper& last = relaxed ? static_cast<ClothStepper&>(*relaxed) : fine;
  finish_at_rest(r, last, continued_stepper_options(fopt, g.fabric), g.fabric.friction, opt, *collider);
  finish(fsewn.scatter(last.positions()), last);
  r.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace vfit::sim
