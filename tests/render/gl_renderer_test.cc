// Tests the OSMesa backend (render/gl_renderer) and the PNG writer (render/png_writer): a lit sphere where render::project() puts it in the colour of the lighting equation, translucent blending and depth, polylines where projected and their width across the line, determinism (also on two threads), a golden frame, PNG round trips, FrameWriter, and the errors.
#include "render/gl_renderer.h"

#include <gtest/gtest.h>

#include <iostream>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "render/hud.h"
#include "render/png_writer.h"
#include "render/scene.h"
#include "support/temp_dir.h"

namespace kytoon::render {
namespace {

// Tolerances, in 8-bit colour levels unless said otherwise.
// Clear colour and unlit flat colours: the float -> 8-bit conversion rounds to nearest, and
// the supersampling box filter of equal samples is exact; 1 level covers a driver that
// truncates instead.
constexpr int kFlat = 1;
// Alpha blending of flat colours: the blend is done in 8-bit fixed point (one rounding per
// blend, +-0.5 level each, at most two blends stacked here) plus the box filter's rounding.
constexpr int kBlend = 2;
// A lit pixel against the lighting equation evaluated at the projected point: the sampled
// pixel's centre is up to 0.71 px from that point, which on the test sphere (1.5 m radius,
// 0.045 m per pixel at 8.5 m) is 0.021 rad of surface; the diffuse term changes by at most
// 0.65 * 0.021 = 0.014 of full scale (3.5 levels). Gouraud interpolation across a facet of
// 2 pi / 32 = 0.2 rad departs from the exact cosine by <= 0.65 * 0.2^2 / 8 = 0.003 (0.8
// level); 8-bit rounding 0.5. Total 4.8, so 6.
constexpr int kLit = 6;
// Golden frame (tests/data/golden/README.md), measured with this renderer. A sub-pixel change
// in rasterisation (another Mesa/LLVM) flips edge samples: on a 45 degree edge two of the 4
// samples of the ordered 2x2 grid flip at once, moving that pixel by half the edge's contrast
// (79 to 110 levels on the tether), so no bound on the single worst pixel would be meaningful.
// Instead: the mean absolute difference per channel (0.24 for a 0.1 px shift of the whole
// picture, 0.97 for 0.38 px; 1.4 to 3.3 for a missing tether, a missing small sphere or a
// wrong shell alpha), and the share of pixels off by more than 24 levels in some channel
// (0.5 % for a 0.1 px shift, 1.5 % for the missing tether, 2.1 % for the missing sphere).
constexpr double kGoldenMean = 1.0;
constexpr int kGoldenLevels = 24;
constexpr double kGoldenShare = 0.01;

constexpr int kW = 160, kH = 120;

std::uint8_t level(float v) {
  return static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(v, 0.0f, 1.0f)));
}

// |image(x, y) - expected| <= tol per RGB channel, with a readable failure.
::testing::AssertionResult pixel_near(const Image& image, int x, int y, const Rgb& expected,
                                      int tol) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height)
    return ::testing::AssertionFailure() << "pixel (" << x << ", " << y << ") outside the image";
  const std::uint8_t* p = image.pixel(x, y);
  const int want[3] = {level(expected.r), level(expected.g), level(expected.b)};
  for (int c = 0; c < 3; ++c)
    if (std::abs(p[c] - want[c]) > tol)
      return ::testing::AssertionFailure()
             << "pixel (" << x << ", " << y << ") is (" << int(p[0]) << ", " << int(p[1]) << ", "
             << int(p[2]) << "), expected (" << want[0] << ", " << want[1] << ", " << want[2]
             << ") +- " << tol;
  return ::testing::AssertionSuccess();
}

// The pixel that contains the projection of world point p.
struct Pixel {
  int x, y;
};
Pixel pixel_of(const Camera& camera, const Vec3f& p) {
  const Projected q = project(camera, kW, kH, p);
  return {static_cast<int>(std::floor(q.x)), static_cast<int>(std::floor(q.y))};
}

