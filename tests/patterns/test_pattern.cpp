#include "vfit/core/error.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/patterns/pattern.hpp"
#include "vfit/patterns/pattern_svg.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>

using namespace vfit;
using namespace vfit::patterns;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
fs::path catalogue(const std::string& name) { return pattern_dir() / (name + ".json"); }

/// Writes a modified copy of the T-shirt pattern and returns the message its loading throws.
std::string error_of(const std::string& tag, const std::function<void(json&)>& change) {
  json doc = read_json(catalogue("tshirt"));
  change(doc);
  const fs::path f = fs::temp_directory_path() / ("vfit_bad_" + tag + "_" + std::to_string(::getpid()) + ".json");
  std::ofstream(f) << doc.dump();
  try {
    load_pattern(f, "M");
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(f.filename().string()), std::string::npos) << w;
    return w;
  }
  ADD_FAILURE() << tag << ": no error";
  return {};
}

json& panel(json& doc, const std::string& name) {
  for (auto& p : doc["panels"])
    if (p["name"] == name) return p;
  throw std::runtime_error("no panel " + name);
}
json& edge(json& doc, const std::string& p, const std::string& e) {
  for (auto& x : panel(doc, p)["edges"])
    if (x["name"] == e) return x;
  throw std::runtime_error("no edge " + e);
}
}  // namespace

class Catalogue : public ::testing::TestWithParam<std::string> {};

TEST_P(Catalogue, EverySizeIsClosedCounterClockwiseAndSeamsMatch) {
  const auto sizes = pattern_sizes(catalogue(GetParam()));
  ASSERT_EQ(sizes, (std::vector<std::string>{"S", "M", "L", "XL"}));
  double previous_area = 0;
  for (const auto& s : sizes) {
    const Pattern p = load_pattern(catalogue(GetParam()), s);
    double area = 0;
    for (const auto& panel : p.panels) {
      EXPECT_GT(panel.area(), 0) << panel.name;
      area += panel.area();
      for (size_t i = 0; i < panel.edges.size(); ++i) {
        const auto& next = panel.edges[(i + 1) % panel.edges.size()];
        EXPECT_LT((panel.edges[i].dense.back() - next.dense.front()).norm(), 1e-12) << panel.name;
      }
    }
    for (const auto& seam : p.seams) {
      if (seam.eased) continue;  // gathered on purpose (the skirt into its waistband)
      const auto& a = p.panels[p.panel_index(seam.panel_a)];
      const auto& b = p.panels[p.panel_index(seam.panel_b)];
      EXPECT_NEAR(a.edges[a.edge_index(seam.edge_a)].length(), b.edges[b.edge_index(seam.edge_b)].length(), 0.003)
          << seam.panel_a << "." << seam.edge_a;
    }
    EXPECT_GT(area, previous_area) << "sizes must grow";
    previous_area = area;
  }
}

INSTANTIATE_TEST_SUITE_P(Garments, Catalogue, ::testing::Values("tshirt", "dress", "skirt"),
                         [](const auto& info) { return std::string(info.param); });

TEST(Pattern, TshirtHasFrontBackAndTwoSleevesWithTheExpectedSeams) {
  const Pattern p = load_pattern(catalogue("tshirt"), "M");
  EXPECT_EQ(p.panels.size(), 4u);
  EXPECT_EQ(p.seams.size(), 10u);  // 2 × (shoulder, side, front armhole, back armhole, underarm)
  EXPECT_EQ(p.fabric, "cotton_jersey");
  EXPECT_GE(p.panel_index("sleeve_l"), 0);
}

// The skirt: two panels and a two-piece waistband, placed by landmark (the waist), not by the
// shoulders; the skirt's waist is gathered into the waistband's lower edge.
TEST(Pattern, SkirtHangsItsWaistbandFromTheWaistLandmark) {
  const Pattern p = load_pattern(catalogue("skirt"), "M");
  ASSERT_EQ(p.panels.size(), 4u);
  EXPECT_EQ(p.seams.size(), 6u);  // 2 sides, 2 waistband sides, 2 waistband-to-skirt
  for (const auto& panel : p.panels) {
    EXPECT_EQ(panel.placement.top, "waist") << panel.name;
    const bool band = panel.name.rfind("band_", 0) == 0;
    EXPECT_NEAR(panel.placement.top_offset, band ? 0.02 : -0.02, 1e-12) << panel.name;
  }
  // The skirt is gathered into an elastic band of 85 % of the size's body waist (72 cm for M).
  const auto& front = p.panels[p.panel_index("front")];
  const auto& band = p.panels[p.panel_index("band_front")];
  EXPECT_NEAR(2 * band.edges[band.edge_index("seam")].length(), 0.85 * 0.72, 1e-9);
  EXPECT_GT(front.edges[front.edge_index("waist")].length(), 1.15 * band.edges[band.edge_index("seam")].length());
  for (const auto& seam : p.seams) EXPECT_EQ(seam.eased, seam.panel_b.rfind("band_", 0) == 0 && seam.edge_b == "seam") << seam.panel_a << "." << seam.edge_a;
}

