// The GL smoke test of the balloon scene itself: the LRC balloon on its tether rendered by the
// OSMesa backend, with hull-coloured pixels where render::project() puts the hull and
// background where nothing is.
#include <gtest/gtest.h>

#include <cmath>

#include "render/balloon_scene.h"
#include "render/gl_renderer.h"
#include "sim/frames.h"

namespace kytoon::render {
namespace {

constexpr int kW = 320, kH = 180;

struct Scene {
  Frame3d frame;
  Eigen::Vector3d cm{40.0, 0.0, -45.0};
  Eigen::Quaterniond q = sim::balloon_attitude_for(0.1);
  BalloonGeometry g = BalloonGeometry::from(models::BalloonParameters{});
  Scene(CameraKind kind) {
    Bounds b;
    extend_by_balloon(b, g, cm, q);
    b.extend(Eigen::Vector3d::Zero());
    add_ground_grid(frame, b);
    add_tether(frame, {Eigen::Vector3d::Zero(), cm + q * g.confluence_B}, 0.014, 0.18);
    add_balloon(frame, g, cm, q);
    Bounds balloon;
    extend_by_balloon(balloon, g, cm, q);
    frame.camera = frame_camera(kind, kind == CameraKind::chase ? balloon : b, kW, kH, 0.0, 1.0, cm);
  }
};

// The hull's colour lit from any side: (0.90, 0.90, 0.87) times the light (white, so the
// ratios hold up to rounding and the specular highlight): red and green within 3 % of each
// other, blue below red (the background, (0.93, 0.95, 0.97), has blue above red), and at
// least 60 levels (the ambient term 0.35 alone gives 0.31 x 255 = 80).
bool hull_coloured(const std::uint8_t* p) {
  const int r = p[0], g = p[1], b = p[2];
  return r >= 60 && std::abs(r - g) <= 0.03 * r + 1 && b < r;
}

TEST(BalloonFrame, HullWhereTheProjectionPutsIt) {
  OffscreenRenderer renderer(kW, kH, 2);
  for (CameraKind kind : {CameraKind::side, CameraKind::chase, CameraKind::front}) {
    Scene s(kind);
    const Image img = renderer.render(s.frame);
    // The c.m. is inside the hull: its image is hull. The hull's axis 1.5 m ahead of the c.m.
    // (inside the hull, 2.5 m in diameter there) too.
    for (const Eigen::Vector3d& p : {s.cm, Eigen::Vector3d(s.cm + s.q * Eigen::Vector3d(1.5, 0, 0))}) {
      const Projected at = project(s.frame.camera, kW, kH, p.cast<float>());
      ASSERT_GT(at.x, 0);
      ASSERT_LT(at.x, kW);
      ASSERT_GT(at.y, 0);
      ASSERT_LT(at.y, kH);
      const std::uint8_t* px = img.pixel(static_cast<int>(at.x), static_cast<int>(at.y));
      EXPECT_TRUE(hull_coloured(px)) << camera_name(kind) << ": " << int(px[0]) << " "
                                     << int(px[1]) << " " << int(px[2]);
    }
    // Sky: 20 m above the balloon, which every camera here shows as background.
    const Projected sky = project(s.frame.camera, kW, kH, (s.cm + Eigen::Vector3d(0, 0, -12)).cast<float>());
    if (sky.x > 0 && sky.x < kW && sky.y > 0 && sky.y < kH) {
      const std::uint8_t* px = img.pixel(static_cast<int>(sky.x), static_cast<int>(sky.y));
      const Rgb bg = s.frame.background;
      // Exactly the clear colour (nothing drawn there), to the byte.
      EXPECT_EQ(px[0], static_cast<int>(std::lround(bg.r * 255))) << camera_name(kind);
      EXPECT_EQ(px[2], static_cast<int>(std::lround(bg.b * 255))) << camera_name(kind);
    }
  }
}

}  // namespace
}  // namespace kytoon::render
