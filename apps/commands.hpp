#pragma once
/// \file commands.hpp
/// One registration function per `vfit` subcommand; each adds its options to the CLI11 app and
/// sets a callback. Callbacks throw vfit::Error on bad input; main() turns that into exit code 1.
#include "validators.hpp"

#include <CLI/CLI.hpp>

namespace vfit::refine {
struct RefineOptions;
}

namespace vfit::app {

void add_body_command(CLI::App& app);
void add_bodies_command(CLI::App& app);
void add_pattern_command(CLI::App& app);
void add_sim_command(CLI::App& app);
void add_drape_command(CLI::App& app);
void add_dataset_command(CLI::App& app);
void add_train_command(CLI::App& app);
void add_predict_command(CLI::App& app);
void add_refine_command(CLI::App& app);
void add_table1_command(CLI::App& app);
void add_fit_command(CLI::App& app);
void add_serve_command(CLI::App& app);
/// The refinement options shared by `vfit refine` and `vfit predict`.
void add_refine_options(CLI::App& cmd, refine::RefineOptions& options);

}  // namespace vfit::app
