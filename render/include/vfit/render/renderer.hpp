#pragma once
/// \file renderer.hpp
/// Headless shaded rendering of triangle meshes with Mesa's OSMesa (software OpenGL, no display
/// or GPU needed): orthographic views, two directional lights, smooth shading, optional
/// per-vertex colours (e.g. an error colour map).
#include "vfit/core/mesh.hpp"
#include "vfit/render/image.hpp"

#include <Eigen/Core>

#include <vector>

namespace vfit::render {

enum class View { Front, Side, Back };

struct RenderItem {
  const TriMesh* mesh = nullptr;
  Rgb color{200, 200, 200};
  std::vector<Rgb> vertex_colors;  ///< optional, one per vertex
};

struct RenderOptions {
  int width = 256, height = 512;  ///< pixels
  View view = View::Front;
  /// World-space box to frame (min, max corners); when empty, the items' bounding box.
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();
  Rgb background{255, 255, 255};
};

/// Renders the items; throws Error if no OSMesa context can be created.
Image render(const std::vector<RenderItem>& items, const RenderOptions& options);

/// A body alone or with a garment (optionally coloured per vertex), in vfit's skin and cloth
/// colours, framed on one fixed box around a standing body (x, z in ±0.5 m, y from −0.02 to
/// 1.85 m), so that renders of different bodies and garments line up side by side.
Image body_view(const TriMesh& body, const TriMesh* garment, const std::vector<Rgb>& garment_colors, int width, int height,
                View view = View::Front);

/// A blue→red colour map of `values` over [0, vmax].
std::vector<Rgb> colormap(const Eigen::VectorXd& values, double vmax);

/// A vertical colour bar of `colormap` over [0, vmax], `height` pixels tall, with tick labels
/// (0, vmax/2, vmax) and a caption above (e.g. "stretch %").
Image colour_bar(int height, double vmax, const std::string& caption);
/// A labelled grid: each entry is a list of images drawn side by side in one cell, with the
/// label underneath.
struct SheetCell {
  std::vector<Image> images;
  std::string label;
  Rgb label_color{0, 0, 0};
};
Image contact_sheet(const std::vector<SheetCell>& cells, int columns, const std::string& title);

}  // namespace vfit::render
