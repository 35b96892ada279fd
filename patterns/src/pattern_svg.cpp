#include "vfit/patterns/pattern_svg.hpp"

#include "vfit/patterns/pattern.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

namespace vfit::patterns {

namespace {
const char* kSeamColours[] = {"#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4", "#42d4f4",
                              "#f032e6", "#9a6324", "#469990", "#800000", "#808000", "#000075"};
const char* kSizeDash[] = {"4,3", "", "8,3", "2,2", "6,2,2,2"};
}  // namespace

std::string pattern_svg(const std::filesystem::path& file, const std::string& highlight_in) {
  const auto sizes = pattern_sizes(file);
  const std::string highlight = highlight_in.empty() ? default_size(file) : highlight_in;
  std::vector<Pattern> pats;
  for (const auto& s : sizes) pats.push_back(load_pattern(file, s));
  const Pattern& main = pats[std::find(sizes.begin(), sizes.end(), highlight) - sizes.begin()];
  // Seam colour of each (panel, edge).
  std::map<std::pair<std::string, std::string>, std::string> colour;
  for (size_t i = 0; i < main.seams.size(); ++i) {
    const char* c = kSeamColours[i % std::size(kSeamColours)];
    colour[{main.seams[i].panel_a, main.seams[i].edge_a}] = c;
    colour[{main.seams[i].panel_b, main.seams[i].edge_b}] = c;
  }
  // Layout: panels side by side, each in a column as wide as its largest size (cm units).
  constexpr double cm = 100.0, margin = 6.0;
  std::vector<double> x0;
  double x = margin, ymax = 0;
  for (size_t p = 0; p < main.panels.size(); ++p) {
    double lo = 1e9, hi = -1e9;
    for (const auto& pat : pats)
      for (const auto& q : pat.panels[p].outline()) {
        lo = std::min(lo, q.x() * cm);
        hi = std::max(hi, q.x() * cm);
        ymax = std::max(ymax, q.y() * cm);
      }
    x0.push_back(x - lo);
    x += hi - lo + margin;
  }
  const double width = x, height = ymax + 2 * margin + 8;
  std::ostringstream svg;
  svg.precision(5);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width * 4 << "\" height=\"" << height * 4
      << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << margin << "\" y=\"4\" font-size=\"2.6\">" << main.garment << " — sizes";
  for (size_t s = 0; s < sizes.size(); ++s) svg << " " << sizes[s] << (sizes[s] == highlight ? "*" : "");
  svg << " (grading nest, * bold; units cm; matching colours = seams)</text>\n";
  auto Y = [&](double y) { return height - margin - y * cm; };
  for (size_t s = 0; s < pats.size(); ++s) {
    const bool bold = sizes[s] == highlight;
    for (size_t p = 0; p < pats[s].panels.size(); ++p) {
      const Panel& panel = pats[s].panels[p];
      for (const auto& e : panel.edges) {
        auto it = colour.find({panel.name, e.name});
        const std::string c = it == colour.end() ? "#000000" : it->second;
        svg << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"" << (bold ? 0.35 : 0.12) << "\"";
        if (!bold && kSizeDash[s % std::size(kSizeDash)][0]) svg << " stroke-dasharray=\"" << kSizeDash[s % 5] << "\" opacity=\"0.7\"";
        svg << " points=\"";
        for (const auto& q : e.dense) svg << x0[p] + q.x() * cm << "," << Y(q.y()) << " ";
        svg << "\"/>\n";
        if (bold) {
          const auto mid = e.at(0.5);
          svg << "<text x=\"" << x0[p] + mid.x() * cm << "\" y=\"" << Y(mid.y()) << "\" font-size=\"1.6\" fill=\"" << c
              << "\" text-anchor=\"middle\">" << e.name << "</text>\n";
        }
      }
      if (bold) {
        const auto& a = panel.grain_from;
        const auto& b = panel.grain_to;
        svg << "<line x1=\"" << x0[p] + a.x() * cm << "\" y1=\"" << Y(a.y()) << "\" x2=\"" << x0[p] + b.x() * cm
            << "\" y2=\"" << Y(b.y()) << "\" stroke=\"#888\" stroke-width=\"0.2\" marker-end=\"url(#arrow)\"/>\n";
        const Eigen::Vector2d c = 0.5 * (a + b);
        svg << "<text x=\"" << x0[p] + c.x() * cm + 1 << "\" y=\"" << Y(c.y()) << "\" font-size=\"2.2\">" << panel.name
            << " (" << panel.placement.region << ")</text>\n";
      }
    }
  }
  svg << "<defs><marker id=\"arrow\" markerWidth=\"4\" markerHeight=\"4\" refX=\"2\" refY=\"2\" orient=\"auto\">"
         "<path d=\"M0,0 L4,2 L0,4 z\" fill=\"#888\"/></marker></defs>\n</svg>\n";
  return svg.str();
}

}  // namespace vfit::patterns
