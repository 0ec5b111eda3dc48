// Plain data of a 3-D frame, shared by the pure scene building (render/balloon_scene.h,
// testable without GL) and the OSMesa backend (render/gl_renderer.h), as STYLE.md item 11
// asks: the backend draws what it is given and knows nothing of balloons.
//
// World coordinates are the simulator's earth frame (sim/frames.h): origin at the winch,
// x downwind, y to the right looking downwind, z DOWN (altitude = -z), metres. Cameras carry
// their own up vector (normally (0, 0, -1)).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace kytoon::render {

using Vec3f = Eigen::Vector3f;

struct Rgb {
  float r = 0, g = 0, b = 0;  // 0..1
};

// A triangle mesh, lit (Lambert + ambient + a little specular) unless `unlit`.
struct Mesh {
  std::vector<Vec3f> positions;      // world, m
  std::vector<Vec3f> normals;        // unit, one per position
  std::vector<std::uint32_t> indices;  // triangles: 3 per face, counter-clockwise seen from outside
  Rgb colour;
  float alpha = 1.0f;                // < 1: translucent (drawn after the opaque meshes, no depth write)
  bool unlit = false;
  // A closed opaque mesh wound counter-clockwise outside: its back faces are hidden, and the
  // backend may skip them (GL_CULL_FACE; ~20 % of the frame time for the balloon scene).
  bool cull_back_faces = false;
  // > 0: drawn this many depth-buffer steps (and as much again per unit of depth slope)
  // nearer the camera than it is (glPolygonOffset(-depth_bias, -depth_bias)), so that a
  // translucent copy lying on an opaque surface (a ghost on the balloon) shows over it
  // everywhere instead of interleaving with it where the two surfaces cross in depth.
  float depth_bias = 0.0f;
};

// A polyline of constant width in pixels (of the output image), not lit.
struct Polyline {
  std::vector<Vec3f> points;  // world, m
  Rgb colour;
  float width_px = 1.0f;
  float alpha = 1.0f;
  // Empty, or one factor per point multiplying `alpha` there (interpolated along the line):
  // a line that fades out. A line with any factor below 1 is blended and not depth-written.
  std::vector<float> point_alpha;
};

struct Camera {
  Vec3f eye{0, -100, -20};    // world, m
  Vec3f target{0, 0, -20};    // world, m
  Vec3f up{0, 0, -1};         // world direction that is up on the image
  float fov_y_deg = 35.0f;    // vertical field of view, perspective
  float near_m = 0.5f, far_m = 2000.0f;
};

struct Light {
  // Towards the light, world (need not be unit): above, upwind and on the -y side, from where
  // the side, front and plan cameras look (render/balloon_scene.h), so that the faces they
  // see are lit.
  Vec3f direction{-0.45f, -0.45f, -0.75f};
  float ambient = 0.35f, diffuse = 0.65f, specular = 0.15f;
};

// A rectangle of the output image, pixels from its top-left corner.
struct Viewport {
  int x = 0, y = 0, width = 0, height = 0;
};

struct Inset;

// One frame: what to draw and from where. The text of the heads-up display is drawn by the
// caller onto the finished image (render/hud.h); the backend ignores `hud`. Insets are
// second, smaller views drawn over the frame, each into its own rectangle cleared to its
// own background, with its own camera (aspect: the rectangle's) and its own meshes and lines.
struct Frame3d {
  std::vector<Mesh> meshes;
  std::vector<Polyline> lines;
  Camera camera;
  Light light;
  Rgb background{0.93f, 0.95f, 0.97f};
  std::vector<std::string> hud;
  std::vector<Inset> insets;  // drawn in order after the frame; insets of an inset are ignored
};

struct Inset {
  Viewport viewport;  // inside the image (the backend clips it to the image)
  Frame3d frame;      // line widths are pixels of the output image, as in the frame
};

// An RGBA image, 8 bits per channel, rows from the TOP of the image down.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4
  std::uint8_t* pixel(int x, int y) { return &rgba[4 * (static_cast<std::size_t>(y) * width + x)]; }
  const std::uint8_t* pixel(int x, int y) const {
    return &rgba[4 * (static_cast<std::size_t>(y) * width + x)];
  }
};

// The camera's matrices, column-vector convention (clip = P V [p; 1]), OpenGL's gluLookAt
// and gluPerspective: the backend loads exactly these.
Eigen::Matrix4f view_matrix(const Camera& camera);
Eigen::Matrix4f projection_matrix(const Camera& camera, float aspect);  // aspect = width / height

// Where world point p lands on a width x height image of `camera` (perspective, the
// backend's exact projection): pixel coordinates from the top-left corner, and the depth
// along the view direction (m, > 0 in front of the camera).
struct Projected {
  float x = 0, y = 0, depth = 0;
};
Projected project(const Camera& camera, int width, int height, const Vec3f& p);

}  // namespace kytoon::render
