#include "vfit/fit/garment_fit.hpp"

#include "vfit/core/error.hpp"
#include "vfit/fit/body_curvature.hpp"
#include "vfit/fit/strain.hpp"

#include <algorithm>
#include <cmath>

namespace vfit::fit {

const char* to_string(FitRegion r) {
  switch (r) {
    case FitRegion::Bust: return "bust";
    case FitRegion::Waist: return "waist";
    case FitRegion::Hips: return "hips";
    case FitRegion::Shoulders: return "shoulders";
    case FitRegion::UpperArms: return "upper_arms";
    case FitRegion::Hem: return "hem";
  }
  return "?";
}

const char* title(FitRegion r) {
  switch (r) {
    case FitRegion::Bust: return "Bust";
    case FitRegion::Waist: return "Waist";
    case FitRegion::Hips: return "Hips";
    case FitRegion::Shoulders: return "Shoulders";
    case FitRegion::UpperArms: return "Upper arms";
    case FitRegion::Hem: return "Hem";
  }
  return "?";
}

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

double maximum(const std::vector<double>& v) { return v.empty() ? 0 : *std::max_element(v.begin(), v.end()); }

}  // namespace

FitMeasurer::FitMeasurer(const RowMatrixX3i& body_faces, FitOptions options) : m_opt(options), m_prox(body_faces) {
  m_body.skin.F = body_faces;
}

FitMeasurer::FitMeasurer(FitBody body, FitOptions options) : FitMeasurer(body.skin.F, options) { set_body(std::move(body)); }

void FitMeasurer::set_body(FitBody body) {
  check_mesh(body.skin, "fit body");
  if (body.skin.F != m_body.skin.F) throw InputError("fit body: another topology than the measurer's");
  if (static_cast<int>(body.region.size()) != body.skin.num_vertices())
    throw InputError("fit body: " + std::to_string(body.region.size()) + " region labels for " +
                     std::to_string(body.skin.num_vertices()) + " vertices");
  if (!body.arm.empty() && static_cast<int>(body.arm.size()) != body.skin.num_vertices())
    throw InputError("fit body: " + std::to_string(body.arm.size()) + " arm flags for " + std::to_string(body.skin.num_vertices()) +
                     " vertices");
  m_body = std::move(body);
  m_prox.set_body(m_body.skin.V);
  // The skin split into the arms and the rest, each its own surface (built once per split).
  if (m_body.arm != m_arm || !m_torso.prox) {
    m_arm = m_body.arm;
    auto build = [&](bool arms) {
      Part part;
      std::vector<int> to_part(m_body.skin.num_vertices(), -1);
      std::vector<Eigen::RowVector3i> faces;
      for (Eigen::Index f = 0; f < m_body.skin.F.rows(); ++f) {
        bool in = true;
        for (int k = 0; k < 3; ++k) {
          const bool is_arm = !m_arm.empty() && m_arm[m_body.skin.F(f, k)];
          in = in && is_arm == arms;
        }
        if (!in) continue;
        Eigen::RowVector3i t;
        for (int k = 0; k < 3; ++k) {
          int& v = to_part[m_body.skin.F(f, k)];
          if (v < 0) {
            v = static_cast<int>(part.to_body.size());
            part.to_body.push_back(m_body.skin.F(f, k));
          }
          t[k] = v;
        }
        faces.push_back(t);
      }
      if (faces.empty()) return part;
      RowMatrixX3i F(faces.size(), 3);
      for (size_t k = 0; k < faces.size(); ++k) F.row(k) = faces[k];
      // The cut: part vertices that have skin neighbours outside the part.
      part.cut.assign(part.to_body.size(), 0);
      const auto& adj = m_prox.vertex_neighbours();
      for (size_t k = 0; k < part.to_body.size(); ++k)
        for (int w : adj[part.to_body[k]])
          if (to_part[w] < 0) part.cut[k] = 1;
      part.prox = std::make_unique<refine::BodyProximity>(F);
      return part;
    };
    m_torso = build(false);
    m_arms = build(true);
    if (!m_torso.prox) throw InputError("fit body: no skin outside the arms");
  }
  // Each part's surface is the skin's own restricted to it (its normals and cull radii are the
  // skin's: a part vertex off the cut has all its faces in the part, and the ones on the cut are
  // measured against the whole skin).
  const refine::BodySurface& whole = *m_prox.body();
  for (Part* part : {&m_torso, &m_arms}) {
    if (!part->prox) continue;
    auto s = std::make_shared<refine::BodySurface>();
    const auto n = static_cast<Eigen::Index>(part->to_body.size());
    s->V.resize(n, 3);
    s->N.resize(n, 3);
    s->radius.resize(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const int b = part->to_body[k];
      s->V.row(k) = whole.V.row(b);
      s->N.row(k) = whole.N.row(b);
      s->radius[k] = whole.radius[b];
    }
    part->prox->set_body(std::move(s));
  }
  m_curvature.resize(m_body.skin.num_vertices());
  m_has_curvature.assign(m_body.skin.num_vertices(), 0);  // a new body: its curvature is estimated afresh
}