Mesh sphere(const Vec3f& centre, float radius, int slices, int stacks, Rgb colour) {
  Mesh m;
  m.colour = colour;
  const float pi = std::numbers::pi_v<float>;
  for (int i = 0; i <= stacks; ++i) {
    const float theta = pi * static_cast<float>(i) / static_cast<float>(stacks);
    for (int j = 0; j <= slices; ++j) {
      const float phi = 2.0f * pi * static_cast<float>(j) / static_cast<float>(slices);
      const Vec3f n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                    std::cos(theta));
      m.positions.push_back(centre + radius * n);
      m.normals.push_back(n);
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(i * (slices + 1) + j); };
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// An unlit rectangle in the plane y = const (facing the test camera), x in [x0, x1], z in
// [z0, z1].
Mesh rectangle(float y, float x0, float x1, float z0, float z1, Rgb colour, float alpha = 1.0f) {
  Mesh m;
  m.positions = {Vec3f(x0, y, z0), Vec3f(x1, y, z0), Vec3f(x1, y, z1), Vec3f(x0, y, z1)};
  m.indices = {0, 1, 2, 0, 2, 3};
  m.colour = colour;
  m.alpha = alpha;
  m.unlit = true;
  return m;
}

// The camera of every test: 10 m from the plane y = 0, level, looking along +y at altitude
// 20 m. Image right is world -x, image up is world -z.
Camera test_camera() {
  Camera c;
  c.eye = {0, -10, -20};
  c.target = {0, 0, -20};
  return c;
}

// Every test frame sets its camera, light and background here rather than taking the
// defaults of scene.h, which the scene builders may retune: the golden frame and the
// predicted colours depend on them. The light comes from above, in front and from the image's
// right.
Frame3d base_frame() {
  Frame3d f;
  f.camera = test_camera();
  f.light.direction = {-0.4f, -0.5f, -0.75f};
  f.light.ambient = 0.35f;
  f.light.diffuse = 0.65f;
  f.light.specular = 0.15f;
  f.background = {0.93f, 0.95f, 0.97f};
  return f;
}

// Off-centre on purpose (up and to the image's left), so that a flipped or mirrored image
// puts background where the sphere is predicted.
const Vec3f kSphereCentre(1.0f, 0.0f, -21.0f);
constexpr float kSphereRadius = 1.5f;
const Rgb kBalloon{0.85f, 0.35f, 0.2f};

Frame3d sphere_frame() {
  Frame3d f = base_frame();
  f.meshes.push_back(sphere(kSphereCentre, kSphereRadius, 32, 16, kBalloon));
  return f;
}

// The fixed-function lighting equation of gl_renderer.h at a surface point of normal n.
Rgb lit(const Rgb& c, const Vec3f& n, const Frame3d& f) {
  const Vec3f l = f.light.direction.normalized();
  const Vec3f v = (f.camera.eye - f.camera.target).normalized();  // infinite viewer
  const Vec3f h = (l + v).normalized();
  const float diffuse = f.light.ambient + f.light.diffuse * std::max(0.0f, n.dot(l));
  const float specular = f.light.specular * std::pow(std::max(0.0f, n.dot(h)), 32.0f);
  return {c.r * diffuse + specular, c.g * diffuse + specular, c.b * diffuse + specular};
}

struct AaCase {
  int antialias;
  AntialiasMethod method;
};

class GlRendererAa : public ::testing::TestWithParam<AaCase> {
 protected:
  OffscreenRenderer renderer_{kW, kH, GetParam().antialias, GetParam().method};
};

// (a) The sphere is where project() says, in the colour of the lighting equation; the
// corners and a point beside it are background.
TEST_P(GlRendererAa, LitSphereWhereProjected) {
  const Frame3d f = sphere_frame();
  const Image image = renderer_.render(f);
  ASSERT_EQ(image.width, kW);
  ASSERT_EQ(image.height, kH);
  ASSERT_EQ(image.rgba.size(), static_cast<std::size_t>(kW * kH * 4));

  // The surface point facing the camera, and its normal.
  const Vec3f n = (f.camera.eye - kSphereCentre).normalized();
  const Vec3f front = kSphereCentre + kSphereRadius * n;
  const Pixel pc = pixel_of(f.camera, front);
  EXPECT_TRUE(pixel_near(image, pc.x, pc.y, lit(kBalloon, n, f), kLit));
  // Lower on the sphere (world +z is down), turned away from the light: darker, as the
  // equation says, and further down the image. (Not higher up: there the specular peak,
  // 0.15 (n.h)^32, is too sharp for Gouraud shading on 0.2 rad facets to match closely.)
  const Vec3f n_down = (n + Vec3f(0, 0, 0.6f)).normalized();
  const Pixel pd = pixel_of(f.camera, kSphereCentre + kSphereRadius * n_down);
  EXPECT_TRUE(pixel_near(image, pd.x, pd.y, lit(kBalloon, n_down, f), kLit));
  EXPECT_GT(pd.y, pc.y + 10);

  for (const Pixel corner : {Pixel{0, 0}, Pixel{kW - 1, 0}, Pixel{0, kH - 1}, Pixel{kW - 1, kH - 1}})
    EXPECT_TRUE(pixel_near(image, corner.x, corner.y, f.background, kFlat));
  // Beside the sphere, 1 m or more from its outline (>= 20 px), on either side and below:
  // background.
  for (const Vec3f& p_world : {Vec3f(-2.5f, 0, -21), Vec3f(3.6f, 0, -21), Vec3f(1, 0, -18.5f)}) {
    const Pixel p = pixel_of(f.camera, p_world);
    EXPECT_TRUE(pixel_near(image, p.x, p.y, f.background, kFlat));
  }
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) ASSERT_EQ(image.rgba[i], 255) << i;
}

