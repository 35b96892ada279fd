#pragma once
/// \file fit_body.hpp
/// The body side of a fit report: the skin, which fit region each skin vertex is in, and the
/// landmarks that garment lengths are measured against. Built from a vfit body by
/// `make_fit_body` (regions of body_regions.hpp), or by hand for a test body (a cylinder).
#include "vfit/body/body_model.hpp"
#include "vfit/body/measurements.hpp"
#include "vfit/core/mesh.hpp"

#include <array>
#include <vector>

namespace vfit::fit {

struct FitBody {
  TriMesh skin;                 ///< m, outward-facing triangles
  std::vector<int> region;      ///< per skin vertex: a body::Region as int, or -1
  std::vector<char> arm;        ///< per skin vertex: 1 on the arms (sleeves are measured against these), or empty: no arms
  double hips_level = 0;        ///< m above the floor (the hip girth level)
  double knee_level = 0;        ///< m above the floor (mean of the knee joints)
  std::array<Eigen::Vector3d, 2> shoulder{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< left, right joint, m
  std::array<Eigen::Vector3d, 2> elbow{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};     ///< left, right joint, m
  body::Measurements measurements;  ///< of the vfit body (zero for a hand-made body)
};

/// Measures the body, labels its regions and takes its landmarks. Throws InputError for a body
/// without joints or that cannot be measured.
FitBody make_fit_body(const body::Body& body, const body::BodyModel& model = body::BodyModel::shipped());
/// The same for a body whose measurements are known (e.g. the achieved ones of a body fitted to
/// a shopper's measurements), which skips measuring it again.
FitBody make_fit_body(const body::Body& body, const body::Measurements& measurements,
                      const body::BodyModel& model = body::BodyModel::shipped());

}  // namespace vfit::fit
