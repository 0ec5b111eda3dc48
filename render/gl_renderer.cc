#include "render/gl_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace kytoon::render {

namespace {

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : std::string("(null)");
}

}  // namespace

struct OffscreenRenderer::Impl {
  int width = 0, height = 0, antialias = 1;
  int scale = 1;    // supersampling factor: the draw target is (scale*width) x (scale*height)
  int samples = 0;  // multisample count of the draw target (0: single sample)
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> osmesa_buffer;  // the context's own colour buffer (unused, 1x1)
  GLuint fbo = 0, colour_rb = 0, depth_rb = 0;  // draw target
  GLuint resolve_fbo = 0, resolve_rb = 0;       // width x height, single sample
  std::vector<std::uint8_t> scratch;            // read-back of a supersampled target
  std::vector<Eigen::Vector4f> strip;           // clip coordinates of the polyline strips
  std::vector<GLsizei> strip_counts;            // vertices of each strip
  std::vector<float> strip_alpha;               // alpha factor of each strip vertex (fading lines)
  std::vector<Eigen::Vector4f> strip_colour;    // RGBA of each strip vertex (fading lines)
  bool pack_invert = false;

  ~Impl() {
    if (ctx) OSMesaDestroyContext(ctx);  // frees every GL object of the context (no sharing)
  }
};

namespace {

// Makes the renderer's context current for the lifetime of the guard, and releases it
// afterwards so that no GL state is left bound to the calling thread.
class CurrentContext {
 public:
  CurrentContext(OSMesaContext ctx, std::vector<std::uint8_t>& buffer) {
    if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw std::runtime_error("OffscreenRenderer: OSMesaMakeCurrent failed");
  }
  ~CurrentContext() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }
  CurrentContext(const CurrentContext&) = delete;
  CurrentContext& operator=(const CurrentContext&) = delete;
};

}  // namespace

OffscreenRenderer::OffscreenRenderer(int width, int height, int antialias,
                                     AntialiasMethod method)
    : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("OffscreenRenderer: width and height must be positive, got " +
                                std::to_string(width) + " x " + std::to_string(height));
  if (antialias < 1 || antialias > 4)
    throw std::invalid_argument("OffscreenRenderer: antialias must be 1..4, got " +
                                std::to_string(antialias));
  Impl& m = *impl_;
  m.width = width;
  m.height = height;
  m.antialias = antialias;
  if (method == AntialiasMethod::multisample) {
    m.samples = antialias > 1 ? antialias * antialias : 0;
  } else {
    m.scale = antialias;
  }

  m.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!m.ctx) throw std::runtime_error("OffscreenRenderer: OSMesaCreateContextExt failed");
  m.osmesa_buffer.assign(4, 0);
  CurrentContext current(m.ctx, m.osmesa_buffer);
  if (!glGetString(GL_RENDERER))
    throw std::runtime_error(
        "OffscreenRenderer: glGetString(GL_RENDERER) returned NULL after OSMesaMakeCurrent; "
        "the process probably links libGL as well as libOSMesa (link only OSMesa, see "
        "STYLE.md)");

  GLint max_samples = 0, max_size = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (m.samples > max_samples)
    throw std::invalid_argument("OffscreenRenderer: multisampling with antialias " +
                                std::to_string(antialias) + " needs " + std::to_string(m.samples) +
                                " samples, GL_MAX_SAMPLES is " + std::to_string(max_samples) +
                                " (" + gl_string(GL_RENDERER) + "); use supersampling");
  const int bw = m.scale * width, bh = m.scale * height;
  if (bw > max_size || bh > max_size)
    throw std::invalid_argument("OffscreenRenderer: " + std::to_string(bw) + " x " +
                                std::to_string(bh) + " exceeds GL_MAX_RENDERBUFFER_SIZE " +
                                std::to_string(max_size));
  const std::string extensions = gl_string(GL_EXTENSIONS);
  m.pack_invert = extensions.find("GL_MESA_pack_invert") != std::string::npos;

  auto make_target = [](GLuint& fbo, GLuint& colour, GLuint* depth, int samples, int w, int h) {
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenRenderbuffers(1, &colour);
    glBindRenderbuffer(GL_RENDERBUFFER, colour);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    if (depth) {
      glGenRenderbuffers(1, depth);
      glBindRenderbuffer(GL_RENDERBUFFER, *depth);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, *depth);
    }
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("OffscreenRenderer: glCheckFramebufferStatus returned " +
                               std::to_string(status));
  };
  make_target(m.fbo, m.colour_rb, &m.depth_rb, m.samples, bw, bh);
  if (m.samples > 0) make_target(m.resolve_fbo, m.resolve_rb, nullptr, 0, width, height);
  if (m.scale > 1) m.scratch.resize(static_cast<std::size_t>(bw) * bh * 4);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw std::runtime_error("OffscreenRenderer: GL error " + std::to_string(e) +
                             " while creating the framebuffers");
}