// (b) A translucent mesh blends over an opaque one and over the background; translucent
// meshes are depth-tested but do not write depth.
TEST_P(GlRendererAa, TranslucentBlends) {
  Frame3d f = base_frame();
  const Rgb red{1, 0, 0}, green{0, 1, 0}, blue{0, 0, 1};
  f.meshes.push_back(rectangle(0.0f, -1, 1, -21, -19, red));
  // Blue in front (y = -1), drawn first, half over the red square and half over background.
  f.meshes.push_back(rectangle(-1.0f, -2, 0, -20.8f, -19.2f, blue, 0.5f));
  // Green between blue and red, drawn after blue: shows under blue because blue wrote no depth.
  f.meshes.push_back(rectangle(-0.5f, -1.6f, -0.4f, -20.4f, -19.6f, green, 0.5f));
  // Behind the red square: hidden by the depth test.
  f.meshes.push_back(rectangle(1.0f, 0.3f, 0.7f, -21.5f, -18.5f, green, 0.5f));
  const Image image = renderer_.render(f);

  const auto over = [](const Rgb& top, float a, const Rgb& below) {
    return Rgb{a * top.r + (1 - a) * below.r, a * top.g + (1 - a) * below.g,
               a * top.b + (1 - a) * below.b};
  };
  // Points are chosen >= 3 px inside the regions they test (0.05 m a pixel at 10 m).
  // Blue over red, outside green (its ray meets green's plane at z = -20.63 < -20.4).
  const Pixel p_blue_red = pixel_of(f.camera, Vec3f(-0.5f, -1.0f, -20.6f));
  EXPECT_TRUE(pixel_near(image, p_blue_red.x, p_blue_red.y, over(blue, 0.5f, red), kBlend));
  // Blue over background (its ray passes left of red and of green).
  const Pixel p_blue_bg = pixel_of(f.camera, Vec3f(-1.8f, -1.0f, -20.6f));
  EXPECT_TRUE(pixel_near(image, p_blue_bg.x, p_blue_bg.y, over(blue, 0.5f, f.background), kBlend));
  // Green drawn after blue, over red: green over (blue over red).
  const Pixel p_stack = pixel_of(f.camera, Vec3f(-0.7f, -0.5f, -20.0f));
  EXPECT_TRUE(pixel_near(image, p_stack.x, p_stack.y, over(green, 0.5f, over(blue, 0.5f, red)),
                         kBlend));
  // Red alone, and red where the green square behind it would be: pure red.
  const Pixel p_red = pixel_of(f.camera, Vec3f(0.7f, 0, -19.5f));
  EXPECT_TRUE(pixel_near(image, p_red.x, p_red.y, red, kFlat));
  const Pixel p_hidden = pixel_of(f.camera, Vec3f(0.5f, 1.0f, -20.5f));
  EXPECT_TRUE(pixel_near(image, p_hidden.x, p_hidden.y, red, kFlat));
  // The hidden green's part beyond the red square is not hidden: green over background.
  const Pixel p_below = pixel_of(f.camera, Vec3f(0.5f, 1.0f, -18.7f));
  EXPECT_TRUE(pixel_near(image, p_below.x, p_below.y, over(green, 0.5f, f.background), kBlend));
}

// (c) Polylines land where projected, are width_px wide in output pixels at every
// antialiasing, and are hidden behind opaque meshes.
TEST_P(GlRendererAa, PolylinesWhereProjectedAndWide) {
  Frame3d f = base_frame();
  // Altitude of a horizontal line in the plane y = 0 that projects to row centre 60.5, so that
  // a 3 px line covers rows 59..61 exactly (y is linear in z on that plane).
  const float y20 = project(f.camera, kW, kH, Vec3f(0, 0, -20)).y;
  const float y21 = project(f.camera, kW, kH, Vec3f(0, 0, -21)).y;
  const float z = -20.0f - (60.5f - y20) / (y21 - y20);
  Polyline line;
  line.colour = {0.1f, 0.2f, 0.9f};
  line.width_px = 3.0f;
  line.points = {Vec3f(3, 0, z), Vec3f(0, 0, z), Vec3f(-3, 0, z)};
  f.lines.push_back(line);
  // A sloped two-segment line, and a line behind an opaque square.
  Polyline vee;
  vee.colour = {0.9f, 0.1f, 0.1f};
  vee.width_px = 3.0f;
  vee.points = {Vec3f(2.5f, 0, -22), Vec3f(1.5f, 0, -20.5f), Vec3f(0.5f, 0, -22)};
  f.lines.push_back(vee);
  const Rgb grey{0.5f, 0.5f, 0.5f};
  f.meshes.push_back(rectangle(0.0f, -2.5f, -1.5f, -22.5f, -21.5f, grey));
  Polyline hidden;
  hidden.colour = {0, 0, 0};
  hidden.width_px = 3.0f;
  hidden.points = {Vec3f(-1.5f, 1.0f, -23), Vec3f(-2.5f, 1.0f, -21)};
  f.lines.push_back(hidden);
  const Image image = renderer_.render(f);

  ASSERT_NEAR(project(f.camera, kW, kH, Vec3f(0, 0, z)).y, 60.5f, 1e-3f);  // float rounding
  for (float x : {-2.0f, -0.5f, 0.7f, 2.2f}) {
    const Pixel p = pixel_of(f.camera, Vec3f(x, 0, z));
    EXPECT_EQ(p.y, 60);
    for (int dy = -1; dy <= 1; ++dy) EXPECT_TRUE(pixel_near(image, p.x, p.y + dy, line.colour, kBlend));
    // Two pixels beyond the 1.5 px half width: background.
    for (int dy : {-3, 3}) EXPECT_TRUE(pixel_near(image, p.x, p.y + dy, f.background, kFlat));
  }
  // The vee: the midpoint of each segment is on the line. (A 3 px line at a slope covers
  // its centre pixel fully.)
  for (int s = 0; s < 2; ++s) {
    const Vec3f mid = 0.5f * (vee.points[s] + vee.points[s + 1]);
    const Pixel p = pixel_of(f.camera, mid);
    EXPECT_TRUE(pixel_near(image, p.x, p.y, vee.colour, kBlend)) << "segment " << s;
  }
  // The hidden line's midpoint projects inside the square: the square's colour.
  const Pixel ph = pixel_of(f.camera, 0.5f * (hidden.points[0] + hidden.points[1]));
  EXPECT_TRUE(pixel_near(image, ph.x, ph.y, grey, kFlat));
}

