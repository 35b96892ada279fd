#include "vfit/fit/fit_report.hpp"

#include "vfit/core/error.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace vfit::fit {

Recommendation label_sizes(std::vector<SizeFit>& sizes, const FitThresholds& t) {
  std::vector<SizeLabels> labels;
  for (SizeFit& s : sizes) {
    s.labels.size = s.size;
    for (int r = 0; r < kFitRegions; ++r)
      if (s.fit.regions[r]) s.labels.regions[r] = label_region(static_cast<FitRegion>(r), *s.fit.regions[r], s.stretch_limit_pct, t);
    labels.push_back(s.labels);
  }
  return recommend(labels);
}

FitMap fit_map(const SizeFit& s, const std::string& map) {
  if (map == "stretch") return {"stretch", "%", s.stretch_limit_pct, &s.fit.stretch_pct};
  if (map == "pressure") return {"pressure", "kPa", 2.3, &s.fit.pressure_kpa};
  if (map == "ease") return {"ease", "mm", 50, &s.fit.ease_mm};
  throw InputError("map '" + map + "': stretch, pressure or ease");
}

std::string chart_size(const std::vector<std::string>& sizes, const std::vector<nlohmann::json>& charts,
                       const body::Measurements& m, std::string* basis) {
  std::string best;
  double best_d = 1e30;
  for (size_t i = 0; i < sizes.size() && i < charts.size(); ++i) {
    const auto& c = charts[i];
    if (!c.is_object()) continue;
    double d = 1e30;
    if (c.contains("body_bust")) {
      d = std::abs(c["body_bust"].get<double>() - 100 * m.bust);
      if (basis) *basis = "bust";
    } else if (c.contains("body_hips")) {
      d = std::abs(c["body_hips"].get<double>() - 100 * m.hips);
      if (basis) *basis = "hips";
    }
    if (d < best_d) {
      best_d = d;
      best = sizes[i];
    }
  }
  return best;
}

