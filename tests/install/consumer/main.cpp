// Uses an installed vfit: the data and patterns from the installed prefix, a body from the model,
// its measurements, a meshed garment with its rest shape.
#include "vfit/body/body_model.hpp"
#include "vfit/body/measurements.hpp"
#include "vfit/core/paths.hpp"
#include "vfit/sim/garment.hpp"

#include <cstdio>

int main() {
  vfit::set_data_dir(VFIT_DATA);
  vfit::set_pattern_dir(VFIT_PATTERNS);
  std::printf("data %s\npatterns %s\n", vfit::data_dir().c_str(), vfit::pattern_dir().c_str());
  const auto& model = vfit::body::BodyModel::shipped();
  const auto body = model.build(vfit::body::BodyParams{});
  const auto m = vfit::body::measure(body, model);
  std::printf("body %d vertices, bust %.1f cm\n", body.skin.num_vertices(), 100 * m.bust);
  const auto g = vfit::sim::make_garment(vfit::pattern_dir() / "tshirt.json", "M", 0.05);
  const auto rest = vfit::sim::rest_shape(g, vfit::pattern_dir() / "tshirt.json");
  std::printf("tshirt M %d welded vertices, %ld rest triangles\n", g.welded_vertices(), static_cast<long>(rest.rest.rows()));
  return 0;
}
