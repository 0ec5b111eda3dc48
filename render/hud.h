// The heads-up display of a 3-D frame: lines of text (time, wind speed, mode, lambda) drawn
// with cairo in the top-left corner of a finished image, on a translucent backdrop so that
// they read over any background. Pure CPU, no GL.
#pragma once

#include <string>
#include <vector>

#include "render/scene.h"

namespace kytoon::render {

// Draws `lines` onto `image` (in place). The text height scales with the image height
// (16 px per line at 720 px); an empty list leaves the image unchanged.
void draw_hud(Image& image, const std::vector<std::string>& lines);

}  // namespace kytoon::render
