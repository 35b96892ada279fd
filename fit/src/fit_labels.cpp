#include "vfit/fit/fit_labels.hpp"

#include "vfit/core/json_fields.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/core/sidecar.hpp"

#include <cstdio>

namespace vfit::fit {

const char* to_string(Label l) {
  switch (l) {
    case Label::TooTight: return "too tight";
    case Label::Snug: return "snug";
    case Label::Good: return "good";
    case Label::Loose: return "loose";
    case Label::TooLoose: return "too loose";
  }
  return "?";
}

FitThresholds load_thresholds(const std::filesystem::path& file_in) {
  const std::filesystem::path file = file_in.empty() ? data_dir() / "fit" / "thresholds.json" : file_in;
  const auto doc = read_json(file);
  const JsonFields j(doc, file);
  FitThresholds t;
  t.stretch_snug_pct = j.at("stretch_snug_pct").number(0.01, 100, "%");
  t.pressure_snug_kpa = j.at("pressure_snug_kpa").number(0.01, 1000, "kPa");
  t.pressure_too_tight_kpa = j.at("pressure_too_tight_kpa").number(0.01, 1000, "kPa");
  if (!(t.pressure_too_tight_kpa > t.pressure_snug_kpa))
    j.at("pressure_too_tight_kpa").fail("must be above pressure_snug_kpa = " + j.at("pressure_snug_kpa").json().dump());
  t.pressure_min_contact_share = j.number("pressure_min_contact_share", 0, 1, t.pressure_min_contact_share);
  t.stretch_needs_contact = j.boolean("stretch_needs_contact", t.stretch_needs_contact);
  const JsonFields ease = j.at("ease_mm");
  for (int r = 0; r < kFitRegions; ++r) {
    const JsonFields e = ease.at(to_string(static_cast<FitRegion>(r)));
    t.ease[r] = {e.at("snug_below").number(0, 1000, "mm"), e.at("loose_above").number(0, 1000, "mm"),
                 e.at("too_loose_above").number(0, 1000, "mm")};
    if (!(t.ease[r].snug_below < t.ease[r].loose_above && t.ease[r].loose_above < t.ease[r].too_loose_above))
      e.fail("needs snug_below < loose_above < too_loose_above");
  }
  return t;
}

namespace {
std::string fmt(const char* f, double a, double b) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}
}  // namespace

RegionLabel label_region(FitRegion region, const RegionFit& f, double limit_pct, const FitThresholds& t) {
  const EaseBand& e = t.ease[static_cast<int>(region)];
  // Tightness where the body makes it: a girth stretch only where the region touches the skin at
  // all (hanging free, its stretch is the fabric's own weight or, on a learned garment, folds
  // smoothed out), a contact pressure only where it touches over a band (at least
  // pressure_min_contact_share of its vertices: a mean over one or two vertices of a 5 cm mesh is
  // a point, not a band of pressure).
  const bool touching = !t.stretch_needs_contact || f.contact_fraction > 0, pressing = f.contact_fraction >= t.pressure_min_contact_share;
  if (touching && f.weft_mean_pct >= limit_pct)
    return {Label::TooTight, fmt("girth stretch %.1f %% ≥ %.1f %%", f.weft_mean_pct, limit_pct)};
  if (pressing && f.pressure_mean_kpa >= t.pressure_too_tight_kpa)
    return {Label::TooTight, fmt("contact pressure %.2f kPa ≥ %.1f kPa", f.pressure_mean_kpa, t.pressure_too_tight_kpa)};
  if (touching && f.weft_mean_pct >= t.stretch_snug_pct)
    return {Label::Snug, fmt("girth stretch %.1f %% ≥ %.1f %%", f.weft_mean_pct, t.stretch_snug_pct)};
  if (pressing && f.pressure_mean_kpa >= t.pressure_snug_kpa)
    return {Label::Snug, fmt("contact pressure %.2f kPa ≥ %.1f kPa", f.pressure_mean_kpa, t.pressure_snug_kpa)};
  if (f.ease_mean_mm < e.snug_below) return {Label::Snug, fmt("ease %.0f mm < %.0f mm", f.ease_mean_mm, e.snug_below)};
  if (f.ease_mean_mm > e.too_loose_above)
    return {Label::TooLoose, fmt("ease %.0f mm > %.0f mm", f.ease_mean_mm, e.too_loose_above)};
  if (f.ease_mean_mm > e.loose_above) return {Label::Loose, fmt("ease %.0f mm > %.0f mm", f.ease_mean_mm, e.loose_above)};
  return {Label::Good, fmt("ease %.0f mm, girth stretch %.1f %%", f.ease_mean_mm, f.weft_mean_pct)};
}

int SizeLabels::tight_regions() const {
  int n = 0;
  for (const auto& r : regions)
    if (r && (r->label == Label::TooTight || r->label == Label::Snug)) ++n;
  return n;
}

Recommendation recommend(const std::vector<SizeLabels>& sizes) {
  if (sizes.empty()) throw Error("recommend: no sizes");
  Recommendation rec;
  auto first_tight = [](const SizeLabels& s) -> std::string {
    std::string worst;
    int worst_label = 99;
    for (int r = 0; r < kFitRegions; ++r)
      if (s.regions[r] && static_cast<int>(s.regions[r]->label) < worst_label &&
          (s.regions[r]->label == Label::TooTight || s.regions[r]->label == Label::Snug)) {
        worst_label = static_cast<int>(s.regions[r]->label);
        std::string where = to_string(static_cast<FitRegion>(r));
        for (auto& c : where) c = c == '_' ? ' ' : c;
        worst = std::string(to_string(s.regions[r]->label)) + " at the " + where + " (" + s.regions[r]->why + ")";
      }
    return worst;
  };
  for (size_t i = 0; i < sizes.size(); ++i)
    if (sizes[i].tight_regions() == 0) {
      rec.index = static_cast<int>(i);
      rec.size = sizes[i].size;
      rec.reason = i == 0 ? sizes[i].size + " is the smallest size and nothing is tight"
                          : sizes[i].size + ": the smallest size without a tight region; " + sizes[i - 1].size + " is " +
                                first_tight(sizes[i - 1]);
      return rec;
    }
  int best = 0;
  for (size_t i = 1; i < sizes.size(); ++i)
    if (sizes[i].tight_regions() <= sizes[best].tight_regions()) best = static_cast<int>(i);
  rec.index = best;
  rec.size = sizes[best].size;
  rec.reason = "every size is tight somewhere; " + rec.size + " has the fewest tight regions (" + first_tight(sizes[best]) + ")";
  return rec;
}

}  // namespace vfit::fit
