#pragma once
// Shared output helpers of the body subcommands.
#include "vfit/body/body_fit.hpp"
#include "vfit/body/body_model.hpp"
#include "vfit/body/measurements.hpp"
#include "vfit/render/image.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace vfit::app {

/// The tape measurements a body can be made from on the command line: --height (m) and
/// --bust, --waist, --hips (cm), as vfit body, vfit predict and vfit fit take them.
struct MeasurementOptions {
  std::optional<double> height, bust, waist, hips;  ///< as given: m, cm, cm, cm
  bool given() const { return height || bust || waist || hips; }
  body::FitTargets targets() const;                  ///< in metres
};
/// Adds the four options to `cmd` (`height_help` documents --height for that command).
void add_measurement_options(CLI::App& cmd, MeasurementOptions& m, const std::string& height_help);

/// "height 159.0  bust 84.3  …" in cm.
std::string format_measurements(const body::Measurements& m);
/// Front and side renders of a body at a common scale (a 2.0 m tall frame), `h` pixels high.
std::vector<render::Image> body_views(const body::Body& b, int h);

/// Writes a PNG of a garment on a body, front and side (400 × 700 pixels each).
void write_fit_png(const std::string& file, const TriMesh& body, const TriMesh& garment);

}  // namespace vfit::app