// (c) width_px is measured across the line, whatever its slope (GL's own wide lines without
// multisampling measure it along the minor axis: 29 % thinner at 45 degrees).
TEST_P(GlRendererAa, PolylineWidthAcrossTheLine) {
  for (const float width : {2.0f, 4.0f}) {
    for (const float degrees : {30.0f, 60.0f}) {
      Frame3d f = base_frame();
      f.background = {1, 1, 1};
      const float a = degrees * std::numbers::pi_v<float> / 180.0f;
      Polyline line;
      line.colour = {0, 0, 0};
      line.width_px = width;
      // Through the image centre, sloped `degrees` from the horizontal (image x = world -x).
      line.points = {Vec3f(3 * std::cos(a), 0, -20 + 3 * std::sin(a)),
                     Vec3f(-3 * std::cos(a), 0, -20 - 3 * std::sin(a))};
      f.lines.push_back(line);
      const Image image = renderer_.render(f);
      // The line's area in rows 50..70 (it crosses all of them, ends far outside) is
      // width * 21 / sin(a): width = coverage * sin(a) / 21.
      double coverage = 0;
      for (int y = 50; y <= 70; ++y)
        for (int x = 0; x < kW; ++x) coverage += (255 - image.pixel(x, y)[0]) / 255.0;
      // Coverage is quantised to 1 / antialias^2 of a pixel at each edge crossing, but at these
      // slopes the crossings fall at phases spread over a pixel, so the errors average out
      // over the 21 rows; 0.1 px (2.5 % of 4 px) bounds what is left.
      EXPECT_NEAR(coverage * std::sin(a) / 21.0, width, 0.1) << degrees << " degrees";
    }
  }
}

// (d) The same frame gives the same bytes, again and from another renderer.
TEST_P(GlRendererAa, Deterministic) {
  Frame3d f = sphere_frame();
  Mesh shell = sphere(kSphereCentre, 2.0f, 24, 12, {0.6f, 0.8f, 1.0f});
  shell.alpha = 0.3f;
  f.meshes.push_back(shell);
  Polyline line;
  line.points = {Vec3f(4, 0, -15), Vec3f(1, 0, -19.5f), Vec3f(-3, 1, -25)};
  line.width_px = 2.0f;
  f.lines.push_back(line);
  const Image a = renderer_.render(f);
  const Image b = renderer_.render(f);
  OffscreenRenderer other(kW, kH, GetParam().antialias, GetParam().method);
  const Image c = other.render(f);
  EXPECT_TRUE(a.rgba == b.rgba);
  EXPECT_TRUE(a.rgba == c.rgba);
}

