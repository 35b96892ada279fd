#include "vfit/core/body_shape.hpp"

#include "vfit/core/error.hpp"

namespace vfit {

const Eigen::Vector3d& BodyShape::landmark(const std::string& name) const {
  const auto it = landmarks.find(name);
  if (it != landmarks.end()) return it->second;
  std::string have;
  for (const auto& [n, p] : landmarks) have += (have.empty() ? "" : ", ") + n;
  throw Error("the body has no landmark '" + name + "' (it has: " + (have.empty() ? "none" : have) + ")");
}

const std::vector<std::string>& landmark_names() {
  static const std::vector<std::string> names = {"neck",  "shoulder_l", "shoulder_r", "elbow_l", "elbow_r", "hip_l",
                                                 "hip_r", "knee_l",     "knee_r",     "waist",   "hips"};
  return names;
}

BodyShape translated(BodyShape body, const Eigen::Vector3d& d) {
  body.skin.V.rowwise() += d.transpose();
  for (auto& [name, p] : body.landmarks) p += d;
  return body;
}

}  // namespace vfit
