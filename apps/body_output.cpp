#include "body_output.hpp"

#include "validators.hpp"
#include "vfit/render/renderer.hpp"

#include <cstdio>

namespace vfit::app {

body::FitTargets MeasurementOptions::targets() const {
  body::FitTargets t;
  t.height = height;
  if (bust) t.bust = *bust / 100;
  if (waist) t.waist = *waist / 100;
  if (hips) t.hips = *hips / 100;
  return t;
}

void add_measurement_options(CLI::App& cmd, MeasurementOptions& m, const std::string& height_help) {
  cmd.add_option("--height", m.height, height_help)->check(in_range(0.5, 2.5));
  cmd.add_option("--bust", m.bust, "bust girth in cm")->check(in_range(30.0, 200.0));
  cmd.add_option("--waist", m.waist, "waist girth in cm")->check(in_range(30.0, 200.0));
  cmd.add_option("--hips", m.hips, "hip girth in cm")->check(in_range(30.0, 200.0));
}

std::string format_measurements(const body::Measurements& m) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "height %.1f  bust %.1f  underbust %.1f  waist %.1f  hips %.1f  shoulders %.1f  arm %.1f  inseam %.1f (cm)",
                100 * m.height, 100 * m.bust, 100 * m.underbust, 100 * m.waist, 100 * m.hips, 100 * m.shoulder_width,
                100 * m.arm_length, 100 * m.inseam);
  return buf;
}

std::vector<render::Image> body_views(const body::Body& b, int h) {
  render::RenderOptions opt;
  opt.height = h;
  opt.width = h / 2;
  opt.box_min = Eigen::Vector3d(-0.5, 0.0, -0.5);
  opt.box_max = Eigen::Vector3d(0.5, 1.9, 0.5);
  const std::vector<render::RenderItem> items = {{&b.skin, {222, 190, 170}, {}}};
  std::vector<render::Image> out;
  opt.view = render::View::Front;
  out.push_back(render::render(items, opt));
  opt.view = render::View::Side;
  out.push_back(render::render(items, opt));
  return out;
}

void write_fit_png(const std::string& file, const TriMesh& body, const TriMesh& garment) {
  render::RenderOptions ro;
  ro.width = 400;
  ro.height = 700;
  const std::vector<render::RenderItem> items = {{&body, {222, 190, 170}, {}}, {&garment, {70, 110, 190}, {}}};
  render::Image img(2 * ro.width, ro.height);
  ro.view = render::View::Front;
  render::blit(img, render::render(items, ro), 0, 0);
  ro.view = render::View::Side;
  render::blit(img, render::render(items, ro), ro.width, 0);
  render::write_png(file, img);
}

}  // namespace vfit::app
