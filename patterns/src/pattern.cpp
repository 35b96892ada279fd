#include "vfit/patterns/pattern.hpp"

#include "vfit/core/body_shape.hpp"
#include "vfit/core/json_fields.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/sidecar.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace vfit::patterns {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kCm = 0.01;
constexpr int kSamplesPerCubic = 96;
/// Each placement region and the wraps it can take.
constexpr std::pair<const char*, const char*> kRegionWraps[] = {
    {"torso_front", "cylinder_front cylinder_back"}, {"torso_back", "cylinder_front cylinder_back"},
    {"arm_left", "cylinder_arm"}, {"arm_right", "cylinder_arm"}, {"front", "flat"}};

Eigen::Vector2d bezier(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                       const Eigen::Vector2d& p3, double t) {
  const double u = 1 - t;
  return u * u * u * p0 + 3 * t * u * u * p1 + 3 * t * t * u * p2 + t * t * t * p3;
}

/// Errors carry "panel P, edge E" context after the file name.
[[noreturn]] void fail(const fs::path& file, const std::string& where, const std::string& what) {
  throw InputError(file, where.empty() ? what : where + ": " + what);
}

json load_doc(const fs::path& file) {
  if (!fs::exists(file)) throw InputError(file, "no such pattern file");
  json doc = read_json(file);
  if (!doc.is_object() || !doc.contains("format") || doc["format"] != "vfit-pattern")
    throw InputError(file, "not a vfit pattern (expected \"format\": \"vfit-pattern\")");
  if (!doc.contains("version") || doc["version"] != 1) throw InputError(file, "unsupported pattern version (this vfit reads version 1)");
  return doc;
}

}  // namespace

Eigen::Vector2d Edge::at(double t) const {
  const double s = std::clamp(t, 0.0, 1.0) * length();
  auto it = std::upper_bound(cumulative.begin(), cumulative.end(), s);
  if (it == cumulative.end()) return dense.back();
  const size_t i = std::max<size_t>(1, it - cumulative.begin());
  const double seg = cumulative[i] - cumulative[i - 1];
  const double a = seg > 0 ? (s - cumulative[i - 1]) / seg : 0.0;
  return (1 - a) * dense[i - 1] + a * dense[i];
}

int Panel::edge_index(const std::string& n) const {
  for (size_t i = 0; i < edges.size(); ++i)
    if (edges[i].name == n) return static_cast<int>(i);
  return -1;
}

std::vector<Eigen::Vector2d> Panel::outline() const {
  std::vector<Eigen::Vector2d> out;
  for (const auto& e : edges) out.insert(out.end(), e.dense.begin(), e.dense.end() - 1);
  return out;
}

