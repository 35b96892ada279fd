#pragma once
// Shared output helpers of the body subcommands.
#include "vfit/body/body_model.hpp"
#include "vfit/body/measurements.hpp"
#include "vfit/render/image.hpp"

#include <string>
#include <vector>

namespace vfit::app {

/// "height 159.0  bust 84.3  …" in cm.
std::string format_measurements(const body::Measurements& m);
/// Front and side renders of a body at a common scale (a 2.0 m tall frame), `h` pixels high.
std::vector<render::Image> body_views(const body::Body& b, int h);

/// Writes a PNG of a garment on a body, front and side (400 × 700 pixels each).
void write_fit_png(const std::string& file, const TriMesh& body, const TriMesh& garment);

}  // namespace vfit::app
