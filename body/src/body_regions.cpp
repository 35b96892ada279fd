#include "vfit/body/body_regions.hpp"

#include <algorithm>
#include <cmath>

namespace vfit::body {

const char* to_string(Region r) {
  switch (r) {
    case Region::Bust: return "bust";
    case Region::Waist: return "waist";
    case Region::Hips: return "hips";
    case Region::Shoulders: return "shoulders";
    case Region::UpperArms: return "upper_arms";
  }
  return "?";
}

std::vector<int> body_regions(const Body& body, const Measurements& m, const BodyModel& model) {
  const auto& parts = model.parts();
  const int n = body.skin.num_vertices();
  std::vector<int> label(n, -1);
  const Eigen::Vector3d sh[2] = {body.joint("l-shoulder"), body.joint("r-shoulder")};
  const Eigen::Vector3d el[2] = {body.joint("l-elbow"), body.joint("r-elbow")};
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = body.skin.V.row(i).transpose();
    const BodyPart part = parts[i];
    const bool torso = part == BodyPart::Torso;
    const bool arm = part == BodyPart::LeftArm || part == BodyPart::RightArm;
    const bool leg = part == BodyPart::LeftLeg || part == BodyPart::RightLeg;
    int r = -1;
    for (int s = 0; s < 2 && r < 0; ++s)
      if ((torso || arm) && (p - sh[s]).norm() < 0.08 && p.y() > sh[s].y() - 0.02) r = static_cast<int>(Region::Shoulders);
    if (r < 0 && arm) {
      const int s = part == BodyPart::LeftArm ? 0 : 1;
      const Eigen::Vector3d bone = el[s] - sh[s];
      const double t = (p - sh[s]).dot(bone) / bone.squaredNorm();
      if (t >= 0.3 && t <= 1.0) r = static_cast<int>(Region::UpperArms);
    }
    if (r < 0 && torso && std::abs(p.y() - m.bust_level) <= 0.04) r = static_cast<int>(Region::Bust);
    if (r < 0 && torso && std::abs(p.y() - m.waist_level) <= 0.04) r = static_cast<int>(Region::Waist);
    if (r < 0 && (torso || leg) && std::abs(p.y() - m.hips_level) <= 0.05) r = static_cast<int>(Region::Hips);
    label[i] = r;
  }
  return label;
}

}  // namespace vfit::body
