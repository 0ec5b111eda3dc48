#include "render/hud.h"

#include <algorithm>
#include <cairo.h>
#include <cmath>
#include <memory>

namespace kytoon::render {

namespace {

// Draws `lines` in a block whose top-left corner is (ox, oy) of `image`, `size` px text. A
// block wider than the image is drawn with a smaller font that fits it (the text scales
// with the font, monospace), down to kLeastFont; a block that would cross the image's right
// edge moves left until it ends at the edge.
constexpr double kLeastFont = 6.0;  // px

void text_block(Image& image, int ox, int oy, const std::vector<std::string>& lines, double size) {
  if (lines.empty() || ox >= image.width || oy >= image.height || ox < 0 || oy < 0) return;
  // Measure the text on a scratch surface, then draw it on a transparent ARGB surface of the
  // backdrop's size only and blend that corner over the image (the frame's hot path: the
  // rest of the image is left alone).
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> scratch(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1), &cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> measure(cairo_create(scratch.get()),
                                                             &cairo_destroy);
  const auto set_font = [&](cairo_t* c) {
    cairo_select_font_face(c, "DejaVu Sans Mono", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(c, size);
  };
  const auto text_width = [&] {
    set_font(measure.get());
    double widest = 0.0;
    for (const auto& l : lines) {
      cairo_text_extents_t e;
      cairo_text_extents(measure.get(), l.c_str(), &e);
      widest = std::max(widest, e.x_advance);
    }
    return widest;
  };
  double width = text_width();
  // The block is width + 3 pad wide, pad = 0.6 size; both scale with the font.
  const double room = image.width - 2.0;
  // Hinting rounds the glyphs' advances to whole pixels, so the width is not quite linear in
  // the size: shrink again until it fits (a few steps at most).
  for (int i = 0; i < 8 && width + 1.8 * size > room && size > kLeastFont; ++i) {
    size = std::max(kLeastFont, size * std::min(0.97, room / (width + 1.8 * size)));
    width = text_width();
  }
  const double pad = 0.6 * size, step = 1.35 * size;
  ox = std::max(0, std::min(ox, image.width - static_cast<int>(std::ceil(width + 3.0 * pad)) - 1));
  const int w = std::min(image.width - ox, static_cast<int>(std::ceil(width + 3.0 * pad)) + 1);
  const int h = std::min(image.height - oy,
                         static_cast<int>(std::ceil(step * static_cast<double>(lines.size()) + 1.5 * pad)) + 1);
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h), &cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()), &cairo_destroy);
  set_font(cr.get());
  cairo_set_source_rgba(cr.get(), 1.0, 1.0, 1.0, 0.72);
  cairo_rectangle(cr.get(), 0.5 * pad, 0.5 * pad, width + 2 * pad,
                  step * static_cast<double>(lines.size()) + pad);
  cairo_fill(cr.get());
  cairo_set_source_rgba(cr.get(), 0.08, 0.08, 0.12, 1.0);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    cairo_move_to(cr.get(), 1.5 * pad, 0.5 * pad + step * static_cast<double>(i + 1));
    cairo_show_text(cr.get(), lines[i].c_str());
  }
  cairo_surface_flush(surface.get());
  // Premultiplied ARGB32 (native-endian 32-bit words) over the RGBA bytes.
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < h; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < w; ++x) {
      const std::uint32_t p = row[x];
      const unsigned a = p >> 24;
      if (a == 0) continue;
      std::uint8_t* d = image.pixel(ox + x, oy + y);
      const unsigned src[3] = {(p >> 16) & 0xff, (p >> 8) & 0xff, p & 0xff};
      for (int c = 0; c < 3; ++c)
        d[c] = static_cast<std::uint8_t>(src[c] + (d[c] * (255u - a) + 127u) / 255u);
    }
  }
}

double font_size(const Image& image) { return std::max(9.0, 16.0 * image.height / 720.0); }

}  // namespace

void draw_hud(Image& image, const std::vector<std::string>& lines) {
  if (lines.empty() || image.width <= 0 || image.height <= 0) return;
  text_block(image, 0, 0, lines, font_size(image));
}

void draw_inset_frame(Image& image, const Viewport& inset, const std::string& label) {
  const int x0 = std::max(0, inset.x), y0 = std::max(0, inset.y);
  const int x1 = std::min(image.width, inset.x + inset.width);
  const int y1 = std::min(image.height, inset.y + inset.height);
  if (x1 <= x0 || y1 <= y0) return;
  // A 2 px dark border just inside the rectangle.
  const int border = std::max(1, static_cast<int>(std::lround(2.0 * image.height / 720.0)));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      if (x - x0 < border || x1 - 1 - x < border || y - y0 < border || y1 - 1 - y < border) {
        std::uint8_t* d = image.pixel(x, y);
        d[0] = 40, d[1] = 44, d[2] = 52, d[3] = 255;
      }
  if (label.empty()) return;
  // The label as a caption just above the rectangle (text_block's height for one line),
  // where it hides nothing of the view; inside its top edge when there is no room above.
  const double size = 0.85 * font_size(image);
  const int caption = static_cast<int>(std::ceil(1.35 * size + 1.5 * 0.6 * size)) + 1;
  const int oy = inset.y - caption >= 0 ? inset.y - caption : y0 + border;
  text_block(image, std::max(0, x0 - static_cast<int>(0.5 * 0.6 * size)), oy, {label}, size);
}

}  // namespace kytoon::render