// Renderers on two threads at once give the bytes one gives alone (gl_renderer.h: distinct
// renderers may run on distinct threads).
// (f) An inset is drawn into its own rectangle: cleared to its own background, seen by its
// own camera with the rectangle's aspect, over the frame; outside it the frame is untouched.
TEST_P(GlRendererAa, InsetDrawsItsOwnViewInItsRectangle) {
  Frame3d f = base_frame();
  const Rgb red{1, 0, 0}, blue{0, 0, 1}, green{0, 1, 0};
  f.meshes.push_back(rectangle(0.0f, -20, 20, -40, 0, red));  // fills the frame
  Inset in;
  in.viewport = {96, 64, 48, 36};  // output pixels from the top-left corner
  in.frame = base_frame();
  in.frame.background = blue;
  // A 2 m green square at the inset camera's target: the middle of the inset (11 px across:
  // 0.175 m a pixel at 10 m on a 36 px high view).
  in.frame.meshes.push_back(rectangle(0.0f, -1.0f, 1.0f, -21.0f, -19.0f, green));
  f.insets.push_back(in);
  const Image image = renderer_.render(f);
  // Outside the rectangle: the frame's red. Inside, away from the square: the inset's blue.
  EXPECT_TRUE(pixel_near(image, 90, 70, red, kFlat));
  EXPECT_TRUE(pixel_near(image, 150, 100, red, kFlat));
  EXPECT_TRUE(pixel_near(image, 98, 66, blue, kFlat));
  EXPECT_TRUE(pixel_near(image, 141, 97, blue, kFlat));
  // The square where the inset camera projects it on a 48 x 36 image, offset by the
  // rectangle's corner: its centre, and pixels 2 px either side of its projected edge.
  const Projected centre = project(in.frame.camera, 48, 36, Vec3f(0, 0, -20));
  const Projected corner = project(in.frame.camera, 48, 36, Vec3f(1.0f, 0, -21.0f));
  EXPECT_NEAR(centre.x, 24.0f, 1e-3f);  // the middle of the inset (float rounding)
  EXPECT_TRUE(pixel_near(image, 96 + static_cast<int>(centre.x), 64 + static_cast<int>(centre.y),
                         green, kFlat));
  const int half = static_cast<int>(std::abs(corner.x - centre.x));
  ASSERT_GE(half, 3);
  EXPECT_TRUE(pixel_near(image, 96 + 24 + half + 2, 64 + 18, blue, kFlat));  // just outside
  EXPECT_TRUE(pixel_near(image, 96 + 24 + half - 2, 64 + 18, green, kFlat));  // just inside
  // A rectangle partly outside the image is clipped, not refused.
  f.insets[0].viewport = {140, 100, 48, 36};
  const Image clipped = renderer_.render(f);
  EXPECT_TRUE(pixel_near(clipped, 150, 110, blue, kFlat));
  EXPECT_TRUE(pixel_near(clipped, 130, 110, red, kFlat));
}

// (g) point_alpha fades a line along its length, linearly between its points: from the
// line's colour at a factor of 1 to the background at 0 (blended as alpha "over": kBlend).
TEST_P(GlRendererAa, PointAlphaFadesALineAlongItsLength) {
  Frame3d f = base_frame();
  Polyline line;
  line.colour = {0.1f, 0.2f, 0.9f};
  line.width_px = 5.0f;
  line.points = {Vec3f(3, 0, -20), Vec3f(0, 0, -20), Vec3f(-3, 0, -20)};
  line.point_alpha = {1.0f, 0.5f, 0.0f};
  f.lines.push_back(line);
  const Image image = renderer_.render(f);
  const auto over = [&](float a) {
    return Rgb{a * line.colour.r + (1 - a) * f.background.r,
               a * line.colour.g + (1 - a) * f.background.g,
               a * line.colour.b + (1 - a) * f.background.b};
  };
  // The factor is interpolated linearly along the line (parallel to the image, so in metres
  // as on the image): 1/6 per metre, so half a pixel (0.025 m at 10 m) between the sampled
  // pixel's centre and the point moves it by 0.004, under one level of the line's contrast
  // with the background (about 220 levels): kBlend + 1.
  for (const float x : {2.9f, 1.5f, 0.0f, -1.5f, -2.9f}) {
    const float a = 0.5f + x / 6.0f;  // 1 at x = 3 m, 0 at x = -3 m
    const Pixel p = pixel_of(f.camera, Vec3f(x, 0, -20));
    EXPECT_TRUE(pixel_near(image, p.x, p.y, over(a), kBlend + 1)) << "x " << x;
  }
}

// (h) depth_bias: a translucent copy lying exactly on an opaque surface (same vertices,
// a plane sloped in depth) shows over all of it; without the bias the depth test (GL_LESS)
// hides the copy where the depths are equal.
TEST_P(GlRendererAa, DepthBiasShowsACoincidentTranslucentCopyOverTheSurface) {
  Frame3d f = base_frame();
  Mesh surface;
  surface.positions = {Vec3f(-2, -1, -21.5f), Vec3f(2, 1, -21.5f), Vec3f(2, 1, -18.5f),
                       Vec3f(-2, -1, -18.5f)};
  surface.indices = {0, 1, 2, 0, 2, 3};
  surface.colour = {1, 0, 0};
  surface.unlit = true;
  Mesh copy = surface;
  copy.colour = {0, 0, 1};
  copy.alpha = 0.5f;
  const Rgb blended{0.5f, 0.0f, 0.5f};
  for (const bool biased : {true, false}) {
    copy.depth_bias = biased ? 2.0f : 0.0f;
    f.meshes = {surface, copy};
    const Image image = renderer_.render(f);
    int shown = 0, total = 0;
    for (float x = -1.6f; x <= 1.6f; x += 0.2f)
      for (float z = -21.2f; z <= -18.8f; z += 0.2f) {
        const Pixel p = pixel_of(f.camera, Vec3f(x, 0.5f * x, z));
        ++total;
        shown += pixel_near(image, p.x, p.y, blended, kBlend) ? 1 : 0;
      }
    if (biased) {
      EXPECT_EQ(shown, total);  // the copy over every sampled point
    } else {
      EXPECT_LT(shown, total);  // the fault the bias removes
    }
  }
}