OffscreenRenderer::~OffscreenRenderer() = default;
OffscreenRenderer::OffscreenRenderer(OffscreenRenderer&&) noexcept = default;
OffscreenRenderer& OffscreenRenderer::operator=(OffscreenRenderer&&) noexcept = default;

int OffscreenRenderer::width() const { return impl_->width; }
int OffscreenRenderer::height() const { return impl_->height; }
int OffscreenRenderer::antialias() const { return impl_->antialias; }

std::string OffscreenRenderer::renderer_info() const {
  CurrentContext current(impl_->ctx, impl_->osmesa_buffer);
  std::string s = gl_string(GL_RENDERER) + ", OpenGL " + gl_string(GL_VERSION);
  s += impl_->samples > 0 ? ", " + std::to_string(impl_->samples) + "x multisampling"
                          : ", " + std::to_string(impl_->scale) + "x" +
                                std::to_string(impl_->scale) + " supersampling";
  return s;
}

namespace {

void check_mesh(const Mesh& mesh, std::size_t index) {
  const std::string where = "OffscreenRenderer::render: mesh " + std::to_string(index);
  if (!mesh.unlit && mesh.normals.size() != mesh.positions.size())
    throw std::invalid_argument(where + " has " + std::to_string(mesh.normals.size()) +
                                " normals for " + std::to_string(mesh.positions.size()) +
                                " positions");
  if (mesh.indices.size() % 3 != 0)
    throw std::invalid_argument(where + ": index count " + std::to_string(mesh.indices.size()) +
                                " is not a multiple of 3");
  const std::uint32_t n = static_cast<std::uint32_t>(mesh.positions.size());
  for (std::uint32_t i : mesh.indices)
    if (i >= n)
      throw std::invalid_argument(where + ": index " + std::to_string(i) + " >= " +
                                  std::to_string(n) + " positions");
}

// Averages S x S pixels of `big` (GL's rows, from the bottom, S times the size of `image`)
// into each pixel of `image` (rows from the top), rounding to nearest.
template <int S>
void box_filter(const std::uint8_t* big, Image& image) {
  constexpr unsigned n = S * S;
  const std::size_t row = static_cast<std::size_t>(image.width) * 4;
  std::vector<std::uint16_t> acc(row);  // <= 16 * 255
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* src = big + static_cast<std::size_t>(image.height - 1 - y) * S * S * row;
    for (std::size_t i = 0; i < row; i += 4) {
      unsigned r = 0, g = 0, b = 0, a = 0;
      for (int sy = 0; sy < S; ++sy) {
        const std::uint8_t* p = src + sy * S * row + S * i;
        for (int sx = 0; sx < S; ++sx, p += 4) {
          r += p[0];
          g += p[1];
          b += p[2];
          a += p[3];
        }
      }
      acc[i] = static_cast<std::uint16_t>(r);
      acc[i + 1] = static_cast<std::uint16_t>(g);
      acc[i + 2] = static_cast<std::uint16_t>(b);
      acc[i + 3] = static_cast<std::uint16_t>(a);
    }
    std::uint8_t* dst = image.pixel(0, y);
    for (std::size_t i = 0; i < row; ++i) dst[i] = static_cast<std::uint8_t>((acc[i] + n / 2) / n);
  }
}

