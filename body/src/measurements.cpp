#include "vfit/body/measurements.hpp"

#include "vfit/body/section.hpp"
#include "vfit/core/error.hpp"

#include <cmath>
#include <functional>

namespace vfit::body {

namespace {

constexpr double kStep = 0.002;  // m between scanned levels

/// Scans levels in [lo, hi] and returns the level maximising `score` (NaN scores are skipped).
double argmax_level(double lo, double hi, const std::function<double(double)>& score) {
  double best_y = std::nan(""), best = -1e30;
  for (double y = lo; y <= hi; y += kStep) {
    const double s = score(y);
    if (std::isfinite(s) && s > best) {
      best = s;
      best_y = y;
    }
  }
  if (!std::isfinite(best_y)) throw InputError("body measurement: no torso section found between heights " +
                                               std::to_string(lo) + " and " + std::to_string(hi) + " m");
  return best_y;
}

Eigen::Vector3d shoulder_point(const Body& body, const std::vector<BodyPart>& parts, const char* joint) {
  // The highest skin point within 2.5 cm (horizontally) of the shoulder joint.
  const Eigen::Vector3d j = body.joint(joint);
  Eigen::Vector3d best = j;
  double best_y = -1e30;
  for (int i = 0; i < body.skin.num_vertices(); ++i) {
    if (parts[i] == BodyPart::Head) continue;
    const Eigen::Vector3d p = body.skin.V.row(i).transpose();
    if (std::hypot(p.x() - j.x(), p.z() - j.z()) < 0.025 && p.y() > best_y) {
      best_y = p.y();
      best = p;
    }
  }
  return best;
}

}  // namespace

Measurements measure(const Body& body, const BodyModel& model) {
  const TriMesh& skin = body.skin;
  if (skin.num_vertices() != model.num_vertices() || body.joints.empty())
    throw InputError("body measurement needs a vfit body with joints");
  const auto& parts = model.parts();
  // Chest sections (armpit, bust, underbust) use the whole skin: below the armpit the arms are
  // separate loops, which `central_loop` ignores. Waist and hip sections leave out the arms below
  // the elbows: forearms and hands hang beside the waist and hips in the A-pose and may touch them.
  const double y_elbow = 0.5 * (body.joint("l-elbow").y() + body.joint("r-elbow").y());
  std::vector<bool> mask(skin.num_faces());
  for (int f = 0; f < skin.num_faces(); ++f) {
    bool keep = true;
    for (int k = 0; k < 3; ++k) {
      const int v = skin.F(f, k);
      const BodyPart p = parts[v];
      keep = keep && !((p == BodyPart::LeftArm || p == BodyPart::RightArm) && skin.V(v, 1) < y_elbow);
    }
    mask[f] = keep;
  }
  const Slicer chest(skin), lower(skin, mask);
  Measurements m;
  m.height = skin.V.col(1).maxCoeff() - skin.V.col(1).minCoeff();

  const double y_sh = 0.5 * (body.joint("l-shoulder").y() + body.joint("r-shoulder").y());
  const double y_hipj = 0.5 * (body.joint("l-upper-leg").y() + body.joint("r-upper-leg").y());
  // Crotch: the lowest torso/leg vertex on the mid-sagittal plane below the pelvis.
  double crotch = 1e30;
  for (int i = 0; i < skin.num_vertices(); ++i)
    if (parts[i] != BodyPart::LeftArm && parts[i] != BodyPart::RightArm && std::abs(skin.V(i, 0)) < 0.004 &&
        skin.V(i, 1) < y_hipj + 0.05 && skin.V(i, 1) > body.joint("l-knee").y())
      crotch = std::min(crotch, skin.V(i, 1));
  if (crotch > 1e29) throw InputError("body measurement: no crotch point found");
  m.inseam = crotch - skin.V.col(1).minCoeff();

  auto front = [&](double y) {
    const auto l = chest.central_loop(y);
    return l.points.empty() ? std::nan("") : l.max_z();
  };
  auto closed_girth = [&](const Slicer& slicer, double y) {
    const auto l = slicer.central_loop(y);
    return l.closed ? l.perimeter() : std::nan("");
  };
  // Armpit: scanning down from the shoulders, the first level where both arms are separate
  // loops beside the torso loop. Every girth is taken below it, so no arm joins a section.
  double armpit = std::nan("");
  for (double y = y_sh; y > y_sh - 0.3; y -= 0.005) {
    bool left = false, right = false;
    for (const auto& l : chest.slice(y)) {
      if (l.points.size() < 3) continue;
      left = left || l.max_x() < 0;
      right = right || l.min_x() > 0;
    }
    if (left && right) {
      armpit = y;
      break;
    }
  }
  if (!std::isfinite(armpit)) throw InputError("body measurement: no armpit level found below the shoulders");
  m.bust_level = argmax_level(armpit - 0.16, armpit - 0.01, front);
  m.bust = chest.central_loop(m.bust_level).hull_perimeter();
  double fold = 1e30;
  for (int i : model.breast_vertices()) fold = std::min(fold, skin.V(i, 1));
  m.underbust_level = std::min(fold, m.bust_level - 0.02);
  m.underbust = closed_girth(chest, m.underbust_level);
  auto back = [&](double y) {
    const auto l = lower.central_loop(y);
    double zmin = 1e30;
    for (const auto& p : l.points) zmin = std::min(zmin, p.y());
    return l.points.empty() ? std::nan("") : -zmin;
  };
  m.hips_level = argmax_level(crotch + 0.04, y_hipj + 0.12, back);
  m.hips = lower.central_loop(m.hips_level).hull_perimeter();
  m.waist_level = argmax_level(m.hips_level + 0.05, m.underbust_level - 0.01, [&](double y) { return -closed_girth(lower, y); });
  m.waist = closed_girth(lower, m.waist_level);

  const Eigen::Vector3d ls = shoulder_point(body, parts, "l-shoulder"), rs = shoulder_point(body, parts, "r-shoulder");
  m.shoulder_width = (ls - rs).norm();
  auto arm = [&](const Eigen::Vector3d& s, const char* elbow, const char* wrist) {
    return (body.joint(elbow) - s).norm() + (body.joint(wrist) - body.joint(elbow)).norm();
  };
  m.arm_length = 0.5 * (arm(ls, "l-elbow", "l-hand") + arm(rs, "r-elbow", "r-hand"));
  for (double v : {m.bust, m.underbust, m.waist, m.hips})
    if (!std::isfinite(v)) throw InputError("body measurement: a girth section is not closed");
  return m;
}

nlohmann::json to_json_cm(const Measurements& m) {
  auto cm = [](double v) { return std::round(v * 1000.0) / 10.0; };
  return {{"height", cm(m.height)},       {"bust", cm(m.bust)},
          {"underbust", cm(m.underbust)}, {"waist", cm(m.waist)},
          {"hips", cm(m.hips)},           {"shoulder_width", cm(m.shoulder_width)},
          {"arm_length", cm(m.arm_length)}, {"inseam", cm(m.inseam)}};
}

}  // namespace vfit::body