// The heads-up display and an inset's frame (render/hud.h), on plain black images.
Image black_image(int w, int h) {
  Image im;
  im.width = w;
  im.height = h;
  im.rgba.assign(static_cast<std::size_t>(w) * h * 4, 0);
  for (std::size_t i = 3; i < im.rgba.size(); i += 4) im.rgba[i] = 255;
  return im;
}

bool untouched(const Image& im, int x, int y) {
  const std::uint8_t* p = im.pixel(x, y);
  return p[0] == 0 && p[1] == 0 && p[2] == 0;
}

// A line too long for the image is drawn smaller, whole: the backdrop ends before the
// image's right edge (the last column is untouched) yet covers most of the width.
TEST(HeadsUpDisplay, ALineTooLongForTheImageShrinksToFit) {
  Image im = black_image(240, 320);
  // 50 characters: 480 px at the 16 px font of 720 px; fits 240 px at 7.5 px, above the
  // 6 px least font.
  const std::string line(50, 'x');
  draw_hud(im, {"t = 1.000 s", line});
  for (int y = 0; y < 40; ++y) EXPECT_TRUE(untouched(im, 239, y)) << "row " << y;
  int drawn = 0;
  for (int x = 0; x < 240; ++x) drawn += !untouched(im, x, 10);
  EXPECT_GT(drawn, 200);  // the backdrop spans the width (less its margins)
}

// The inset's border lies just inside its rectangle, the caption above it, moved left where
// it would cross the image's right edge; the inside of the rectangle is left as it was.
TEST(HeadsUpDisplay, InsetFrameBorderInsideAndCaptionAbove) {
  Image im = black_image(320, 180);
  const Viewport v{220, 110, 90, 60};
  draw_inset_frame(im, v, "whole system, side view");
  // The border: the rectangle's edge pixels dark grey, the pixel inside the 1 px border
  // (2 px at 720 px high, rounded to 1 at 180) untouched, the inside untouched.
  EXPECT_FALSE(untouched(im, 220, 140));
  EXPECT_FALSE(untouched(im, 309, 140));
  EXPECT_FALSE(untouched(im, 265, 110));
  EXPECT_FALSE(untouched(im, 265, 169));
  EXPECT_TRUE(untouched(im, 265, 140));
  EXPECT_TRUE(untouched(im, 222, 112));
  // The caption: drawn above the rectangle, within the image.
  int above = 0;
  for (int y = 90; y < 110; ++y)
    for (int x = 0; x < 320; ++x) above += !untouched(im, x, y);
  EXPECT_GT(above, 100);
  for (int y = 90; y < 110; ++y) EXPECT_TRUE(untouched(im, 319, y)) << "row " << y;
}

TEST(GlRenderer, TwoThreadsAtOnce) {
  const Frame3d f = sphere_frame();
  const Image alone = OffscreenRenderer(kW, kH, 2).render(f);
  std::vector<Image> images(2);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      OffscreenRenderer renderer(kW, kH, 2);
      for (int i = 0; i < 5; ++i) images[t] = renderer.render(f);
    });
  for (std::thread& t : threads) t.join();
  EXPECT_TRUE(images[0].rgba == alone.rgba);
  EXPECT_TRUE(images[1].rgba == alone.rgba);
}

INSTANTIATE_TEST_SUITE_P(Antialiasing, GlRendererAa,
                         ::testing::Values(AaCase{1, AntialiasMethod::supersample},
                                           AaCase{2, AntialiasMethod::supersample},
                                           AaCase{3, AntialiasMethod::supersample},
                                           AaCase{2, AntialiasMethod::multisample}),
                         [](const ::testing::TestParamInfo<AaCase>& p) {
                           return std::string(p.param.method == AntialiasMethod::supersample
                                                  ? "Supersample"
                                                  : "Multisample") +
                                  std::to_string(p.param.antialias);
                         });

// The small fixed scene of the golden frame: the lit sphere, a translucent shell round it,
// a tether-like polyline from its bottom, an unlit band behind and a small blue lit sphere.
Frame3d golden_frame() {
  Frame3d f = sphere_frame();
  Mesh shell = sphere(kSphereCentre, 2.1f, 32, 16, {0.6f, 0.8f, 1.0f});
  shell.alpha = 0.35f;
  f.meshes.push_back(shell);
  f.meshes.push_back(rectangle(2.0f, -6, 6, -17.5f, -16.5f, {0.55f, 0.6f, 0.5f}));
  f.meshes.push_back(sphere(Vec3f(-2.5f, 0.5f, -19.0f), 0.6f, 24, 12, {0.2f, 0.4f, 0.8f}));
  Polyline tether;
  tether.colour = {0.35f, 0.35f, 0.35f};
  tether.width_px = 2.5f;  // wide enough that no pixel holds both of its edges
  for (int i = 0; i <= 20; ++i) {
    const float s = static_cast<float>(i) / 20.0f;
    tether.points.emplace_back(kSphereCentre.x() - 5.0f * s, 0.0f,
                               kSphereCentre.z() + kSphereRadius + 4.0f * s * s);
  }
  f.lines.push_back(tether);
  return f;
}