// Appends to `strip` (clip coordinates) one triangle strip per run of `line` in front of the
// near plane, 2 * half target pixels wide across the line in window coordinates (of a bw x
// bh viewport), with mitred joins (the mitre capped at twice the half width), each strip's
// vertex count to `counts` and, when the line has point_alpha, each vertex's factor to
// `alphas`.
void polyline_strips(const Polyline& line, const Eigen::Matrix4f& view,
                     const Eigen::Matrix4f& projection, float near_m, int bw, int bh, float half,
                     std::vector<Eigen::Vector4f>& strip, std::vector<GLsizei>& counts,
                     std::vector<float>& alphas) {
  strip.clear();
  counts.clear();
  alphas.clear();
  const bool faded = !line.point_alpha.empty();
  const auto factor = [&](std::size_t i) {
    return faded && i < line.point_alpha.size() ? line.point_alpha[i] : 1.0f;
  };
  // Runs of eye-space points with z <= -near (the camera looks along -z), a segment that
  // crosses the near plane cut at it; each point with its alpha factor.
  struct EyePoint {
    Vec3f e;
    float a;
  };
  std::vector<std::vector<EyePoint>> runs(1);
  const auto inside = [&](const Vec3f& e) { return e.z() <= -near_m; };
  EyePoint previous{Vec3f::Zero(), 1.0f};
  for (std::size_t i = 0; i < line.points.size(); ++i) {
    const EyePoint p{(view * line.points[i].homogeneous()).head<3>(), factor(i)};
    if (i > 0 && inside(p.e) != inside(previous.e)) {
      const float t = (-near_m - previous.e.z()) / (p.e.z() - previous.e.z());
      runs.back().push_back({previous.e + t * (p.e - previous.e), previous.a + t * (p.a - previous.a)});
      if (!inside(p.e)) runs.emplace_back();  // the run ends at the plane
    }
    if (inside(p.e)) runs.back().push_back(p);
    previous = p;
  }
  const Eigen::Vector2f to_window(0.5f * static_cast<float>(bw), 0.5f * static_cast<float>(bh));
  std::vector<Eigen::Vector4f> clip;
  std::vector<Eigen::Vector2f> window;
  std::vector<float> factors;
  for (const std::vector<EyePoint>& run : runs) {
    clip.clear();
    window.clear();
    factors.clear();
    for (const EyePoint& p : run) {
      const Eigen::Vector4f c = projection * p.e.homogeneous();
      const Eigen::Vector2f w = (c.head<2>() / c.w()).cwiseProduct(to_window);
      if (!window.empty() && (w - window.back()).squaredNorm() < 1e-8f) continue;  // no length
      clip.push_back(c);
      window.push_back(w);
      factors.push_back(p.a);
    }
    const std::size_t n = window.size();
    if (n < 2) continue;
    for (std::size_t k = 0; k < n; ++k) {
      const auto normal = [&](std::size_t a, std::size_t b) {
        const Eigen::Vector2f d = (window[b] - window[a]).normalized();
        return Eigen::Vector2f(-d.y(), d.x());
      };
      const Eigen::Vector2f n_in = normal(k > 0 ? k - 1 : 0, k > 0 ? k : 1);
      const Eigen::Vector2f n_out = normal(k + 1 < n ? k : n - 2, k + 1 < n ? k + 1 : n - 1);
      Eigen::Vector2f offset = half * n_in;  // a 180 degree turn keeps the incoming normal
      const Eigen::Vector2f sum = n_in + n_out;
      if (sum.squaredNorm() > 1e-6f) {
        const Eigen::Vector2f mitre = sum.normalized();
        offset = mitre * (half / std::max(mitre.dot(n_in), 0.5f));
      }
      // Back to clip coordinates: a window offset o is o / to_window in NDC, times w.
      Eigen::Vector4f d = Eigen::Vector4f::Zero();
      d.head<2>() = offset.cwiseQuotient(to_window) * clip[k].w();
      strip.push_back(clip[k] + d);
      strip.push_back(clip[k] - d);
      if (faded) {
        alphas.push_back(factors[k]);
        alphas.push_back(factors[k]);
      }
    }
    counts.push_back(static_cast<GLsizei>(2 * n));
  }
}

