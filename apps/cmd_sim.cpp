// `vfit sim SCENE.json`: the cloth simulator on a general scene.
#include "commands.hpp"
#include "frame_writer.hpp"

#include "vfit/core/mesh_io.hpp"
#include "vfit/core/progress.hpp"
#include "vfit/core/sidecar.hpp"
#include "vfit/sim/scene.hpp"

#include <cstdio>
#include <memory>

namespace vfit::app {

void add_sim_command(CLI::App& app) {
  struct Args {
    std::string scene, output, frames;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("sim", "Run the cloth simulator on a scene file (cloth, obstacles, pins, fabric).");
  cmd->footer("Scene format: sim/include/vfit/sim/scene.hpp; examples in sim/scenes/.");
  cmd->add_option("SCENE", a->scene, "scene JSON")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->output, "final cloth mesh (.obj, .ply, .glb)")->required();
  cmd->add_option("--frames", a->frames, "folder for intermediate frames (frame_NNNN.ply, every 0.1 s)");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress bar");
  cmd->callback([a] {
    const sim::Scene scene = sim::load_scene(a->scene);
    const auto sim_ptr = sim::make_simulator(scene);
    sim::ClothSimulator& simulator = *sim_ptr;
    const sim::RestRule rule = sim::run_rule(scene);
    ProgressBar bar("simulating", static_cast<long>(rule.max_time * 1000), !a->quiet);
    FrameWriter frames(a->frames);
    long shown = 0;
    const auto stats = sim::run_to_rest(simulator, rule, [&](const sim::ClothStepper& s) {
      const long now = static_cast<long>(s.time() * 1000);  // ms of simulated time
      bar.advance(now - shown);
      shown = now;
      frames(s);
      return true;
    });
    bar.finish();
    write_mesh(a->output, TriMesh{simulator.positions(), simulator.model().faces});
    nlohmann::json side = sim::to_json(stats);
    side["scene"] = a->scene;
    side["vertices"] = simulator.model().num_vertices;
    side["max_strain"] = simulator.strain().first;
    side["mean_strain"] = simulator.strain().second;
    write_sidecar(a->output, side);
    std::printf("%s after %.2f s simulated (%d steps, %d rollbacks) in %.2f s wall; max speed %.2g m/s\n",
                stats.converged ? "at rest" : "not converged", stats.simulated_time, stats.steps, stats.rollbacks,
                stats.wall_time, stats.max_speed);
    std::printf("wrote %s\n", a->output.c_str());
  });
}

}  // namespace vfit::app
