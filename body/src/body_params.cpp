#include "vfit/body/body_params.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/json_fields.hpp"

#include <cmath>
#include <cstring>

namespace vfit::body {

int BodyParams::measure_index(const std::string& name) {
  for (size_t i = 0; i < kMeasureSliders.size(); ++i)
    if (name == kMeasureSliders[i]) return static_cast<int>(i);
  throw InputError("unknown measurement slider '" + name + "'");
}

void BodyParams::validate() const {
  auto check = [](const char* name, double v, double lo, double hi) {
    if (!std::isfinite(v) || v < lo || v > hi)
      throw InputError("slider " + std::string(name) + " = " + std::to_string(v) + " is outside [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
  };
  check("age", age, 0.5, 1.0);
  check("muscle", muscle, 0, 1);
  check("weight", weight, 0, 1);
  check("height", height, 0, 1);
  check("proportions", proportions, 0, 1);
  check("breast_size", breast_size, 0, 1);
  check("breast_firmness", breast_firmness, 0, 1);
  check("african", african, 0, 1);
  check("asian", asian, 0, 1);
  check("caucasian", caucasian, 0, 1);
  if (african + asian + caucasian <= 0) throw InputError("the ethnic mix must not be all zero");
  for (size_t i = 0; i < measure.size(); ++i) check(kMeasureSliders[i], measure[i], -1, 1);
}

nlohmann::json to_json(const BodyParams& p) {
  nlohmann::json j = {{"age", p.age},         {"muscle", p.muscle},
                      {"weight", p.weight},   {"height", p.height},
                      {"proportions", p.proportions}, {"breast_size", p.breast_size},
                      {"breast_firmness", p.breast_firmness}, {"african", p.african},
                      {"asian", p.asian},     {"caucasian", p.caucasian}};
  nlohmann::json m = nlohmann::json::object();
  for (size_t i = 0; i < kMeasureSliders.size(); ++i)
    if (p.measure[i] != 0.0) m[kMeasureSliders[i]] = p.measure[i];
  j["measure"] = m;
  return j;
}

BodyParams body_params_from_json(const JsonFields& j) {
  BodyParams p;
  for (const std::string& key : j.keys(64)) {
    const JsonFields v = j.at(key);
    if (key == "measure") {
      for (const std::string& name : v.keys(kMeasureSliders.size())) {
        int index = -1;
        try {
          index = BodyParams::measure_index(name);
        } catch (const InputError&) {
          v.at(name).fail("unknown measure slider");
        }
        p.measure[index] = v.at(name).number(-1, 1);
      }
      continue;
    }
    double* field = key == "age"               ? &p.age
                    : key == "muscle"          ? &p.muscle
                    : key == "weight"          ? &p.weight
                    : key == "height"          ? &p.height
                    : key == "proportions"     ? &p.proportions
                    : key == "breast_size"     ? &p.breast_size
                    : key == "breast_firmness" ? &p.breast_firmness
                    : key == "african"         ? &p.african
                    : key == "asian"           ? &p.asian
                    : key == "caucasian"       ? &p.caucasian
                                               : nullptr;
    if (!field) v.fail("unknown body slider (allowed: age, muscle, weight, height, proportions, breast_size, "
                       "breast_firmness, african, asian, caucasian, measure)");
    *field = v.number(key == "age" ? 0.5 : 0.0, 1.0);
  }
  if (p.african + p.asian + p.caucasian <= 0) j.fail("the ethnic mix (african + asian + caucasian) must not be all zero");
  p.validate();
  return p;
}

BodyParams body_params_from_json(const nlohmann::json& j) { return body_params_from_json(JsonFields(j, {}, "sliders")); }

}  // namespace vfit::body
