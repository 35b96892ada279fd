#include "vfit/body/body_shape.hpp"

#include "vfit/body/measurements.hpp"

namespace vfit::body {

BodyShape body_shape(const Body& body, const BodyModel& model) {
  BodyShape s;
  s.skin = body.skin;
  const std::pair<const char*, const char*> joints[] = {
      {"neck", "neck"},       {"shoulder_l", "l-shoulder"}, {"shoulder_r", "r-shoulder"}, {"elbow_l", "l-elbow"},
      {"elbow_r", "r-elbow"}, {"hip_l", "l-upper-leg"},     {"hip_r", "r-upper-leg"},     {"knee_l", "l-knee"},
      {"knee_r", "r-knee"}};
  for (const auto& [landmark, joint] : joints) s.landmarks[landmark] = body.joint(joint);
  const Measurements m = measure(body, model);
  Eigen::Vector3d axis = 0.5 * (s.landmarks.at("hip_l") + s.landmarks.at("hip_r"));
  axis.y() = m.waist_level;
  s.landmarks["waist"] = axis;
  axis.y() = m.hips_level;
  s.landmarks["hips"] = axis;
  return s;
}

}  // namespace vfit::body
