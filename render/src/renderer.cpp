#include "vfit/render/renderer.hpp"

#include "vfit/core/error.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <mutex>

namespace vfit::render {

namespace {
std::mutex g_gl_mutex;  // one OSMesa context at a time in this process
}

Image render(const std::vector<RenderItem>& items, const RenderOptions& opt) {
  std::lock_guard lock(g_gl_mutex);
  Eigen::Vector3d lo = opt.box_min, hi = opt.box_max;
  if ((hi - lo).norm() == 0) {
    lo.setConstant(1e30);
    hi.setConstant(-1e30);
    for (const auto& it : items) {
      const auto [a, b] = bounding_box(it.mesh->V);
      lo = lo.cwiseMin(a);
      hi = hi.cwiseMax(b);
    }
  }
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!ctx) throw Error("render: cannot create an OSMesa context");
  std::vector<std::uint8_t> rgba(static_cast<size_t>(opt.width) * opt.height * 4);
  if (!OSMesaMakeCurrent(ctx, rgba.data(), GL_UNSIGNED_BYTE, opt.width, opt.height)) {
    OSMesaDestroyContext(ctx);
    throw Error("render: cannot bind the OSMesa buffer");
  }
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // top row first, like Image

  glViewport(0, 0, opt.width, opt.height);
  glClearColor(opt.background.r / 255.f, opt.background.g / 255.f, opt.background.b / 255.f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_NORMALIZE);

  // Orthographic frame around the box, keeping the aspect ratio, 4 % margin.
  const Eigen::Vector3d c = 0.5 * (lo + hi), ext = hi - lo;
  const double horiz = opt.view == View::Side ? ext.z() : ext.x();
  const double aspect = double(opt.width) / opt.height;
  double half_h = 0.52 * std::max(ext.y(), horiz / aspect);
  double half_w = half_h * aspect;
  const double depth = ext.norm() + 1.0;
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(-half_w, half_w, -half_h, half_h, -depth, depth);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  if (opt.view == View::Side) glRotated(-90, 0, 1, 0);  // look from the character's left (+X)
  if (opt.view == View::Back) glRotated(180, 0, 1, 0);
  glTranslated(-c.x(), -c.y(), -c.z());

  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  const GLfloat amb[] = {0.25f, 0.25f, 0.25f, 1}, d0[] = {0.7f, 0.7f, 0.7f, 1}, d1[] = {0.3f, 0.3f, 0.35f, 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, amb);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, d0);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, d1);
  glPushMatrix();
  glLoadIdentity();  // lights fixed to the camera
  const GLfloat p0[] = {0.4f, 0.7f, 1.0f, 0}, p1[] = {-0.6f, 0.2f, 0.5f, 0};
  glLightfv(GL_LIGHT0, GL_POSITION, p0);
  glLightfv(GL_LIGHT1, GL_POSITION, p1);
  glPopMatrix();
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glShadeModel(GL_SMOOTH);

  for (const auto& it : items) {
    const TriMesh& m = *it.mesh;
    const RowMatrixX3d N = vertex_normals(m.V, m.F);
    glBegin(GL_TRIANGLES);
    glColor3ub(it.color.r, it.color.g, it.color.b);
    for (int f = 0; f < m.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int v = m.F(f, k);
        if (!it.vertex_colors.empty()) glColor3ub(it.vertex_colors[v].r, it.vertex_colors[v].g, it.vertex_colors[v].b);
        glNormal3d(N(v, 0), N(v, 1), N(v, 2));
        glVertex3d(m.V(v, 0), m.V(v, 1), m.V(v, 2));
      }
    glEnd();
  }
  glFinish();
  Image img(opt.width, opt.height);
  for (size_t i = 0, n = static_cast<size_t>(opt.width) * opt.height; i < n; ++i)
    for (int k = 0; k < 3; ++k) img.rgb[3 * i + k] = rgba[4 * i + k];
  OSMesaDestroyContext(ctx);
  return img;
}

