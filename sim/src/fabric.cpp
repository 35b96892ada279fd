#include "vfit/sim/fabric.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/json_fields.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/core/sidecar.hpp"

#include <cmath>

namespace vfit::sim {

Fabric load_fabric(const std::string& name) {
  std::filesystem::path file = name;
  if (file.extension() != ".json") file = data_dir() / "fabrics" / (name + ".json");
  if (!std::filesystem::exists(file)) throw InputError(file, "no such fabric preset");
  const auto doc = read_json(file);
  const JsonFields j(doc, file);
  Fabric f;
  f.name = j.string("name", file.stem().string());
  // Ranges wide enough for any woven or knit fabric (../shared/REFERENCE.md, fabric parameters).
  f.density = j.at("density_kg_per_m2").number(1e-3, 10, "kg/m²");
  f.stretch_warp = j.at("stretch_warp_N_per_m").number(1e-3, 1e7, "N/m");
  f.stretch_weft = j.at("stretch_weft_N_per_m").number(1e-3, 1e7, "N/m");
  f.shear = j.at("shear_N_per_m").number(1e-3, 1e7, "N/m");
  f.bending = j.at("bending_N_m").number(1e-12, 1, "N·m");
  f.damping = j.at("damping_per_s").number(0, 1e3, "1/s");
  f.friction = j.at("friction").number(0, 10);
  f.thickness = j.number("thickness_m", 1e-5, 0.05, f.thickness, "m");
  f.stretch_limit = j.number("stretch_limit", 1e-4, 10, f.stretch_limit);
  f.stiffening = j.number("stiffening", 0, 1e4, f.stiffening);
  f.compression = j.number("compression", 1e-6, 1, f.compression);
  f.jamming = j.number("jamming_strain", 1e-3, 1, f.jamming);
  return f;
}

nlohmann::json to_json(const Fabric& f) {
  nlohmann::json j = {{"name", f.name},
          {"density_kg_per_m2", f.density},
          {"stretch_warp_N_per_m", f.stretch_warp},
          {"stretch_weft_N_per_m", f.stretch_weft},
          {"shear_N_per_m", f.shear},
          {"bending_N_m", f.bending},
          {"damping_per_s", f.damping},
          {"friction", f.friction},
          {"thickness_m", f.thickness},
          {"stretch_limit", f.stretch_limit},
          {"stiffening", f.stiffening},
          {"compression", f.compression}};
  // Only where it acts: a fabric without it keeps the parameters (and the datasets' identity) it had.
  if (f.jamming < 1) j["jamming_strain"] = f.jamming;
  return j;
}

}  // namespace vfit::sim
