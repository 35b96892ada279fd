#include "vfit/fit/fit_body.hpp"

#include "vfit/body/body_regions.hpp"

namespace vfit::fit {

FitBody make_fit_body(const body::Body& body, const body::BodyModel& model) {
  return make_fit_body(body, body::measure(body, model), model);
}

FitBody make_fit_body(const body::Body& body, const body::Measurements& measurements, const body::BodyModel& model) {
  FitBody b;
  b.measurements = measurements;
  b.skin = body.skin;
  b.region = body::body_regions(body, b.measurements, model);
  b.arm.resize(b.skin.num_vertices());
  for (int i = 0; i < b.skin.num_vertices(); ++i)
    b.arm[i] = model.parts()[i] == body::BodyPart::LeftArm || model.parts()[i] == body::BodyPart::RightArm;
  b.hips_level = b.measurements.hips_level;
  b.knee_level = 0.5 * (body.joint("l-knee").y() + body.joint("r-knee").y());
  b.shoulder = {body.joint("l-shoulder"), body.joint("r-shoulder")};
  b.elbow = {body.joint("l-elbow"), body.joint("r-elbow")};
  return b;
}

}  // namespace vfit::fit
