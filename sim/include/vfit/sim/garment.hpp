#pragma once
/// \file garment.hpp
/// A garment ready to simulate: the meshed panels of one pattern size concatenated into one
/// vertex set (panel order, then each panel's vertex order), their material-space rest shape,
/// the faces and the stitches. The vertex count and order are the same for every body.
#include "vfit/core/garment_rest.hpp"
#include "vfit/core/mesh.hpp"
#include "vfit/patterns/panel_mesh.hpp"
#include "vfit/sim/fabric.hpp"
#include "vfit/sim/welding.hpp"

#include <string>
#include <utility>
#include <vector>

namespace vfit::sim {

struct Garment {
  patterns::Pattern pattern;
  patterns::MeshedPattern meshed;
  Fabric fabric;
  RowMatrixX3d rest;   ///< #V×3 material coordinates (x, y, 0), m
  RowMatrixX3i faces;  ///< #F×3
  RowMatrixX3d grain;  ///< #F×3 warp direction of each face in material space: its panel's grain line
  std::vector<std::pair<int, int>> stitches;  ///< global vertex pairs
  std::vector<int> panel_of;                  ///< panel index of each vertex
  /// The seams welded (welding.hpp): the vertex set of drapes, datasets and predictions.
  Welding welding;
  RowMatrixX3i welded_faces;  ///< `faces` on the welded vertices

  int welded_vertices() const { return welding.count; }
  /// The welded mesh of garment positions X (#V×3): each seam vertex once, at its copies' mean.
  TriMesh welded(const RowMatrixX3d& X) const { return TriMesh{welding.weld(X), welded_faces}; }
};

/// The garment's flat shape on its welded faces in each panel's grain frame, its fabric's
/// membrane stiffness and its features (the torso panels' edges named "hem" are the hem, the
/// arm panels' "hem" edges the sleeve ends, the arm panels' other vertices sleeve vertices), for
/// fit reports. `pattern_file` (may be empty) gives
/// the pattern's identity hash and size chart row.
GarmentRest rest_shape(const Garment& garment, const std::filesystem::path& pattern_file = {});
/// Loads, meshes (`edge_length` m, 0 = the pattern's default) and assembles a garment.
Garment make_garment(const std::filesystem::path& pattern_file, const std::string& size, double edge_length = 0);
/// The same from a pattern already loaded at its size (e.g. another meshing of a garment).
Garment make_garment(const patterns::Pattern& pattern, double edge_length = 0);

}  // namespace vfit::sim
