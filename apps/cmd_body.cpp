// `vfit body`: one body, from measurements (the shopper's path) or from slider values.
#include "body_output.hpp"
#include "commands.hpp"

#include "vfit/body/body_fit.hpp"
#include "vfit/body/body_model.hpp"
#include "vfit/body/measurements.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/mesh_io.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/render/renderer.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

namespace vfit::app {

namespace {
struct BodyArgs {
  MeasurementOptions m;
  std::string sliders, output, png;
};
}  // namespace

void add_body_command(CLI::App& app) {
  auto args = std::make_shared<BodyArgs>();
  CLI::App* cmd = app.add_subcommand("body", "Make one body from measurements or slider values and write its mesh.");
  cmd->footer(
      "Examples:\n"
      "  vfit body --height 1.60 --bust 84 --waist 66 --hips 92 -o body.obj\n"
      "  vfit body --sliders sliders.json -o body.ply --png body.png\n"
      "Measurements are fitted within 0.5 cm; requests the model cannot reach are refused.\n"
      "The mesh is the hm08 skin (13,380 vertices, metres, +Y up, feet on y = 0); a sidecar\n"
      "<output>.json holds the sliders, the measurements and the joint positions.");
  add_measurement_options(*cmd, args->m, "body height in metres (e.g. 1.60)");
  cmd->add_option("--sliders", args->sliders, "JSON file of MakeHuman slider values instead of measurements")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "output mesh (.obj, .ply or .glb)")->required();
  cmd->add_option("--png", args->png, "also write a front/side render (PNG)");
  cmd->callback([args] {
    const auto& model = body::BodyModel::shipped();
    const bool by_measure = args->m.given();
    if (by_measure && !args->sliders.empty()) throw InputError("give either measurements or --sliders, not both");
    body::Body b;
    body::BodyParams params;
    body::Measurements m;
    nlohmann::json side;
    const auto t0 = std::chrono::steady_clock::now();
    if (by_measure) {
      const body::FitTargets t = args->m.targets();
      const body::FitResult r = body::fit_body(t, {}, model);
      b = r.body;
      params = r.params;
      m = r.achieved;
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("fitted in %d iterations, %.2f s; largest residual %.2f cm\n", r.iterations, secs, 100 * r.max_residual);
      nlohmann::json req;
      if (t.height) req["height"] = *t.height * 100;
      if (t.bust) req["bust"] = *t.bust * 100;
      if (t.waist) req["waist"] = *t.waist * 100;
      if (t.hips) req["hips"] = *t.hips * 100;
      side["requested_cm"] = req;
      side["max_residual_cm"] = 100 * r.max_residual;
    } else if (!args->sliders.empty()) {
      const nlohmann::json sliders = read_json(args->sliders);
      params = body::body_params_from_json(JsonFields(sliders, args->sliders));
      b = model.build(params);
      m = body::measure(b, model);
    } else {
      b = model.build(params);
      m = body::measure(b, model);
    }
    std::printf("%s\n", format_measurements(m).c_str());
    write_mesh(args->output, b.skin);
    side["sliders"] = body::to_json(params);
    side["measurements_cm"] = body::to_json_cm(m);
    nlohmann::json joints;
    for (const auto& [name, c] : b.joints) joints[name] = {c.x(), c.y(), c.z()};
    side["joints_m"] = joints;
    write_sidecar(args->output, side);
    std::printf("wrote %s (+ .json sidecar)\n", args->output.c_str());
    if (!args->png.empty()) {
      const auto views = body_views(b, 600);
      render::Image img(views[0].width + views[1].width, views[0].height);
      render::blit(img, views[0], 0, 0);
      render::blit(img, views[1], views[0].width, 0);
      render::write_png(args->png, img);
      std::printf("wrote %s\n", args->png.c_str());
    }
  });
}

}  // namespace vfit::app
