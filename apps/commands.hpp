#pragma once
/// \file commands.hpp
/// One registration function per `vfit` subcommand; each adds its options to the CLI11 app and
/// sets a callback. Callbacks throw vfit::Error on bad input; main() turns that into exit code 1.
#include <CLI/CLI.hpp>

namespace vfit::app {

void add_body_command(CLI::App& app);
void add_bodies_command(CLI::App& app);
void add_pattern_command(CLI::App& app);
void add_sim_command(CLI::App& app);
void add_drape_command(CLI::App& app);

}  // namespace vfit::app
