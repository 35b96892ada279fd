#pragma once
/// \file fabric.hpp
/// Fabric presets: measured physical parameters kept as data files (`data/fabrics/*.json`),
/// after the cloth database of Wang, Ramamoorthi & O'Brien 2011 shipped with ARCSim.
#include <filesystem>
#include <nlohmann/json.hpp>

#include <string>

namespace vfit::sim {

struct Fabric {
  std::string name;
  double density = 0.2;          ///< areal density, kg/m²
  double stretch_warp = 60;      ///< membrane stiffness along the grain, N/m
  double stretch_weft = 40;      ///< membrane stiffness across the grain, N/m
  double shear = 20;             ///< in-plane shear stiffness, N/m
  double bending = 1.5e-5;       ///< bending stiffness, N·m
  double damping = 0.5;          ///< mass-proportional (Rayleigh) damping, 1/s
  double friction = 0.5;         ///< Coulomb friction coefficient against the body
  double thickness = 5e-4;       ///< m (informative; the collision thickness is a sim option)
  double stretch_limit = 0.05;   ///< stretch fraction beyond which the fabric stiffens
  double stiffening = 20;        ///< stiffness factor added beyond stretch_limit
  double compression = 1.0;      ///< compressive / tensile stiffness ratio (below 1: easier buckling)
  /// Compressive strain (fraction) beyond which a compressed spring's tensile stiffness returns:
  /// the soft compression ends where a knit's loops jam, so larger excess must fold. 1 (the
  /// default; key `jamming_strain` absent): never.
  double jamming = 1.0;
};

/// Loads `name` from data_dir()/fabrics/<name>.json, or a path to a JSON file. Throws
/// InputError naming the file for a missing file, a missing key or a non-positive value.
Fabric load_fabric(const std::string& name_or_path);

/// The fabric's parameters under the keys of its file (units in the key names), for sidecars.
nlohmann::json to_json(const Fabric& f);

}  // namespace vfit::sim