// (e) The golden frame of tests/data/golden/README.md. KYTOON_UPDATE_GOLDEN=1 rewrites it
// first (the comparison then runs against the new file).
TEST(GlRenderer, GoldenFrame) {
  const std::filesystem::path golden =
      std::filesystem::path(KYTOON_TEST_DATA_DIR) / "golden" / "gl_smoke.png";
  OffscreenRenderer renderer(kW, kH, 2);
  const Image actual = renderer.render(golden_frame());
  if (const char* update = std::getenv("KYTOON_UPDATE_GOLDEN"); update && *update == '1') {
    write_png(golden, actual);
    std::cout << "rewrote " << golden << "\n";
  }
  ASSERT_TRUE(std::filesystem::exists(golden))
      << golden << " is missing; run with KYTOON_UPDATE_GOLDEN=1 to create it";
  const Image expected = read_png(golden);
  ASSERT_EQ(expected.width, actual.width);
  ASSERT_EQ(expected.height, actual.height);
  double sum = 0;
  int worst = 0, worst_x = 0, worst_y = 0, off = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      int d = 0;
      for (int c = 0; c < 3; ++c) {  // RGB: the file has no alpha
        const int e = std::abs(actual.pixel(x, y)[c] - expected.pixel(x, y)[c]);
        sum += e;
        d = std::max(d, e);
      }
      off += d > kGoldenLevels;
      if (d > worst) {
        worst = d;
        worst_x = x;
        worst_y = y;
      }
    }
  const double mean = sum / (3.0 * kW * kH);
  const double share = static_cast<double>(off) / (kW * kH);
  const auto rgb = [](const Image& im, int x, int y) {
    const std::uint8_t* p = im.pixel(x, y);
    return "(" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) +
           ")";
  };
  const std::string where = "worst pixel (" + std::to_string(worst_x) + ", " +
                            std::to_string(worst_y) + "): expected " +
                            rgb(expected, worst_x, worst_y) + ", got " +
                            rgb(actual, worst_x, worst_y);
  if (mean > kGoldenMean || share > kGoldenShare) {
    const auto out = std::filesystem::temp_directory_path() / "gl_smoke_actual.png";
    write_png(out, actual);
    ADD_FAILURE() << "actual frame written to " << out;
  }
  EXPECT_LE(mean, kGoldenMean) << "mean absolute difference per channel; " << where;
  EXPECT_LE(share, kGoldenShare) << off << " pixels off by more than " << kGoldenLevels
                                 << " levels; " << where;
}

TEST(GlRenderer, InfoAndSize) {
  OffscreenRenderer renderer(64, 48, 3);
  EXPECT_EQ(renderer.width(), 64);
  EXPECT_EQ(renderer.height(), 48);
  EXPECT_EQ(renderer.antialias(), 3);
  const std::string info = renderer.renderer_info();
  EXPECT_NE(info.find("OpenGL"), std::string::npos) << info;
  EXPECT_NE(info.find("3x3 supersampling"), std::string::npos) << info;
  // Two renderers of different sizes alternate on one thread: each makes its own context
  // current.
  OffscreenRenderer other(32, 16, 1);
  Frame3d f = sphere_frame();
  EXPECT_EQ(other.render(f).width, 32);
  EXPECT_EQ(renderer.render(f).width, 64);
  EXPECT_EQ(other.render(f).height, 16);
}

TEST(GlRenderer, RejectsBadInput) {
  EXPECT_THROW(OffscreenRenderer(0, 10), std::invalid_argument);
  EXPECT_THROW(OffscreenRenderer(10, 10, 0), std::invalid_argument);
  EXPECT_THROW(OffscreenRenderer(10, 10, 5), std::invalid_argument);
  OffscreenRenderer renderer(16, 16, 1);
  Frame3d f = sphere_frame();
  f.meshes[0].indices.push_back(0);  // not a multiple of 3
  EXPECT_THROW(renderer.render(f), std::invalid_argument);
  f = sphere_frame();
  f.meshes[0].indices.back() = static_cast<std::uint32_t>(f.meshes[0].positions.size());
  EXPECT_THROW(renderer.render(f), std::invalid_argument);
  f = sphere_frame();
  f.meshes[0].normals.pop_back();
  EXPECT_THROW(renderer.render(f), std::invalid_argument);
  f.meshes[0].unlit = true;  // unlit meshes need no normals
  EXPECT_NO_THROW(renderer.render(f));
}