namespace {

nlohmann::json region_json(const RegionFit& f, const RegionLabel& l) {
  return {{"label", to_string(l.label)},
          {"why", l.why},
          {"vertices", f.vertices},
          {"ease_mean_mm", f.ease_mean_mm},
          {"ease_min_mm", f.ease_min_mm},
          {"girth_stretch_pct", f.weft_mean_pct},
          {"stretch_mean_pct", f.stretch_mean_pct},
          {"stretch_p95_pct", f.stretch_p95_pct},
          {"stretch_max_pct", f.stretch_max_pct},
          {"warp_p95_pct", f.warp_p95_pct},
          {"weft_p95_pct", f.weft_p95_pct},
          {"shear_p95_pct", f.shear_p95_pct},
          {"contact_fraction", f.contact_fraction},
          {"pressure_mean_kpa", f.pressure_mean_kpa},
          {"pressure_p95_kpa", f.pressure_p95_kpa},
          {"pressure_max_kpa", f.pressure_max_kpa}};
}

std::string num(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

nlohmann::json to_json(const FitReport& r) {
  nlohmann::json j;
  j["garment"] = r.garment;
  j["body_cm"] = to_json_cm(r.body);
  j["recommended_size"] = r.recommended.size;
  j["reason"] = r.recommended.reason;
  j["size_chart_size"] = r.chart_size.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.chart_size);
  j["size_chart_basis"] = r.chart_basis;
  j["model"] = {
      {"ease", "signed distance garment vertex → skin, mm; a vertex belongs to the region of its nearest skin vertex"},
      {"strain", "engineering strain of the warp and weft images of the deformation gradient against the flat pattern, %; stretch = max(warp, weft); girth stretch = area-weighted mean of max(weft, 0) (the labels use it); measured on the prediction before the interpenetration removal"},
      {"pressure", "Laplace: p = S : C (S the membrane tension tensor from the fabric's stiffness × strain, C the skin's curvature tensor by jet fitting), where the garment is within the contact gap, kPa"}};
  for (const SizeFit& s : r.sizes) {
    nlohmann::json sz;
    sz["size"] = s.size;
    sz["tight_regions"] = s.labels.tight_regions();
    for (int k = 0; k < kFitRegions; ++k) {
      const char* name = to_string(static_cast<FitRegion>(k));
      sz["regions"][name] = s.fit.regions[k] ? region_json(*s.fit.regions[k], *s.labels.regions[k]) : nlohmann::json(nullptr);
    }
    const LengthFit& L = s.fit.length;
    sz["length"] = {{"hem_height_cm", 100 * L.hem_height_m},
                    {"hem_below_hips_cm", L.hem_below_hips_cm},
                    {"hem_below_knee_cm", L.hem_below_knee_cm}};
    for (int side = 0; side < 2; ++side)
      sz["length"][side == 0 ? "sleeve_left_above_elbow_cm" : "sleeve_right_above_elbow_cm"] =
          L.sleeve_above_elbow_cm[side] ? nlohmann::json(*L.sleeve_above_elbow_cm[side]) : nlohmann::json(nullptr);
    sz["time_s"] = {{"predict", s.predict_s}, {"refine", s.refine_s}, {"measure", s.measure_s}};
    j["sizes"].push_back(sz);
  }
  return j;
}

std::string to_markdown(const FitReport& r) {
  std::ostringstream o;
  o << "# Fit report: " << r.garment << "\n\n";
  o << "Body: height " << num(100 * r.body.height, 1) << " cm, bust " << num(100 * r.body.bust, 1) << " cm, waist "
    << num(100 * r.body.waist, 1) << " cm, hips " << num(100 * r.body.hips, 1) << " cm.\n\n";
  o << "**Recommended size: " << r.recommended.size << "** — " << r.recommended.reason << ".";
  if (!r.chart_size.empty()) o << " The size chart alone (by " << r.chart_basis << ") says " << r.chart_size << ".";
  o << "\n\n";
  o << "| region |";
  for (const SizeFit& s : r.sizes) o << " " << s.size << " |";
  o << "\n|---|";
  for (size_t i = 0; i < r.sizes.size(); ++i) o << "---|";
  o << "\n";
  for (int k = 0; k < kFitRegions; ++k) {
    bool any = false;
    for (const SizeFit& s : r.sizes) any = any || s.fit.regions[k].has_value();
    if (!any) continue;
    o << "| " << title(static_cast<FitRegion>(k)) << " |";
    for (const SizeFit& s : r.sizes) {
      if (!s.fit.regions[k]) {
        o << " — |";
        continue;
      }
      const RegionFit& f = *s.fit.regions[k];
      o << " **" << to_string(s.labels.regions[k]->label) << "**: ease " << num(f.ease_mean_mm, 0) << " mm (min "
        << num(f.ease_min_mm, 0) << "), girth stretch " << num(f.weft_mean_pct, 1) << " % (p95 stretch "
        << num(f.stretch_p95_pct, 1) << " %), contact pressure " << num(f.pressure_mean_kpa, 2) << " kPa |";
    }
    o << "\n";
  }
  o << "| Length |";
  for (const SizeFit& s : r.sizes) {
    const LengthFit& L = s.fit.length;
    auto side = [](double cm, const char* below, const char* above) {
      return num(std::abs(cm), 0) + " cm " + (cm >= 0 ? below : above);
    };
    o << " hem " << side(L.hem_below_hips_cm, "below", "above") << " the hips, " << side(L.hem_below_knee_cm, "below", "above")
      << " the knees";
    if (L.sleeve_above_elbow_cm[0]) o << "; sleeve end " << side(*L.sleeve_above_elbow_cm[0], "above", "below") << " the elbow";
    o << " |";
  }
  o << "\n\nEase: mean (minimum) gap between cloth and skin. Girth stretch: mean weft stretch (compression as 0) "
       "against the flat pattern (the labels use it); p95 stretch: 95th percentile of the larger of warp and weft strain. Pressure: "
       "Laplace's law from the fabric's tension and the skin's curvature, mean over the region's contact. Thresholds and their sources: "
       "data/fit/thresholds.json.\n";
  return o.str();
}

}  // namespace vfit::fit