void draw_mesh(const Mesh& mesh) {
  if (mesh.indices.empty()) return;
  glVertexPointer(3, GL_FLOAT, sizeof(Vec3f), mesh.positions.data());
  if (mesh.unlit) {
    glDisable(GL_LIGHTING);
    glDisableClientState(GL_NORMAL_ARRAY);
    glColor4f(mesh.colour.r, mesh.colour.g, mesh.colour.b, mesh.alpha);
  } else {
    glEnable(GL_LIGHTING);
    glEnableClientState(GL_NORMAL_ARRAY);
    glNormalPointer(GL_FLOAT, sizeof(Vec3f), mesh.normals.data());
    const GLfloat colour[4] = {mesh.colour.r, mesh.colour.g, mesh.colour.b, mesh.alpha};
    glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE, colour);
  }
  if (mesh.depth_bias > 0.0f) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(-mesh.depth_bias, -mesh.depth_bias);
  }
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.indices.size()), GL_UNSIGNED_INT,
                 mesh.indices.data());
  if (mesh.depth_bias > 0.0f) glDisable(GL_POLYGON_OFFSET_FILL);
}

// Draws `frame` into the GL viewport (vx, vy, vw, vh) of the bound draw target (pixels of
// the target, from its bottom-left corner), clearing that rectangle first. `scale`: target
// pixels per output pixel (line widths are output pixels).
void draw_scene(const Frame3d& frame, int vx, int vy, int vw, int vh, int scale,
                std::vector<Eigen::Vector4f>& strip, std::vector<GLsizei>& strip_counts,
                std::vector<float>& strip_alpha, std::vector<Eigen::Vector4f>& strip_colour) {
  glViewport(vx, vy, vw, vh);
  glScissor(vx, vy, vw, vh);
  glEnable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glClearColor(frame.background.r, frame.background.g, frame.background.b, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);

  const Eigen::Matrix4f projection =
      projection_matrix(frame.camera, static_cast<float>(vw) / static_cast<float>(vh));
  const Eigen::Matrix4f view = view_matrix(frame.camera);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixf(projection.data());  // Eigen's default storage is column-major, as GL's
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixf(view.data());
  // Light: a directional light given in world coordinates, so set with the view matrix loaded.
  const Light& light = frame.light;
  const Vec3f dir = light.direction.normalized();
  const GLfloat position[4] = {dir.x(), dir.y(), dir.z(), 0.0f};
  const GLfloat ambient[4] = {light.ambient, light.ambient, light.ambient, 1.0f};
  const GLfloat diffuse[4] = {light.diffuse, light.diffuse, light.diffuse, 1.0f};
  const GLfloat specular[4] = {light.specular, light.specular, light.specular, 1.0f};
  const GLfloat black[4] = {0, 0, 0, 1};
  const GLfloat white[4] = {1, 1, 1, 1};
  glEnable(GL_LIGHT0);
  glLightfv(GL_LIGHT0, GL_POSITION, position);
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, specular);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, black);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, white);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 32.0f);
  glShadeModel(GL_SMOOTH);

  glEnableClientState(GL_VERTEX_ARRAY);
  glCullFace(GL_BACK);
  for (const Mesh& mesh : frame.meshes)
    if (mesh.alpha >= 1.0f) {
      if (mesh.cull_back_faces) glEnable(GL_CULL_FACE);
      else glDisable(GL_CULL_FACE);
      draw_mesh(mesh);
    }
  glDisable(GL_CULL_FACE);

  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  // Each translucent mesh twice: its far side (back faces) first, then its near side, so
  // that a closed convex mesh blends in the right order whatever the order of its triangles.
  glEnable(GL_CULL_FACE);
  for (const Mesh& mesh : frame.meshes)
    if (mesh.alpha < 1.0f) {
      glCullFace(GL_FRONT);
      draw_mesh(mesh);
      glCullFace(GL_BACK);
      draw_mesh(mesh);
    }
  glDisable(GL_CULL_FACE);

  glDisable(GL_LIGHTING);
  glDisableClientState(GL_NORMAL_ARRAY);
  // Polylines as screen-aligned triangle strips, given in clip coordinates (so identity
  // matrices): GL's own wide lines are not used because without multisampling their width is
  // measured along the minor axis, which makes a 45 degree line 29 % thinner.
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  for (const Polyline& line : frame.lines) {
    const float half = 0.5f * std::max(line.width_px * static_cast<float>(scale), 1.0f);
    polyline_strips(line, view, projection, frame.camera.near_m, vw, vh, half, strip,
                    strip_counts, strip_alpha);
    if (strip.empty()) continue;
    const bool faded = !strip_alpha.empty();
    const bool opaque =
        line.alpha >= 1.0f && std::all_of(line.point_alpha.begin(), line.point_alpha.end(),
                                          [](float a) { return a >= 1.0f; });
    glDepthMask(opaque ? GL_TRUE : GL_FALSE);
    if (faded) {
      strip_colour.resize(strip_alpha.size());
      for (std::size_t i = 0; i < strip_alpha.size(); ++i)
        strip_colour[i] = Eigen::Vector4f(line.colour.r, line.colour.g, line.colour.b,
                                          line.alpha * std::clamp(strip_alpha[i], 0.0f, 1.0f));
      glEnableClientState(GL_COLOR_ARRAY);
      glColorPointer(4, GL_FLOAT, sizeof(Eigen::Vector4f), strip_colour.data());
    } else {
      glColor4f(line.colour.r, line.colour.g, line.colour.b, line.alpha);
    }
    glVertexPointer(4, GL_FLOAT, sizeof(Eigen::Vector4f), strip.data());
    GLint first = 0;
    for (GLsizei count : strip_counts) {
      glDrawArrays(GL_TRIANGLE_STRIP, first, count);
      first += count;
    }
    if (faded) glDisableClientState(GL_COLOR_ARRAY);
  }
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisable(GL_SCISSOR_TEST);
}

}  // namespace

