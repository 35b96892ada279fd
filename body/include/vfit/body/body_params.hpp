#pragma once
/// \file body_params.hpp
/// The slider values of the female MakeHuman macro model, as MakeHuman 1.x defines them.
#include "vfit/core/json_fields.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <string>

namespace vfit::body {

/// The 20 measurement sliders shipped in `data/makehuman/targets/measure` (each in [-1, 1]).
inline constexpr std::array<const char*, 20> kMeasureSliders = {
    "bust-circ",       "underbust-circ",  "waist-circ",     "hips-circ",      "frontchest-dist",
    "napetowaist-dist", "waisttohip-dist", "shoulder-dist",  "neck-circ",      "neck-height",
    "upperarm-circ",   "upperarm-length", "lowerarm-length", "wrist-circ",    "upperleg-height",
    "thigh-circ",      "lowerleg-height", "calf-circ",      "knee-circ",      "ankle-circ"};

/// Slider values. Macro sliders are in [0, 1] with 0.5 the average; `age` 0.5 is 25 years and 1
/// is 90 years (adult ages only: the child targets are not shipped). The ethnic mix is normalised
/// to sum to 1 (default fully Asian, as in the original study). Measurement sliders are in
/// [-1, 1], default 0.
struct BodyParams {
  double age = 0.5;
  double muscle = 0.5;
  double weight = 0.5;
  double height = 0.5;
  double proportions = 0.5;
  double breast_size = 0.5;
  double breast_firmness = 0.5;
  double african = 0.0;
  double asian = 1.0;
  double caucasian = 0.0;
  std::array<double, kMeasureSliders.size()> measure{};  ///< indexed like kMeasureSliders

  /// Index of a measurement slider by name; throws InputError for an unknown name.
  static int measure_index(const std::string& name);
  double& measure_slider(const std::string& name) { return measure[measure_index(name)]; }

  /// Throws InputError naming the slider when a value is outside its range or not finite.
  void validate() const;
  /// Age in years for the slider (0.5 → 25, 1 → 90).
  double age_years() const { return 25.0 + (age - 0.5) * 130.0; }
};

nlohmann::json to_json(const BodyParams& p);
/// Reads sliders from JSON (missing keys keep their defaults); throws InputError naming the
/// file and the field on an unknown key or a value out of its range (json_fields.hpp).
BodyParams body_params_from_json(const JsonFields& j);
/// The same for a document that did not come from a file.
BodyParams body_params_from_json(const nlohmann::json& j);

}  // namespace vfit::body
