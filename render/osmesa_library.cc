// libOSMesa (the off-screen OpenGL of `kytoon render`: Mesa's llvmpipe, which brings in
// libLLVM and its dependencies), loaded on first use (render/lazy_library.h says why). The
// functions below are every OSMesa and GL function kytoon calls (render/gl_renderer.cc); a
// new call there needs its line here (the link fails without it, naming the function). The
// prototypes are the headers' own: a line that differs from GL/gl.h, GL/glext.h or
// GL/osmesa.h does not compile. libOSMesa exports the GL entry points itself (GL 4.5
// compatibility profile, framebuffer objects included), so dlsym finds each of them; never
// load libGL as well (STYLE.md).
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include "render/lazy_library.h"

namespace {

constexpr kytoon::render::LibraryName kOSMesa{KYTOON_OSMESA_SONAME, "libosmesa6",
                                              "to render 3-D frames (off-screen OpenGL)"};

}  // namespace

// X(return type, name, (parameters), (arguments)), in alphabetical order.
#define KYTOON_OSMESA_FUNCTIONS(X)                                                                 \
  X(OSMesaContext, OSMesaCreateContextExt, (GLenum format, GLint depthBits, GLint stencilBits,     \
      GLint accumBits, OSMesaContext sharelist), (format, depthBits, stencilBits, accumBits,       \
      sharelist))                                                                                  \
  X(void, OSMesaDestroyContext, (OSMesaContext ctx), (ctx))                                        \
  X(GLboolean, OSMesaMakeCurrent, (OSMesaContext ctx, void* buffer, GLenum type, GLsizei width,    \
      GLsizei height), (ctx, buffer, type, width, height))                                         \
  X(void, glBindFramebuffer, (GLenum target, GLuint framebuffer), (target, framebuffer))           \
  X(void, glBindRenderbuffer, (GLenum target, GLuint renderbuffer), (target, renderbuffer))        \
  X(void, glBlendFuncSeparate, (GLenum sfactorRGB, GLenum dfactorRGB, GLenum sfactorAlpha,         \
      GLenum dfactorAlpha), (sfactorRGB, dfactorRGB, sfactorAlpha, dfactorAlpha))                  \
  X(void, glBlitFramebuffer, (GLint srcX0, GLint srcY0, GLint srcX1, GLint srcY1, GLint dstX0,     \
      GLint dstY0, GLint dstX1, GLint dstY1, GLbitfield mask, GLenum filter), (srcX0, srcY0,       \
      srcX1, srcY1, dstX0, dstY0, dstX1, dstY1, mask, filter))                                     \
  X(GLenum, glCheckFramebufferStatus, (GLenum target), (target))                                   \
  X(void, glClear, (GLbitfield mask), (mask))                                                      \
  X(void, glClearColor, (GLclampf red, GLclampf green, GLclampf blue, GLclampf alpha), (red,       \
      green, blue, alpha))                                                                         \
  X(void, glClearDepth, (GLclampd depth), (depth))                                                 \
  X(void, glColor4f, (GLfloat red, GLfloat green, GLfloat blue, GLfloat alpha), (red, green,       \
      blue, alpha))                                                                                \
  X(void, glColorPointer, (GLint size, GLenum type, GLsizei stride, const GLvoid* ptr), (size,     \
      type, stride, ptr))                                                                          \
  X(void, glCullFace, (GLenum mode), (mode))                                                       \
  X(void, glDepthFunc, (GLenum func), (func))                                                      \
  X(void, glDepthMask, (GLboolean flag), (flag))                                                   \
  X(void, glDisable, (GLenum cap), (cap))                                                          \
  X(void, glDisableClientState, (GLenum cap), (cap))                                               \
  X(void, glDrawArrays, (GLenum mode, GLint first, GLsizei count), (mode, first, count))           \
  X(void, glDrawElements, (GLenum mode, GLsizei count, GLenum type, const GLvoid* indices),        \
      (mode, count, type, indices))                                                                \
  X(void, glEnable, (GLenum cap), (cap))                                                           \
  X(void, glEnableClientState, (GLenum cap), (cap))                                                \
  X(void, glFramebufferRenderbuffer, (GLenum target, GLenum attachment,                            \
      GLenum renderbuffertarget, GLuint renderbuffer), (target, attachment, renderbuffertarget,    \
      renderbuffer))                                                                               \
  X(void, glGenFramebuffers, (GLsizei n, GLuint* framebuffers), (n, framebuffers))                 \
  X(void, glGenRenderbuffers, (GLsizei n, GLuint* renderbuffers), (n, renderbuffers))              \
  X(GLenum, glGetError, (void), ())                                                                \
  X(void, glGetIntegerv, (GLenum pname, GLint* params), (pname, params))                           \
  X(const GLubyte*, glGetString, (GLenum name), (name))                                            \
  X(void, glLightModelfv, (GLenum pname, const GLfloat* params), (pname, params))                  \
  X(void, glLightModeli, (GLenum pname, GLint param), (pname, param))                              \
  X(void, glLightfv, (GLenum light, GLenum pname, const GLfloat* params), (light, pname, params))  \
  X(void, glLoadIdentity, (void), ())                                                              \
  X(void, glLoadMatrixf, (const GLfloat* m), (m))                                                  \
  X(void, glMaterialf, (GLenum face, GLenum pname, GLfloat param), (face, pname, param))           \
  X(void, glMaterialfv, (GLenum face, GLenum pname, const GLfloat* params), (face, pname,          \
      params))                                                                                     \
  X(void, glMatrixMode, (GLenum mode), (mode))                                                     \
  X(void, glNormalPointer, (GLenum type, GLsizei stride, const GLvoid* ptr), (type, stride, ptr))  \
  X(void, glPixelStorei, (GLenum pname, GLint param), (pname, param))                              \
  X(void, glPolygonOffset, (GLfloat factor, GLfloat units), (factor, units))                       \
  X(void, glReadPixels, (GLint x, GLint y, GLsizei width, GLsizei height, GLenum format,           \
      GLenum type, GLvoid* pixels), (x, y, width, height, format, type, pixels))                   \
  X(void, glRenderbufferStorageMultisample, (GLenum target, GLsizei samples,                       \
      GLenum internalformat, GLsizei width, GLsizei height), (target, samples, internalformat,     \
      width, height))                                                                              \
  X(void, glScissor, (GLint x, GLint y, GLsizei width, GLsizei height), (x, y, width, height))     \
  X(void, glShadeModel, (GLenum mode), (mode))                                                     \
  X(void, glVertexPointer, (GLint size, GLenum type, GLsizei stride, const GLvoid* ptr), (size,    \
      type, stride, ptr))                                                                          \
  X(void, glViewport, (GLint x, GLint y, GLsizei width, GLsizei height), (x, y, width, height))

KYTOON_LAZY_TABLE(osmesa_api, kOSMesa, KYTOON_OSMESA_FUNCTIONS)

#define KYTOON_OSMESA_FORWARD(ret, name, params, args) \
  KYTOON_LAZY_FORWARD(osmesa_api, ret, name, params, args)
KYTOON_OSMESA_FUNCTIONS(KYTOON_OSMESA_FORWARD)
