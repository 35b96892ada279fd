#include "vfit/sim/fabric.hpp"

#include "vfit/core/error.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/core/sidecar.hpp"

#include <cmath>

namespace vfit::sim {

Fabric load_fabric(const std::string& name) {
  std::filesystem::path file = name;
  if (file.extension() != ".json") file = data_dir() / "fabrics" / (name + ".json");
  if (!std::filesystem::exists(file)) throw InputError(file, "no such fabric preset");
  const auto j = read_json(file);
  Fabric f;
  f.name = j.value("name", file.stem().string());
  auto get = [&](const char* key, double& out, bool positive) {
    if (!j.contains(key) || !j[key].is_number()) throw InputError(file, std::string("fabric needs a number '") + key + "'");
    out = j[key].get<double>();
    if (!std::isfinite(out) || (positive ? out <= 0 : out < 0))
      throw InputError(file, std::string("fabric value '") + key + "' must be " + (positive ? "positive" : "≥ 0"));
  };
  get("density_kg_per_m2", f.density, true);
  get("stretch_warp_N_per_m", f.stretch_warp, true);
  get("stretch_weft_N_per_m", f.stretch_weft, true);
  get("shear_N_per_m", f.shear, true);
  get("bending_N_m", f.bending, true);
  get("damping_per_s", f.damping, false);
  get("friction", f.friction, false);
  if (j.contains("thickness_m")) get("thickness_m", f.thickness, true);
  if (j.contains("stretch_limit")) get("stretch_limit", f.stretch_limit, true);
  if (j.contains("stiffening")) get("stiffening", f.stiffening, false);
  if (j.contains("compression")) get("compression", f.compression, true);
  return f;
}

}  // namespace vfit::sim
