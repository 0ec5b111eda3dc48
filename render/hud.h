// The heads-up display of a 3-D frame: lines of text (time, wind speed, mode, lambda) drawn
// with cairo in the top-left corner of a finished image, on a translucent backdrop so that
// they read over any background. Pure CPU, no GL.
#pragma once

#include <string>
#include <vector>

#include "render/scene.h"

namespace kytoon::render {

// Draws `lines` onto `image` (in place). The text height scales with the image height
// (16 px per line at 720 px), and shrinks (to 6 px at the least) where the longest line
// would not fit the image's width; an empty list leaves the image unchanged.
void draw_hud(Image& image, const std::vector<std::string>& lines);

// The frame of an inset view (render/scene.h, Frame3d::insets): a dark border 2 px wide (at
// 720 px; scaled with the image height) just inside `inset`, and `label` as a caption just
// above it (inside its top-left corner when the image has no room above) on the same
// backdrop as the heads-up display, its text 85 % of the display's, moved left (or made
// smaller) where it would cross the image's right edge.
void draw_inset_frame(Image& image, const Viewport& inset, const std::string& label);

}  // namespace kytoon::render