// "<prefix><i>.png". (Appended, not "a" + std::string: GCC 12 warns -Wrestrict on that.)
std::string numbered(const char* prefix, int i) {
  std::string s(prefix);
  s.append(std::to_string(i)).append(".png");
  return s;
}

std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// An image with every byte value in every channel and a varying alpha.
Image pattern(int w, int h, int seed) {
  Image im;
  im.width = w;
  im.height = h;
  im.rgba.resize(static_cast<std::size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x + seed);
      p[1] = static_cast<std::uint8_t>(y * 3 + seed);
      p[2] = static_cast<std::uint8_t>(x * y + seed);
      p[3] = static_cast<std::uint8_t>(255 - x);
    }
  return im;
}

// (f) write_png round trips exactly, drops alpha unless asked, and is deterministic.
TEST(PngWriter, RoundTrip) {
  testing::TempDir dir("png");
  const Image im = pattern(300, 7, 5);
  for (int level : {0, 1, 6, 9}) {
    const auto rgba = dir.path() / numbered("rgba", level);
    write_png(rgba, im, level, PngChannels::rgba);
    EXPECT_TRUE(read_png(rgba).rgba == im.rgba) << "level " << level;

    const auto rgb = dir.path() / numbered("rgb", level);
    write_png(rgb, im, level);
    const Image back = read_png(rgb);
    ASSERT_EQ(back.width, im.width);
    ASSERT_EQ(back.height, im.height);
    Image opaque = im;
    for (std::size_t i = 3; i < opaque.rgba.size(); i += 4) opaque.rgba[i] = 255;
    EXPECT_TRUE(back.rgba == opaque.rgba) << "level " << level;
  }
  write_png(dir.path() / "again.png", im);
  EXPECT_EQ(file_bytes(dir.path() / "again.png"), file_bytes(dir.path() / "rgb1.png"));
  // Only the finished files are left: no temporary names.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            9);
}

TEST(PngWriter, ErrorsNameTheFileAndLeaveNothing) {
  testing::TempDir dir("png_errors");
  const Image im = pattern(8, 8, 0);
  const auto missing = dir.path() / "no_such_folder" / "frame.png";
  try {
    write_png(missing, im);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  // The final name is taken by a folder: the rename fails and the temporary file goes.
  const auto taken = dir.path() / "taken.png";
  std::filesystem::create_directories(taken / "inside");
  try {
    write_png(taken, im);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(taken.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);
  Image bad = im;
  bad.rgba.pop_back();
  EXPECT_THROW(write_png(dir.path() / "bad.png", bad), std::invalid_argument);
  EXPECT_THROW(write_png(dir.path() / "bad.png", im, 10), std::invalid_argument);
  EXPECT_THROW(read_png(dir.path() / "none.png"), std::runtime_error);
}

// (f) FrameWriter writes N files, each as write_png would, through a small queue.
TEST(FrameWriter, WritesAllFrames) {
  testing::TempDir dir("frames");
  constexpr int kFrames = 24;
  for (int threads : {1, 3}) {
    FrameWriter writer(threads, 2);
    EXPECT_EQ(writer.threads(), threads);
    for (int i = 0; i < kFrames; ++i)
      writer.submit(dir.path() / numbered(threads == 1 ? "t1_" : "t3_", i),
                    pattern(40, 30, i));
    writer.finish();
    EXPECT_EQ(writer.written(), static_cast<std::size_t>(kFrames));
    EXPECT_THROW(writer.submit(dir.path() / "late.png", pattern(4, 4, 0)), std::logic_error);
  }
  write_png(dir.path() / "ref.png", pattern(40, 30, 7));
  for (int i = 0; i < kFrames; ++i) {
    const Image back = read_png(dir.path() / numbered("t3_", i));
    EXPECT_EQ(back.rgba[0], pattern(40, 30, i).rgba[0]) << i;
  }
  EXPECT_EQ(file_bytes(dir.path() / "t1_7.png"), file_bytes(dir.path() / "ref.png"));
  EXPECT_EQ(file_bytes(dir.path() / "t3_7.png"), file_bytes(dir.path() / "ref.png"));
  { FrameWriter unused; }  // joins idle workers
  {
    FrameWriter dropped(2);
    dropped.submit(dir.path() / "by_destructor.png", pattern(8, 8, 1));
  }  // the destructor writes what is queued
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "by_destructor.png"));
}

TEST(FrameWriter, FinishRethrowsTheFirstError) {
  testing::TempDir dir("frame_errors");
  FrameWriter writer(2);
  const auto missing = dir.path() / "no_such_folder" / "f.png";
  writer.submit(missing, pattern(8, 8, 0));
  try {
    // Later submits may already see the error; either way it names the file.
    for (int i = 0; i < 4; ++i) writer.submit(dir.path() / numbered("ok", i), pattern(8, 8, i));
    writer.finish();
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kytoon::render