Image body_view(const TriMesh& body, const TriMesh* garment, const std::vector<Rgb>& garment_colors, int width, int height,
                View view) {
  RenderOptions ro;
  ro.width = width;
  ro.height = height;
  ro.view = view;
  ro.box_min = Eigen::Vector3d(-0.5, -0.02, -0.5);
  ro.box_max = Eigen::Vector3d(0.5, 1.85, 0.5);
  std::vector<RenderItem> items = {{&body, {222, 190, 170}, {}}};
  if (garment) items.push_back({garment, {70, 110, 190}, garment_colors});
  return render(items, ro);
}

std::vector<Rgb> colormap(const Eigen::VectorXd& values, double vmax) {
  std::vector<Rgb> out(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double t = std::clamp(vmax > 0 ? values(i) / vmax : 0.0, 0.0, 1.0);
    // blue (0) → cyan → yellow → red (1)
    const double r = std::clamp(2.0 * t - 0.5, 0.0, 1.0), g = std::clamp(1.5 - std::abs(2.0 * t - 1.0) * 1.5, 0.0, 1.0),
                 b = std::clamp(1.0 - 2.0 * t + 0.5, 0.0, 1.0);
    out[i] = {static_cast<std::uint8_t>(255 * r), static_cast<std::uint8_t>(255 * g), static_cast<std::uint8_t>(255 * b)};
  }
  return out;
}

Image colour_bar(int height, double vmax, const std::string& caption) {
  const int bar_w = 24, top = 30, bottom = 12;
  const int width = std::max(bar_w + 70, text_width(caption, 2) + 10);
  Image img(width, height);
  draw_text(img, 4, 6, caption, {0, 0, 0}, 2);
  const int h = height - top - bottom;
  Eigen::VectorXd v(1);
  for (int y = 0; y < h; ++y) {
    v[0] = vmax * (1.0 - double(y) / std::max(h - 1, 1));
    const Rgb c = colormap(v, vmax)[0];
    for (int x = 0; x < bar_w; ++x) img.set(8 + x, top + y, c);
  }
  for (int k = 0; k <= 2; ++k) {
    const double value = vmax * (1.0 - k / 2.0);
    char buf[32];
    std::snprintf(buf, sizeof buf, value >= 10 ? "%.0f" : value >= 1 ? "%.1f" : "%.2f", value);
    const int y = top + (h - 1) * k / 2;
    for (int x = 0; x < 5; ++x) img.set(8 + bar_w + x, y, {0, 0, 0});
    draw_text(img, 8 + bar_w + 8, std::max(0, y - 6), buf, {0, 0, 0}, 2);
  }
  return img;
}

Image contact_sheet(const std::vector<SheetCell>& cells, int columns, const std::string& title) {
  if (cells.empty()) return Image(1, 1);
  int cell_w = 0, cell_h = 0;
  for (const auto& c : cells) {
    int w = 0, h = 0;
    for (const auto& im : c.images) {
      w += im.width;
      h = std::max(h, im.height);
    }
    cell_w = std::max(cell_w, w);
    cell_h = std::max(cell_h, h);
  }
  constexpr int label_h = 16, pad = 6, title_h = 30;
  const int rows = (static_cast<int>(cells.size()) + columns - 1) / columns;
  Image sheet(columns * (cell_w + pad) + pad, title_h + rows * (cell_h + label_h + pad) + pad);
  draw_text(sheet, pad, 8, title, {0, 0, 0}, 2);
  for (size_t i = 0; i < cells.size(); ++i) {
    const int x = pad + static_cast<int>(i % columns) * (cell_w + pad);
    const int y = title_h + static_cast<int>(i / columns) * (cell_h + label_h + pad);
    int xx = x;
    for (const auto& im : cells[i].images) {
      blit(sheet, im, xx, y);
      xx += im.width;
    }
    draw_text(sheet, x + 2, y + cell_h + 3, cells[i].label, cells[i].label_color, 1);
  }
  return sheet;
}

}  // namespace vfit::render