GarmentFit FitMeasurer::measure(const RowMatrixX3d& X, const RowMatrixX3i& F, const GarmentRest& rest, MeasureHints* hints) {
  return measure(X, X, F, rest, hints);
}

GarmentFit FitMeasurer::measure(const RowMatrixX3d& X, const RowMatrixX3d& Xs, const RowMatrixX3i& F, const GarmentRest& rest,
                                MeasureHints* hints) {
  const int nv = static_cast<int>(X.rows());
  if (m_body.region.empty()) throw Error("fit measurer: no body set");
  if (rest.empty()) throw InputError("the garment has no rest shape (a rule of version 1 or 2: train it again with this vfit)");
  rest.validate(static_cast<int>(F.rows()), nv, "garment");
  check_mesh(TriMesh{X, F}, "garment positions");
  if (Xs.rows() != X.rows()) throw InputError("garment positions for the strain: another vertex count");
  check_finite(Xs, "garment positions for the strain");

  GarmentFit out;
  // Ease: sleeve vertices against the arms, the others against the rest of the skin.
  Eigen::VectorXd distance(nv);
  std::vector<int> nearest(nv, -1), seed(nv, -1);
  for (bool sleeves : {false, true}) {
    Part& part = sleeves && m_arms.prox ? m_arms : m_torso;
    std::vector<int> rows;
    for (int i = 0; i < nv; ++i)
      if (on_sleeve(rest.feature[i]) == sleeves) rows.push_back(i);
    if (rows.empty()) continue;
    RowMatrixX3d Y(rows.size(), 3);
    for (size_t k = 0; k < rows.size(); ++k) Y.row(k) = X.row(rows[k]);
    std::vector<int>* kept = hints ? (&part == &m_arms ? &hints->arms : &hints->torso) : nullptr;
    if (kept && kept->size() == rows.size())
      part.prox->set_hints(*kept);
    else
      part.prox->reset();
    const refine::Proximity p = part.prox->query(Y, std::numeric_limits<double>::infinity());
    if (kept) *kept = part.prox->hints();
    for (size_t k = 0; k < rows.size(); ++k) {
      const int v = part.prox->nearest_vertex(static_cast<int>(k));
      distance[rows[k]] = p.distance[k];
      nearest[rows[k]] = part.to_body[v];
      if (part.cut[v]) {
        seed[rows[k]] = part.to_body[v];
        nearest[rows[k]] = -1;  // measured against the whole skin below, from there
      }
    }
  }
  std::vector<int> whole, whole_seeds;
  for (int i = 0; i < nv; ++i)
    if (nearest[i] < 0) {
      whole.push_back(i);
      whole_seeds.push_back(seed[i]);
    }
  if (!whole.empty()) {
    RowMatrixX3d Y(whole.size(), 3);
    for (size_t k = 0; k < whole.size(); ++k) Y.row(k) = X.row(whole[k]);
    m_prox.set_hints(std::move(whole_seeds));
    const refine::Proximity p = m_prox.query(Y, std::numeric_limits<double>::infinity());
    for (size_t k = 0; k < whole.size(); ++k) {
      distance[whole[k]] = p.distance[k];
      nearest[whole[k]] = m_prox.nearest_vertex(static_cast<int>(k));
    }
  }
  out.ease_mm = 1000 * distance;
  std::vector<int> region(nv, -1);
  for (int i = 0; i < nv; ++i) {
    region[i] = rest.feature[i] == static_cast<int>(GarmentFeature::Hem) ? static_cast<int>(FitRegion::Hem) : m_body.region[nearest[i]];
    // The upper arms are measured on sleeves only: a body panel's armhole rim, nearest to the arm
    // skin across the cut, belongs to the shoulders (else a sleeveless dress got an "upper arms"
    // region of a few rim vertices, whose girth stretch decided its size).
    if (region[i] == static_cast<int>(FitRegion::UpperArms) && !on_sleeve(rest.feature[i]))
      region[i] = static_cast<int>(FitRegion::Shoulders);
  }

  const FaceStrain s = face_strain(Xs, F, rest);
  out.stretch_pct = 100 * to_vertices(F, nv, s.stretch(), s.area);

  // Pressure at contact vertices: the vertex's area-weighted tension tensor against the body's curvature.
  std::vector<Eigen::Matrix3d> S(nv, Eigen::Matrix3d::Zero());
  std::vector<double> w(nv, 0.0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      S[F(f, k)] += s.area[f] * s.tension[f];
      w[F(f, k)] += s.area[f];
    }
  out.pressure_kpa = Eigen::VectorXd::Zero(nv);
  const RowMatrixX3d& N = m_prox.body_normals();
  for (int i = 0; i < nv; ++i) {
    if (!(distance[i] < m_opt.contact_gap) || w[i] <= 0) continue;
    const int b = nearest[i];
    if (!m_has_curvature[b]) {
      m_curvature[b] = curvature_tensor(m_body.skin.V, N, m_prox.vertex_neighbours(), b);
      m_has_curvature[b] = 1;
    }
    const double p = (S[i] / w[i]).cwiseProduct(m_curvature[b]).sum();  // Pa
    out.pressure_kpa[i] = std::max(p, 0.0) / 1000;
  }

  // Per region.
  for (int r = 0; r < kFitRegions; ++r) {
    std::vector<double> ease, pressure, stretch, warp, weft, shear;
    double stretch_area = 0, weft_area = 0, area = 0;
    int contact = 0;
    for (int i = 0; i < nv; ++i) {
      if (region[i] != r) continue;
      ease.push_back(out.ease_mm[i]);
      if (distance[i] < m_opt.contact_gap) {
        ++contact;
        pressure.push_back(out.pressure_kpa[i]);
      }
    }
    if (static_cast<int>(ease.size()) < m_opt.min_region_vertices) continue;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const int in = (region[F(f, 0)] == r) + (region[F(f, 1)] == r) + (region[F(f, 2)] == r);
      if (in < 2) continue;
      stretch.push_back(100 * std::max(s.warp[f], s.weft[f]));
      stretch_area += s.area[f] * stretch.back();
      weft_area += s.area[f] * 100 * std::max(s.weft[f], 0.0);  // compressed cloth buckles: no girth stretch
      area += s.area[f];
      warp.push_back(100 * s.warp[f]);
      weft.push_back(100 * s.weft[f]);
      shear.push_back(100 * std::abs(s.shear[f]));
    }
    RegionFit rf;
    rf.vertices = static_cast<int>(ease.size());
    double sum = 0;
    for (double e : ease) sum += e;
    rf.ease_mean_mm = sum / ease.size();
    rf.ease_min_mm = *std::min_element(ease.begin(), ease.end());
    rf.stretch_mean_pct = area > 0 ? stretch_area / area : 0.0;
    rf.weft_mean_pct = area > 0 ? weft_area / area : 0.0;
    rf.stretch_p95_pct = percentile(stretch, 0.95);
    rf.stretch_max_pct = maximum(stretch);
    rf.warp_p95_pct = percentile(warp, 0.95);
    rf.weft_p95_pct = percentile(weft, 0.95);
    rf.shear_p95_pct = percentile(shear, 0.95);
    rf.contact_fraction = double(contact) / ease.size();
    double psum = 0;
    for (double p : pressure) psum += p;
    rf.pressure_mean_kpa = pressure.empty() ? 0.0 : psum / pressure.size();
    rf.pressure_p95_kpa = percentile(pressure, 0.95);
    rf.pressure_max_kpa = maximum(pressure);
    out.regions[r] = rf;
  }

  // Lengths.
  double hem = 0;
  int nhem = 0;
  Eigen::Vector3d sleeve[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  int nsleeve[2] = {0, 0};
  for (int i = 0; i < nv; ++i) {
    const int f = rest.feature[i];
    if (f == static_cast<int>(GarmentFeature::Hem)) {
      hem += X(i, 1);
      ++nhem;
    } else if (f == static_cast<int>(GarmentFeature::SleeveEndLeft) || f == static_cast<int>(GarmentFeature::SleeveEndRight)) {
      const int side = f == static_cast<int>(GarmentFeature::SleeveEndLeft) ? 0 : 1;
      sleeve[side] += X.row(i).transpose();
      ++nsleeve[side];
    }
  }
  if (nhem > 0) {
    out.length.hem_height_m = hem / nhem;
    out.length.hem_below_hips_cm = 100 * (m_body.hips_level - out.length.hem_height_m);
    out.length.hem_below_knee_cm = 100 * (m_body.knee_level - out.length.hem_height_m);
  }
  for (int side = 0; side < 2; ++side) {
    if (nsleeve[side] == 0) continue;
    const Eigen::Vector3d c = sleeve[side] / nsleeve[side];
    const Eigen::Vector3d bone = m_body.elbow[side] - m_body.shoulder[side];
    const double t = (c - m_body.shoulder[side]).dot(bone) / bone.squaredNorm();
    out.length.sleeve_above_elbow_cm[side] = 100 * (1 - t) * bone.norm();
  }
  return out;
}

}  // namespace vfit::fit