double Panel::area() const {
  const auto p = outline();
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

int Pattern::panel_index(const std::string& n) const {
  for (size_t i = 0; i < panels.size(); ++i)
    if (panels[i].name == n) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> pattern_sizes(const fs::path& file) {
  const json doc = load_doc(file);
  if (!doc.contains("sizes") || !doc["sizes"].is_array() || doc["sizes"].empty())
    throw InputError(file, "the pattern lists no sizes");
  std::vector<std::string> sizes;
  const JsonFields js = JsonFields(doc, file).at("sizes");
  for (std::size_t k = 0, n = js.array_size(64); k < n; ++k) sizes.push_back(js.at(k).string(32));
  return sizes;
}

std::string default_size(const fs::path& file) {
  const json doc = load_doc(file);
  return JsonFields(doc, file).string("default_size", pattern_sizes(file).front(), 32);
}

Pattern load_pattern(const fs::path& file, const std::string& size) {
  const json doc = load_doc(file);
  const JsonFields j(doc, file);
  Pattern pat;
  pat.source = file;
  pat.size = size;
  std::vector<std::string> sizes;
  {
    const JsonFields js = j.at("sizes");
    for (std::size_t k = 0, n = js.array_size(64); k < n; ++k) sizes.push_back(js.at(k).string(32));
  }
  if (std::find(sizes.begin(), sizes.end(), size) == sizes.end()) {
    std::string list;
    for (const auto& s : sizes) list += (list.empty() ? "" : ", ") + s;
    throw InputError(file, "no size '" + size + "' (the pattern has " + list + ")");
  }
  pat.garment = j.at("garment").string(64);
  pat.fabric = j.at("fabric").string(4096);
  if (j.has("mesh")) pat.edge_length = j.at("mesh").number("edge_length_cm", 0.2, 20.0, 1.0) * kCm;
  pat.seam_tolerance = j.number("seam_tolerance_cm", 0.0, 10.0, 0.3, "cm") * kCm;
  const JsonFields panels = j.at("panels");
  for (std::size_t pi = 0, np = panels.array_size(256); pi < np; ++pi) {
    const JsonFields jp = panels.at(pi);
    Panel panel;
    panel.name = jp.at("name").string(64);
    const std::string where = "panel " + panel.name;
    if (!jp.has("placement") || !jp.at("placement").json().is_object())
      fail(file, where, "the panel has no placement (region and wrap)");
    panel.placement.region = jp.at("placement").string("region", "", 64);
    panel.placement.wrap = jp.at("placement").string("wrap", "", 64);
    panel.placement.top = jp.at("placement").string("top", "", 64);
    panel.placement.top_offset = jp.at("placement").number("top_offset_cm", -100.0, 100.0, 0.0, "cm") * kCm;
    std::map<std::string, Eigen::Vector2d> pts;
    const JsonFields points = jp.at("points");
    for (const std::string& pname : points.keys(10000)) {
      const JsonFields per_size = points.at(pname);
      if (!per_size.has(size)) fail(file, where, "point '" + pname + "' has no coordinates for size " + size);
      const JsonFields xy = per_size.at(size);
      if (!xy.json().is_array() || xy.json().size() != 2 || !xy.json()[0].is_number() || !xy.json()[1].is_number())
        fail(file, where, "point '" + pname + "' must be [x, y] in cm");
      pts[pname] = Eigen::Vector2d(xy.json()[0].get<double>(), xy.json()[1].get<double>()) * kCm;
      if (!pts[pname].allFinite()) fail(file, where, "point '" + pname + "' is not finite");
      // A garment panel fits in a 5 m square; far larger coordinates are a typo or garbage.
      if (pts[pname].cwiseAbs().maxCoeff() > 5.0)
        fail(file, where, "point '" + pname + "' = " + xy.json().dump() + " cm: allowed -500 to 500 cm");
    }
    auto point = [&](const std::string& n, const std::string& edge) -> Eigen::Vector2d {
      auto it = pts.find(n);
      if (it == pts.end()) fail(file, where + ", edge " + edge, "unknown point '" + n + "'");
      return it->second;
    };
    const JsonFields edges = jp.at("edges");
    for (std::size_t ei = 0, ne = edges.array_size(1000); ei < ne; ++ei) {
      const JsonFields je = edges.at(ei);
      Edge e;
      e.name = je.at("name").string(64);
      const std::string ewhere = where + ", edge " + e.name;
      if (panel.edge_index(e.name) >= 0) fail(file, ewhere, "duplicate edge name");
      e.from = je.at("from").string(64);
      Eigen::Vector2d cur = point(e.from, e.name);
      e.dense.push_back(cur);
      std::string last = e.from;
      if (!je.has("path") || !je.at("path").json().is_array() || je.at("path").json().empty()) fail(file, ewhere, "the edge has no path");
      const JsonFields path = je.at("path");
      for (std::size_t k = 0, n = path.array_size(1000); k < n; ++k) {
        const JsonFields piece = path.at(k);
        last = piece.at("to").string(64);
        const Eigen::Vector2d to = point(last, e.name);
        if (piece.has("controls")) {
          const JsonFields c = piece.at("controls");
          if (c.array_size(2) != 2) fail(file, ewhere, "a cubic piece needs exactly 2 control points");
          const Eigen::Vector2d c1 = point(c.at(0).string(64), e.name), c2 = point(c.at(1).string(64), e.name);
          for (int q = 1; q <= kSamplesPerCubic; ++q) e.dense.push_back(bezier(cur, c1, c2, to, double(q) / kSamplesPerCubic));
        } else {
          e.dense.push_back(to);
        }
        if ((to - cur).norm() < 1e-4 && !piece.has("controls"))
          fail(file, ewhere, "degenerate segment: '" + last + "' coincides with the previous point");
        cur = to;
      }
      e.to = last;
      e.cumulative.assign(1, 0.0);
      for (size_t k = 1; k < e.dense.size(); ++k) e.cumulative.push_back(e.cumulative.back() + (e.dense[k] - e.dense[k - 1]).norm());
      panel.edges.push_back(std::move(e));
    }
    if (jp.has("grain") && jp.at("grain").has(size)) {
      // The grain line of this size: [[x0, y0], [x1, y1]] in cm.
      const JsonFields g = jp.at("grain").at(size);
      if (g.array_size(2) != 2) g.fail("must be [[x0, y0], [x1, y1]] in cm");
      for (std::size_t k : {0, 1})
        if (g.at(k).array_size(2) != 2) g.at(k).fail("must be [x, y] in cm");
      panel.grain_from = Eigen::Vector2d(g.at(0).at(0).number(-500, 500, "cm"), g.at(0).at(1).number(-500, 500, "cm")) * kCm;
      panel.grain_to = Eigen::Vector2d(g.at(1).at(0).number(-500, 500, "cm"), g.at(1).at(1).number(-500, 500, "cm")) * kCm;
    }
    pat.panels.push_back(std::move(panel));
  }
  const JsonFields seams = j.at("seams");
  for (std::size_t k = 0, n = seams.array_size(10000); k < n; ++k) {
    const JsonFields js = seams.at(k);
    Seam s;
    auto split = [&](const std::string& ref, std::string& p, std::string& e) {
      const auto dot = ref.find('.');
      if (dot == std::string::npos) fail(file, "seam " + ref, "a seam side must be 'panel.edge'");
      p = ref.substr(0, dot);
      e = ref.substr(dot + 1);
    };
    split(js.at("a").string(130), s.panel_a, s.edge_a);
    split(js.at("b").string(130), s.panel_b, s.edge_b);
    s.reverse = js.boolean("reverse", true);
    s.eased = js.boolean("eased", false);
    pat.seams.push_back(s);
  }
  validate(pat);
  return pat;
}

void validate(const Pattern& pat) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const fs::path& file = pat.source;
  if (pat.panels.empty()) fail(file, "", "the pattern has no panels");
  std::set<std::string> names;
  for (const auto& panel : pat.panels) {
    const std::string where = "panel " + panel.name;
    if (!names.insert(panel.name).second) fail(file, where, "duplicate panel name");
    if (panel.placement.region.empty() || panel.placement.wrap.empty())
      fail(file, where, "the panel has no placement (region and wrap)");
    const auto rw = std::find_if(std::begin(kRegionWraps), std::end(kRegionWraps),
                                 [&](const auto& r) { return panel.placement.region == r.first; });
    if (rw == std::end(kRegionWraps))
      fail(file, where, "unknown placement region '" + panel.placement.region + "' (torso_front, torso_back, arm_left, arm_right, front)");
    std::istringstream wraps(rw->second);
    bool agrees = false;
    for (std::string w; wraps >> w;) agrees = agrees || w == panel.placement.wrap;
    if (!agrees)
      fail(file, where, "placement region '" + panel.placement.region + "' cannot take wrap '" + panel.placement.wrap + "' (it takes: " + rw->second + ")");
    if (!panel.placement.top.empty()) {
      const auto& names = landmark_names();
      if (std::find(names.begin(), names.end(), panel.placement.top) == names.end()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        fail(file, where, "placement top '" + panel.placement.top + "' is not a body landmark (" + list + ")");
      }
      if (panel.placement.wrap == "cylinder_arm") fail(file, where, "a sleeve's placement (cylinder_arm) takes no top");
    }
    if (panel.edges.size() < 2) fail(file, where, "an outline needs at least 2 edges");
    for (size_t i = 0; i < panel.edges.size(); ++i) {
      const Edge& e = panel.edges[i];
      const Edge& next = panel.edges[(i + 1) % panel.edges.size()];
      if (e.length() < 1e-3) fail(file, where + ", edge " + e.name, "degenerate edge (shorter than 1 mm)");
      if (e.to != next.from)
        fail(file, where + ", edge " + e.name,
             "the outline is not closed: the edge ends at '" + e.to + "' but the next edge (" + next.name +
                 ") starts at '" + next.from + "'");
    }
    CGAL::Polygon_2<K> poly;
    for (const auto& p : panel.outline()) poly.push_back(K::Point_2(p.x(), p.y()));
    if (!poly.is_simple()) {
      // Name an offending edge pair for the user.
      std::string pair;
      for (size_t a = 0; a < panel.edges.size() && pair.empty(); ++a)
        for (size_t b = a + 2; b < panel.edges.size() && pair.empty(); ++b) {
          if (a == 0 && b + 1 == panel.edges.size()) continue;
          const auto& ea = panel.edges[a].dense;
          const auto& eb = panel.edges[b].dense;
          for (size_t i = 0; i + 1 < ea.size() && pair.empty(); ++i)
            for (size_t j = 0; j + 1 < eb.size() && pair.empty(); ++j)
              if (CGAL::do_intersect(K::Segment_2({ea[i].x(), ea[i].y()}, {ea[i + 1].x(), ea[i + 1].y()}),
                                     K::Segment_2({eb[j].x(), eb[j].y()}, {eb[j + 1].x(), eb[j + 1].y()})))
                pair = panel.edges[a].name + " and " + panel.edges[b].name;
        }
      fail(file, where, "the outline intersects itself" + (pair.empty() ? std::string() : " (edges " + pair + ")"));
    }
    if (panel.area() <= 0) fail(file, where, "the outline is clockwise; outlines must be counter-clockwise seen from outside");
  }
  std::set<std::pair<std::string, std::string>> used;
  for (const auto& s : pat.seams) {
    const std::string where = "seam " + s.panel_a + "." + s.edge_a + " ~ " + s.panel_b + "." + s.edge_b;
    double len[2];
    int k = 0;
    for (const auto& [p, e] : {std::pair{s.panel_a, s.edge_a}, std::pair{s.panel_b, s.edge_b}}) {
      const int pi = pat.panel_index(p);
      if (pi < 0) fail(file, where, "unknown panel '" + p + "'");
      const int ei = pat.panels[pi].edge_index(e);
      if (ei < 0) fail(file, where, "panel " + p + " has no edge '" + e + "'");
      if (!used.insert({p, e}).second) fail(file, where, "edge " + p + "." + e + " is already in another seam");
      len[k++] = pat.panels[pi].edges[ei].length();
    }
    if (!s.eased && std::abs(len[0] - len[1]) > pat.seam_tolerance) {
      std::ostringstream msg;
      msg.precision(3);
      msg << "seam edges differ in length: " << len[0] * 100 << " cm vs " << len[1] * 100 << " cm (tolerance "
          << pat.seam_tolerance * 100 << " cm; mark the seam \"eased\" if intended)";
      fail(file, where, msg.str());
    }
  }
}

std::string export_size(const fs::path& file, const std::string& size) {
  load_pattern(file, size);  // validates that size
  json doc = load_doc(file);
  doc["sizes"] = json::array({size});
  doc["default_size"] = size;
  for (auto& p : doc["panels"]) {
    for (auto& [name, per_size] : p["points"].items()) per_size = json{{size, per_size[size]}};
    if (p.contains("grain") && p["grain"].contains(size)) p["grain"] = json{{size, p["grain"][size]}};
  }
  if (doc.contains("size_chart_cm") && doc["size_chart_cm"].contains(size))
    doc["size_chart_cm"] = json{{size, doc["size_chart_cm"][size]}};
  return doc.dump(1) + "\n";
}

}  // namespace vfit::patterns
