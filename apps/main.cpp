// The `vfit` command line: one subcommand per pipeline stage.
#include "commands.hpp"

#include "vfit/core/blas_threads.hpp"
#include "vfit/core/error.hpp"
#include "vfit/core/paths.hpp"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{"vfit — learned garment simulation for virtual fitting.\n"
               "Bodies, sewing patterns, cloth simulation, learned deformation rules and refinement."};
  vfit::set_blas_threads(1);  // parallel across jobs, not inside BLAS calls (see blas_threads.hpp)
  app.set_version_flag("--version", [] {
    return "vfit " + vfit::version_string() + "\ndata: " + vfit::data_dir().string() + "\npatterns: " + vfit::pattern_dir().string();
  });
  app.require_subcommand(1);
  vfit::app::add_body_command(app);
  vfit::app::add_bodies_command(app);
  vfit::app::add_pattern_command(app);
  vfit::app::add_sim_command(app);
  vfit::app::add_drape_command(app);
  vfit::app::add_dataset_command(app);
  vfit::app::add_train_command(app);
  vfit::app::add_predict_command(app);
  vfit::app::add_refine_command(app);
  vfit::app::add_table1_command(app);
  vfit::app::add_fit_command(app);
  vfit::app::add_serve_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print and succeed; every other parse error is bad input: exit 1, as
    // for a bad file (CLI11's own codes, 100 and up, are not documented to users).
    const int code = app.exit(e);
    return code == 0 ? 0 : 1;
  } catch (const vfit::Error& e) {
    std::fprintf(stderr, "vfit: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vfit: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
