#pragma once
/// \file pattern.hpp
/// A sewing pattern of one size: flat panels with named edges, and seams pairing edges.
///
/// The file format (one JSON file per garment holding every size) is documented in
/// `patterns/FORMAT.md`. Files hold centimetres; a loaded `Pattern` holds metres.
/// Each panel is seen from outside the garment; its outline is counter-clockwise.
#include <Eigen/Core>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vfit::patterns {

/// Where a panel goes on the body and how it is wrapped before sewing.
/// Where a panel goes before sewing and how it is laid there; the simulator's placement
/// strategies (sim/placement.hpp) read it. `region` and `wrap` must agree (`validate`):
/// torso_front / torso_back take cylinder_front / cylinder_back (the torso wrap), arm_left /
/// arm_right take cylinder_arm (the limb tube), front takes flat.
struct Placement {
  std::string region;      ///< "torso_front", "torso_back", "arm_left", "arm_right", "front"
  std::string wrap;        ///< "cylinder_front", "cylinder_back", "cylinder_arm", "flat"
  std::string top;         ///< torso wrap, flat: body landmark the panel top goes to ("": above the shoulders)
  double top_offset = 0;   ///< m, added to that landmark's height (the format's top_offset_cm)
};

/// A named, open boundary curve of a panel: a chain of straight and cubic Bézier pieces.
struct Edge {
  std::string name;
  std::string from, to;                 ///< names of its end points
  std::vector<Eigen::Vector2d> dense;   ///< fine polyline of the curve (m), from start to end
  std::vector<double> cumulative;       ///< arc length at each dense point (m)

  double length() const { return cumulative.empty() ? 0.0 : cumulative.back(); }
  /// The point at normalised arc length t ∈ [0, 1].
  Eigen::Vector2d at(double t) const;
};

struct Panel {
  std::string name;
  Placement placement;
  std::vector<Edge> edges;              ///< the closed outline, counter-clockwise
  Eigen::Vector2d grain_from = Eigen::Vector2d::Zero(), grain_to = Eigen::Vector2d::UnitY();  ///< m

  int edge_index(const std::string& name) const;  ///< -1 when absent
  /// The outline as one closed polyline (dense points, without repeating the start).
  std::vector<Eigen::Vector2d> outline() const;
  double area() const;                  ///< m², positive for counter-clockwise
};

/// Two edges sewn together. With `reverse`, the start of `a` meets the end of `b`.
struct Seam {
  std::string panel_a, edge_a, panel_b, edge_b;
  bool reverse = true;
  bool eased = false;  ///< lengths may differ (the longer side is eased in)
};

struct Pattern {
  std::filesystem::path source;
  std::string garment;       ///< e.g. "tshirt"
  std::string size;          ///< e.g. "XL"
  std::string fabric;        ///< fabric preset name (data/fabrics/<name>.json)
  double edge_length = 0.01; ///< m, default meshing resolution of the file
  double seam_tolerance = 0.003;  ///< m, allowed seam length mismatch
  std::vector<Panel> panels;
  std::vector<Seam> seams;

  int panel_index(const std::string& name) const;  ///< -1 when absent
};

/// The sizes a pattern file holds, in file order.
std::vector<std::string> pattern_sizes(const std::filesystem::path& file);
/// The file's default size.
std::string default_size(const std::filesystem::path& file);

/// Loads one size of a pattern file and validates it (see validate()). Throws InputError naming
/// the file, panel and edge.
Pattern load_pattern(const std::filesystem::path& file, const std::string& size);

/// Checks a loaded pattern: outlines closed, not self-intersecting, counter-clockwise, no
/// degenerate edge; every panel placed; seams name existing panels and edges, use each edge once
/// and have equal lengths within `seam_tolerance` unless eased. Throws InputError.
void validate(const Pattern& pattern);

/// The pattern of one size as a standalone pattern file (JSON text, centimetres).
std::string export_size(const std::filesystem::path& file, const std::string& size);

}  // namespace vfit::patterns
