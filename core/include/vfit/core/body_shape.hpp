#pragma once
/// \file body_shape.hpp
/// A body as the simulator sees it: the skin (a closed triangle mesh, metres, +Y up, +Z forward)
/// and named landmarks (points in the same frame). `vfit::sim` takes this, not a body model, so
/// that any body source (vfit's MakeHuman model, a scan with landmarks, a test cylinder) can be
/// dressed; `vfit::body::body_shape` makes one from a vfit body.
///
/// Landmark vocabulary (the names a pattern's placement may use):
/// - `neck`: the neck joint (base of the neck, inside the body);
/// - `shoulder_l`, `shoulder_r`, `elbow_l`, `elbow_r`: arm joint centres (`_l`: the wearer's left, +x);
/// - `hip_l`, `hip_r`, `knee_l`, `knee_r`: leg joint centres;
/// - `waist`, `hips`: the heights at which the waist and hip girths are measured, as points on the
///   body's vertical axis (mid-way between the hip joints in x and z).
#include "vfit/core/mesh.hpp"

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace vfit {

struct BodyShape {
  TriMesh skin;                                       ///< metres
  std::map<std::string, Eigen::Vector3d> landmarks;  ///< metres, names from `landmark_names()`

  /// The landmark `name`; throws Error naming it and the landmarks the body has when it is missing.
  const Eigen::Vector3d& landmark(const std::string& name) const;
};

/// Every landmark name of the vocabulary above, in a fixed order.
const std::vector<std::string>& landmark_names();

/// The same body moved rigidly by `d` (m): skin and landmarks.
BodyShape translated(BodyShape body, const Eigen::Vector3d& d);

}  // namespace vfit
