// The headless renderer: known scenes give the expected silhouettes, in the expected place for
// each view, with depth and vertex colours honoured. Fails on a flipped axis, a wrong framing
// or a lost depth test.
#include "vfit/render/renderer.hpp"

#include <gtest/gtest.h>

using namespace vfit;
using namespace vfit::render;

namespace {
/// An axis-aligned box [lo, hi] as 12 outward triangles.
TriMesh box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << (i & 1 ? hi.x() : lo.x()), (i & 2 ? hi.y() : lo.y()), (i & 4 ? hi.z() : lo.z());
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3,  // z = lo
      4, 5, 6, 5, 7, 6,     // z = hi
      0, 1, 4, 1, 5, 4,     // y = lo
      2, 6, 3, 3, 6, 7,     // y = hi
      0, 4, 2, 2, 4, 6,     // x = lo
      1, 3, 5, 3, 7, 5;     // x = hi
  return m;
}

bool background(const Image& img, int x, int y) {
  const Rgb c = img.at(x, y);
  return c.r == 255 && c.g == 255 && c.b == 255;
}

/// Share of non-background pixels, and their centroid in image coordinates (x right, y down), 0..1.
struct Coverage {
  double share = 0, cx = 0, cy = 0;
};
Coverage coverage(const Image& img) {
  Coverage c;
  long n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (!background(img, x, y)) {
        ++n;
        c.cx += x + 0.5;
        c.cy += y + 0.5;
      }
  c.share = double(n) / (img.width * img.height);
  if (n) {
    c.cx /= n * double(img.width);
    c.cy /= n * double(img.height);
  }
  return c;
}

RenderOptions framed(View v) {
  RenderOptions o;
  o.width = o.height = 120;
  o.view = v;
  o.box_min = Eigen::Vector3d(0, 0, 0);
  o.box_max = Eigen::Vector3d(1, 1, 1);
  return o;
}
}  // namespace

TEST(Render, AFramedSquareFillsTheImageUpToTheMargin) {
  // The unit cube framed on itself: its front face covers (1 / 1.04)² of a square image (the
  // frame's 4 % margin, 2 % each side).
  const TriMesh cube = box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  const Coverage c = coverage(render::render({{&cube, {90, 120, 200}, {}}}, framed(View::Front)));
  EXPECT_NEAR(c.share, 1 / (1.04 * 1.04), 0.02);
  EXPECT_NEAR(c.cx, 0.5, 0.01);
  EXPECT_NEAR(c.cy, 0.5, 0.01);
}

TEST(Render, EachViewPutsAnOffCentreBoxWhereItsAxesSay) {
  // A small box in the upper corner at +x, +y, +z of the framed unit cube.
  const TriMesh b = box(Eigen::Vector3d(0.6, 0.6, 0.6), Eigen::Vector3d(0.9, 0.9, 0.9));
  const std::vector<RenderItem> items = {{&b, {200, 80, 60}, {}}};
  const Coverage front = coverage(render::render(items, framed(View::Front)));  // seen from +z: x right, y up
  EXPECT_NEAR(front.share, 0.09 / (1.04 * 1.04), 0.01);
  EXPECT_GT(front.cx, 0.6);
  EXPECT_LT(front.cy, 0.4);  // image rows run downwards
  const Coverage back = coverage(render::render(items, framed(View::Back)));  // from −z: +x on the left
  EXPECT_LT(back.cx, 0.4);
  EXPECT_LT(back.cy, 0.4);
  const Coverage side = coverage(render::render(items, framed(View::Side)));  // from +x: +z (the front) on the left
  EXPECT_LT(side.cx, 0.4);
  EXPECT_LT(side.cy, 0.4);
  EXPECT_NEAR(side.share, front.share, 0.01);
}

TEST(Render, TheNearerSurfaceHidesTheFartherAndVertexColoursShow) {
  // Two overlapping squares seen from the front: the one at larger z (nearer) is drawn first and
  // must still win over the farther one drawn after it.
  const TriMesh near_box = box(Eigen::Vector3d(0.2, 0.2, 0.8), Eigen::Vector3d(0.8, 0.8, 0.9));
  const TriMesh far_box = box(Eigen::Vector3d(0.1, 0.1, 0.1), Eigen::Vector3d(0.9, 0.9, 0.2));
  const std::vector<Rgb> red(8, Rgb{230, 20, 20});
  const Image img = render::render({{&near_box, {0, 0, 0}, red}, {&far_box, {20, 20, 230}, {}}}, framed(View::Front));
  const Rgb centre = img.at(60, 60), corner = img.at(16, 104);  // inside both / only in the far one
  EXPECT_GT(centre.r, 2 * centre.b) << int(centre.r) << " " << int(centre.b);
  EXPECT_GT(corner.b, 2 * corner.r) << int(corner.r) << " " << int(corner.b);
}

TEST(Render, TheColourMapRunsFromBlueToRedAndClamps) {
  Eigen::VectorXd v(4);
  v << 0, 10, 20, 40;
  const auto c = colormap(v, 20);
  EXPECT_EQ(c[0].b, 255);
  EXPECT_EQ(c[0].r, 0);
  EXPECT_EQ(c[2].r, 255);
  EXPECT_EQ(c[2].b, 0);
  EXPECT_EQ(c[3].r, c[2].r);  // above vmax: clamped to red
  EXPECT_EQ(c[3].b, c[2].b);
  EXPECT_GT(c[1].g, 200);     // the middle is green-yellow
}
