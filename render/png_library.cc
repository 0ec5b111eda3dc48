// libpng (the frames of `kytoon render`, written and read by render/png_writer.cc), loaded on
// first use (render/lazy_library.h says why; libpng and its zlib are small, ~0.3 ms of the
// start-up, but no command that draws nothing needs them). The functions below are every
// libpng function kytoon calls; a new call needs its line here (the link fails without it,
// naming the function). The prototypes are png.h's own: a line that differs does not
// compile. libpng reports errors by longjmp (png_writer.cc's setjmp, through png_longjmp
// and png_set_longjmp_fn below): the forwarders it jumps over hold nothing to destroy.
#include <png.h>

#include <cstdlib>

#include "render/lazy_library.h"

namespace {

constexpr kytoon::render::LibraryName kPng{KYTOON_PNG_SONAME, "libpng16-16",
                                           "to write and read PNG frames"};

}  // namespace

// X(return type, name, (parameters), (arguments)), in alphabetical order.
#define KYTOON_PNG_FORWARDED(X)                                                                    \
  X(png_infop, png_create_info_struct, (png_const_structrp png_ptr), (png_ptr))                    \
  X(png_structp, png_create_write_struct, (png_const_charp user_png_ver, png_voidp error_ptr,      \
      png_error_ptr error_fn, png_error_ptr warn_fn), (user_png_ver, error_ptr, error_fn,          \
      warn_fn))                                                                                    \
  X(void, png_destroy_write_struct, (png_structpp png_ptr_ptr, png_infopp info_ptr_ptr),           \
      (png_ptr_ptr, info_ptr_ptr))                                                                 \
  X(png_voidp, png_get_error_ptr, (png_const_structrp png_ptr), (png_ptr))                         \
  X(int, png_image_begin_read_from_file, (png_imagep image, const char* file_name), (image,        \
      file_name))                                                                                  \
  X(int, png_image_finish_read, (png_imagep image, png_const_colorp background, void* buffer,      \
      png_int_32 row_stride, void* colormap), (image, background, buffer, row_stride, colormap))   \
  X(void, png_image_free, (png_imagep image), (image))                                             \
  X(void, png_init_io, (png_structrp png_ptr, png_FILE_p fp), (png_ptr, fp))                       \
  X(void, png_set_IHDR, (png_const_structrp png_ptr, png_inforp info_ptr, png_uint_32 width,       \
      png_uint_32 height, int bit_depth, int color_type, int interlace_method,                     \
      int compression_method, int filter_method), (png_ptr, info_ptr, width, height, bit_depth,    \
      color_type, interlace_method, compression_method, filter_method))                            \
  X(void, png_set_compression_level, (png_structrp png_ptr, int level), (png_ptr, level))          \
  X(void, png_set_compression_strategy, (png_structrp png_ptr, int strategy), (png_ptr,            \
      strategy))                                                                                   \
  X(void, png_set_filler, (png_structrp png_ptr, png_uint_32 filler, int flags), (png_ptr,         \
      filler, flags))                                                                              \
  X(void, png_set_filter, (png_structrp png_ptr, int method, int filters), (png_ptr, method,       \
      filters))                                                                                    \
  X(jmp_buf*, png_set_longjmp_fn, (png_structrp png_ptr, png_longjmp_ptr longjmp_fn,               \
      size_t jmp_buf_size), (png_ptr, longjmp_fn, jmp_buf_size))                                   \
  X(void, png_write_end, (png_structrp png_ptr, png_inforp info_ptr), (png_ptr, info_ptr))         \
  X(void, png_write_image, (png_structrp png_ptr, png_bytepp image), (png_ptr, image))             \
  X(void, png_write_info, (png_structrp png_ptr, png_const_inforp info_ptr), (png_ptr, info_ptr))

// png_longjmp does not return (PNG_NORETURN): its definition is written out below.
#define KYTOON_PNG_FUNCTIONS(X) \
  KYTOON_PNG_FORWARDED(X)       \
  X(void, png_longjmp, (png_const_structrp png_ptr, int val), (png_ptr, val))

KYTOON_LAZY_TABLE(png_api, kPng, KYTOON_PNG_FUNCTIONS)

#define KYTOON_PNG_FORWARD(ret, name, params, args) \
  KYTOON_LAZY_FORWARD(png_api, ret, name, params, args)
KYTOON_PNG_FORWARDED(KYTOON_PNG_FORWARD)

extern "C" void png_longjmp(png_const_structrp png_ptr, int val) {
  png_api().png_longjmp(png_ptr, val);
  std::abort();  // not reached: libpng's png_longjmp jumps, or aborts itself
}