Image OffscreenRenderer::render(const Frame3d& frame) {
  for (std::size_t i = 0; i < frame.meshes.size(); ++i) check_mesh(frame.meshes[i], i);
  for (std::size_t k = 0; k < frame.insets.size(); ++k)
    for (std::size_t i = 0; i < frame.insets[k].frame.meshes.size(); ++i)
      check_mesh(frame.insets[k].frame.meshes[i], i);
  Impl& m = *impl_;
  CurrentContext current(m.ctx, m.osmesa_buffer);
  const int bw = m.scale * m.width, bh = m.scale * m.height;

  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  draw_scene(frame, 0, 0, bw, bh, m.scale, m.strip, m.strip_counts, m.strip_alpha,
             m.strip_colour);
  for (const Inset& inset : frame.insets) {
    // The rectangle clipped to the image, in output pixels from the top-left corner.
    const Viewport& v = inset.viewport;
    const int x0 = std::clamp(v.x, 0, m.width), x1 = std::clamp(v.x + v.width, 0, m.width);
    const int y0 = std::clamp(v.y, 0, m.height), y1 = std::clamp(v.y + v.height, 0, m.height);
    if (x1 <= x0 || y1 <= y0 || v.width <= 0 || v.height <= 0) continue;
    // The camera's projection is that of the whole rectangle, clipped by the target's edges.
    draw_scene(inset.frame, m.scale * v.x, m.scale * (m.height - v.y - v.height),
               m.scale * v.width, m.scale * v.height, m.scale, m.strip, m.strip_counts,
               m.strip_alpha, m.strip_colour);
  }

  Image image;
  image.width = m.width;
  image.height = m.height;
  image.rgba.resize(static_cast<std::size_t>(m.width) * m.height * 4);
  const std::size_t row = static_cast<std::size_t>(m.width) * 4;
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (m.samples > 0) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.resolve_fbo);
    glBlitFramebuffer(0, 0, m.width, m.height, 0, 0, m.width, m.height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.resolve_fbo);
  } else {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
  }
  if (m.scale == 1) {
    if (m.pack_invert) {
      glPixelStorei(GL_PACK_INVERT_MESA, GL_TRUE);
      glReadPixels(0, 0, m.width, m.height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
      glPixelStorei(GL_PACK_INVERT_MESA, GL_FALSE);
    } else {
      m.scratch.resize(image.rgba.size());
      glReadPixels(0, 0, m.width, m.height, GL_RGBA, GL_UNSIGNED_BYTE, m.scratch.data());
      for (int y = 0; y < m.height; ++y)
        std::memcpy(&image.rgba[y * row], &m.scratch[(m.height - 1 - y) * row], row);
    }
  } else {
    glReadPixels(0, 0, bw, bh, GL_RGBA, GL_UNSIGNED_BYTE, m.scratch.data());
    switch (m.scale) {
      case 2: box_filter<2>(m.scratch.data(), image); break;
      case 3: box_filter<3>(m.scratch.data(), image); break;
      default: box_filter<4>(m.scratch.data(), image); break;
    }
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw std::runtime_error("OffscreenRenderer::render: GL error " + std::to_string(e));
  return image;
}

}  // namespace kytoon::render
