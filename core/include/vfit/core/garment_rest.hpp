#pragma once
/// \file garment_rest.hpp
/// What a fit report needs of a garment besides its draped positions: the flat (sewing-pattern)
/// shape of every triangle in its panel's grain frame, the fabric's membrane stiffness, and which
/// vertices are the hem and the sleeve ends. A rule carries it (rule.hpp, version 3), so that a
/// prediction can be measured against its pattern without the pattern file or a mesher.
///
/// The grain frame of a triangle: u along its panel's grain line (the warp), v across it (the
/// weft), in the panel's plane, metres. A triangle (x0, x1, x2) has the rest edge vectors
/// e1 = x1 − x0 and e2 = x2 − x0 in that frame: rest row f = (e1u, e1v, e2u, e2v).
#include "vfit/core/hash.hpp"
#include "vfit/core/mesh.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace vfit {

using RowMatrixX4d = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

/// Vertex features of a garment (GarmentRest::feature).
/// SleevePanel: any other vertex of an arm panel (a sleeve), measured against the arms.
enum class GarmentFeature : int { None = 0, Hem = 1, SleeveEndLeft = 2, SleeveEndRight = 3, SleevePanel = 4 };
/// True for the vertices of arm panels (sleeves and their ends).
inline bool on_sleeve(int feature) { return feature >= 2; }

struct GarmentRest {
  RowMatrixX4d rest;          ///< #F×4, per (welded) face: rest edges e1, e2 in the grain frame, m
  Eigen::VectorXi feature;    ///< #V, GarmentFeature per (welded) vertex
  std::string fabric;         ///< preset name (data/fabrics)
  double stretch_warp = 0;    ///< N/m, membrane stiffness along the grain
  double stretch_weft = 0;    ///< N/m, across the grain
  double shear = 0;           ///< N/m, in-plane shear
  double stretch_limit = 0;   ///< strain beyond which the fabric stiffens (fraction)
  std::string pattern_hash;   ///< FNV-1a of the pattern file the garment was meshed from (hex)
  nlohmann::json size_chart;  ///< the size's row of the pattern's size chart (cm), may be null
  bool empty() const { return rest.rows() == 0; }
  /// Throws InputError("<what>: …") unless sizes agree with `faces` / `vertices` and values are finite.
  void validate(int faces, int vertices, const std::string& what) const;
};

}  // namespace vfit
