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
  m_body = std::move(body);
  m_prox.set_body(m_body.skin.V);
  m_curvature.resize(m_body.skin.num_vertices());
  m_has_curvature.assign(m_body.skin.num_vertices(), 0);  // a new body: its curvature is estimated afresh
}

GarmentFit FitMeasurer::measure(const RowMatrixX3d& X, const RowMatrixX3i& F, const GarmentRest& rest) {
  return measure(X, X, F, rest);
}

GarmentFit FitMeasurer::measure(const RowMatrixX3d& X, const RowMatrixX3d& Xs, const RowMatrixX3i& F, const GarmentRest& rest) {
  const int nv = static_cast<int>(X.rows());
  if (m_body.region.empty()) throw Error("fit measurer: no body set");
  if (rest.empty()) throw InputError("the garment has no rest shape (a rule of version 1 or 2: train it again with this vfit)");
  rest.validate(static_cast<int>(F.rows()), nv, "garment");
  check_mesh(TriMesh{X, F}, "garment positions");
  if (Xs.rows() != X.rows()) throw InputError("garment positions for the strain: another vertex count");
  check_finite(Xs, "garment positions for the strain");

  GarmentFit out;
  m_prox.reset();
  const refine::Proximity prox = m_prox.query(X, std::numeric_limits<double>::infinity());
  out.ease_mm = 1000 * prox.distance;
  std::vector<int> region(nv, -1);
  for (int i = 0; i < nv; ++i) {
    region[i] = rest.feature[i] == static_cast<int>(GarmentFeature::Hem) ? static_cast<int>(FitRegion::Hem)
                                                                          : m_body.region[m_prox.nearest_vertex(i)];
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
    if (!(prox.distance[i] < m_opt.contact_gap) || w[i] <= 0) continue;
    const int b = m_prox.nearest_vertex(i);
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
      if (prox.distance[i] < m_opt.contact_gap) {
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
      weft_area += s.area[f] * 100 * s.weft[f];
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
