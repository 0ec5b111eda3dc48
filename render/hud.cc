#include "render/hud.h"

#include <algorithm>
#include <cairo.h>
#include <cmath>
#include <memory>

namespace kytoon::render {

void draw_hud(Image& image, const std::vector<std::string>& lines) {
  if (lines.empty() || image.width <= 0 || image.height <= 0) return;
  const double size = std::max(9.0, 16.0 * image.height / 720.0);  // font size, px
  const double pad = 0.6 * size, step = 1.35 * size;
  // Draw the text on a transparent ARGB surface, then blend it over the image.
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width, image.height),
      &cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()), &cairo_destroy);
  cairo_select_font_face(cr.get(), "DejaVu Sans Mono", CAIRO_FONT_SLANT_NORMAL,
                         CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr.get(), size);
  double width = 0.0;
  for (const auto& l : lines) {
    cairo_text_extents_t e;
    cairo_text_extents(cr.get(), l.c_str(), &e);
    width = std::max(width, e.x_advance);
  }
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
  for (int y = 0; y < image.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const std::uint32_t p = row[x];
      const unsigned a = p >> 24;
      if (a == 0) continue;
      std::uint8_t* d = image.pixel(x, y);
      const unsigned src[3] = {(p >> 16) & 0xff, (p >> 8) & 0xff, p & 0xff};
      for (int c = 0; c < 3; ++c)
        d[c] = static_cast<std::uint8_t>(src[c] + (d[c] * (255u - a) + 127u) / 255u);
    }
  }
}

}  // namespace kytoon::render
