// The OSMesa backend: draws a Frame3d (render/scene.h) off screen into an Image, with the
// fixed-function pipeline of the GL compatibility profile. It knows nothing of balloons
// (STYLE.md item 11); the scene is built by render/balloon_scene.h.
//
// What is drawn, in this order, into a framebuffer cleared to `frame.background`:
//   1. opaque meshes (alpha >= 1), depth-tested and depth-written; lit per vertex (Gouraud)
//      with one directional light, `frame.light`:
//        colour = mesh.colour * (ambient + diffuse * max(0, n.l)) + specular * max(0, n.h)^32
//      (l towards the light, h the half vector with an infinitely distant viewer, both sides
//      of a face lit with the normal facing the viewer); unlit meshes take mesh.colour as is;
//   2. translucent meshes (alpha < 1), same lighting, blended with alpha "over" what is
//      there, depth-tested but not depth-written, in the order given (no sorting);
//   3. polylines, unlit, depth-tested, blended when alpha < 1 or a point_alpha factor is
//      below 1 (and then not depth-written; the factor interpolated along the line):
//      screen-aligned triangle strips width_px output pixels wide measured across the line
//      (at least one sample), mitred joins, cut where they cross the near plane. Not GL's
//      wide lines: without multisampling those are measured along the minor axis, which
//      makes a 45 degree line 29 % thinner (measured);
//   4. each inset (Frame3d::insets) the same way into its own rectangle of the image,
//      cleared to its background first, its camera's aspect that of the rectangle.
// A mesh with depth_bias > 0 is drawn with glPolygonOffset(-depth_bias, -depth_bias).
// The camera loads exactly view_matrix() and projection_matrix() of render/scene.h, so
// render::project() predicts where a point lands (pixel (x, y) from the top-left corner).
//
// Antialiasing: `antialias` = k in 1..4 gives k*k coverage samples per pixel.
//   - supersampling (the default): draws at k times the size and averages k x k blocks on
//     the CPU while reading back (exact box filter, rounded to nearest).
//   - multisampling: draws with k*k samples (llvmpipe's GL_MAX_SAMPLES is 4, so k <= 2) and
//     resolves with glBlitFramebuffer.
// At equal quality (4 samples a pixel; zoomed in, object edges and lines look the same, and
// where an opaque edge lies under a translucent mesh the supersampled one is the cleaner)
// supersampling is the faster on llvmpipe. bench/render_bench.cc at 1280x720, 19.6k
// triangles, Mesa 22.3.6 / LLVM 15 on 2 cores, medians of 5; wall ms a frame, process CPU ms
// a frame (all threads), frames/s (runs differ by up to 15 % on this shared machine: the
// 2x2 supersampled render-only rate was 58, 62 and 71 frames/s in three runs):
//                       render only              render + PNG on FrameWriter's 2 threads
//   antialias 1           7.3 ms  10.4 ms  137/s   105/s
//   2, supersampling     14.0 ms  21.5 ms   71/s    53/s
//   2, multisampling     21.5 ms  38.1 ms   47/s    41/s
//   3, supersampling     30.0 ms  45.4 ms   33/s
//   4, supersampling     46.5 ms  72.9 ms   22/s
// Multisampling loses because llvmpipe still rasterises, depth-tests and blends every
// sample, and its resolve blit alone takes about 7 ms at 1280x720, while the supersampled
// read-back and box filter take about 2 ms on one core. Both cores are busy for most of a
// supersampled frame: rasterising 3.7 M samples is the limit.
//
// Threads: a renderer may be used from any thread but by one at a time; render() makes its
// context current on the calling thread and releases it before returning, so no GL state is
// left bound outside a call. Distinct renderers may run on distinct threads.
#pragma once

#include <memory>
#include <string>

#include "render/scene.h"

namespace kytoon::render {

enum class AntialiasMethod {
  supersample,  // draw k x larger, box-filter on read-back (the faster on llvmpipe)
  multisample,  // k*k MSAA samples, resolved by a blit; needs k*k <= GL_MAX_SAMPLES
};

class OffscreenRenderer {
 public:
  // An OSMesa context with a width x height output (pixels, > 0) and `antialias` = 1..4
  // (1: none). Throws std::invalid_argument for bad sizes (or k*k above GL_MAX_SAMPLES when
  // multisampling), std::runtime_error naming the OSMesa or GL call that failed, including
  // glGetString(GL_RENDERER) == NULL (libGL linked alongside libOSMesa, see STYLE.md).
  OffscreenRenderer(int width, int height, int antialias = 2,
                    AntialiasMethod method = AntialiasMethod::supersample);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;
  OffscreenRenderer(OffscreenRenderer&&) noexcept;  // a moved-from renderer may only be destroyed
  OffscreenRenderer& operator=(OffscreenRenderer&&) noexcept;

  // Draws `frame` (see above); rows of the result from the top, alpha 255 everywhere.
  // `frame.hud` is ignored (render/hud.h draws it on the result). Throws
  // std::invalid_argument for a malformed mesh (normals not one per position on a lit mesh,
  // index count not a multiple of 3, an index out of range) and std::runtime_error on a GL
  // error. Deterministic: the same frame gives the same bytes.
  Image render(const Frame3d& frame);

  // "GL_RENDERER, OpenGL GL_VERSION, <antialiasing>", e.g. "llvmpipe (LLVM 15.0.6, 256 bits),
  // OpenGL 4.5 (Compatibility Profile) Mesa 22.3.6, 2x2 supersampling".
  std::string renderer_info() const;

  int width() const;
  int height() const;
  int antialias() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kytoon::render