TEST(Pattern, BadInputsNameFilePanelAndEdge) {
  std::string w = error_of("open", [](json& d) { edge(d, "front", "side_l")["from"] = "hem_r"; });
  EXPECT_NE(w.find("not closed"), std::string::npos) << w;
  EXPECT_NE(w.find("panel front"), std::string::npos) << w;

  w = error_of("cross", [](json& d) { panel(d, "front")["points"]["underarm_l"]["M"] = json::array({-40.0, 40.0}); });
  EXPECT_NE(w.find("intersects itself"), std::string::npos) << w;

  w = error_of("degenerate", [](json& d) { panel(d, "back")["points"]["hps_l"]["M"] = panel(d, "back")["points"]["shoulder_l"]["M"]; });
  EXPECT_NE(w.find("degenerate"), std::string::npos) << w;
  EXPECT_NE(w.find("shoulder_l"), std::string::npos) << w;

  w = error_of("unknown_panel", [](json& d) { d["seams"][0]["b"] = "collar.neck"; });
  EXPECT_NE(w.find("unknown panel 'collar'"), std::string::npos) << w;

  w = error_of("unknown_edge", [](json& d) { d["seams"][0]["b"] = "back.yoke"; });
  EXPECT_NE(w.find("no edge 'yoke'"), std::string::npos) << w;

  w = error_of("length", [](json& d) { panel(d, "front")["points"]["hem_l"]["M"] = json::array({24.5, -3.0}); });
  EXPECT_NE(w.find("differ in length"), std::string::npos) << w;
  EXPECT_NE(w.find("front.side_l"), std::string::npos) << w;

  w = error_of("placement", [](json& d) { panel(d, "sleeve_r").erase("placement"); });
  EXPECT_NE(w.find("panel sleeve_r"), std::string::npos) << w;
  EXPECT_NE(w.find("placement"), std::string::npos) << w;

  // Placement is data checked at load: region and wrap must agree, a top must be a body landmark.
  w = error_of("wrap", [](json& d) { panel(d, "sleeve_l")["placement"]["wrap"] = "cylinder_front"; });
  EXPECT_NE(w.find("panel sleeve_l"), std::string::npos) << w;
  EXPECT_NE(w.find("cannot take wrap 'cylinder_front'"), std::string::npos) << w;
  w = error_of("region", [](json& d) { panel(d, "front")["placement"]["region"] = "leg_left"; });
  EXPECT_NE(w.find("unknown placement region 'leg_left'"), std::string::npos) << w;
  w = error_of("top", [](json& d) { panel(d, "front")["placement"]["top"] = "belly_button"; });
  EXPECT_NE(w.find("placement top 'belly_button' is not a body landmark"), std::string::npos) << w;
  EXPECT_NE(w.find("waist"), std::string::npos) << w;  // the list of landmarks
  w = error_of("sleeve_top", [](json& d) { panel(d, "sleeve_l")["placement"]["top"] = "waist"; });
  EXPECT_NE(w.find("takes no top"), std::string::npos) << w;
  w = error_of("top_offset", [](json& d) { panel(d, "front")["placement"]["top_offset_cm"] = 1e9; });
  EXPECT_NE(w.find("top_offset_cm"), std::string::npos) << w;

  w = error_of("point", [](json& d) { edge(d, "front", "hem")["path"][0]["to"] = "nowhere"; });
  EXPECT_NE(w.find("unknown point 'nowhere'"), std::string::npos) << w;

  w = error_of("clockwise", [](json& d) {
    // Mirror the front panel: the same outline, traversed clockwise.
    for (auto& [name, per_size] : panel(d, "front")["points"].items())
      for (auto& [size, xy] : per_size.items()) xy[0] = -xy[0].get<double>();
  });
  EXPECT_NE(w.find("clockwise"), std::string::npos) << w;

  w = error_of("size", [](json& d) { d["sizes"] = json::array({"S"}); });
  EXPECT_NE(w.find("no size 'M'"), std::string::npos) << w;
}

TEST(Pattern, EasedSeamAcceptsALengthDifference) {
  json doc = read_json(catalogue("tshirt"));
  panel(doc, "front")["points"]["hem_l"]["M"] = json::array({24.5, -3.0});
  for (auto& s : doc["seams"])
    if (s["a"] == "front.side_l") s["eased"] = true;
  const fs::path f = fs::temp_directory_path() / ("vfit_eased_" + std::to_string(::getpid()) + ".json");
  std::ofstream(f) << doc.dump();
  EXPECT_NO_THROW(load_pattern(f, "M"));
}

TEST(Pattern, ExportedSizeLoadsIdentically) {
  const fs::path f = fs::temp_directory_path() / ("vfit_export_" + std::to_string(::getpid()) + ".json");
  std::ofstream(f) << export_size(catalogue("dress"), "L");
  EXPECT_EQ(pattern_sizes(f), std::vector<std::string>{"L"});
  const Pattern a = load_pattern(catalogue("dress"), "L"), b = load_pattern(f, "L");
  ASSERT_EQ(a.panels.size(), b.panels.size());
  for (size_t p = 0; p < a.panels.size(); ++p) EXPECT_DOUBLE_EQ(a.panels[p].area(), b.panels[p].area());
}

TEST(PatternSvg, DrawsEverySizeAndEveryEdgeName) {
  const std::string svg = pattern_svg(catalogue("tshirt"), "XL");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  for (const char* name : {"armhole_l", "cap_f", "underarm_b", "neck", "hem"}) EXPECT_NE(svg.find(name), std::string::npos);
  // One outline per edge per size: 4 sizes × (8 + 8 + 5 + 5) edges.
  size_t n = 0;
  for (size_t pos = 0; (pos = svg.find("<polyline", pos)) != std::string::npos; ++pos) ++n;
  EXPECT_EQ(n, 4u * 26u);
}
