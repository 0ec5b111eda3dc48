// Turning a failed cairo drawing into kytoon's two kinds of failure, in kytoon's words: the
// drawing library's own status text never reaches a user. A file that cannot be written is
// bad input (the user's output folder); anything else is a failure of the drawing, named by
// what was being drawn and the file.
#pragma once

#include <cairo.h>
#include <filesystem>
#include <fmt/format.h>
#include <string>

#include "models/errors.h"

namespace kytoon::render {

// Throws if `status` is not CAIRO_STATUS_SUCCESS: InputError(file, 0, "", ...) when the file
// cannot be written, NumericalError otherwise; `what` says what was being drawn ("the speed
// plot", "the mode plot").
inline void check_drawing(cairo_status_t status, const std::string& what,
                          const std::filesystem::path& file) {
  if (status == CAIRO_STATUS_SUCCESS) return;
  switch (status) {
    case CAIRO_STATUS_WRITE_ERROR:
    case CAIRO_STATUS_FILE_NOT_FOUND:
      throw InputError(file.string(), 0, "", fmt::format("cannot write {}", what));
    case CAIRO_STATUS_READ_ERROR:
      throw InputError(file.string(), 0, "", fmt::format("cannot read {}", what));
    case CAIRO_STATUS_NO_MEMORY:
      throw NumericalError(fmt::format("{}: out of memory while drawing {}", file.string(), what));
    case CAIRO_STATUS_INVALID_STRING:
      throw NumericalError(fmt::format("{}: a text of {} is not UTF-8 and cannot be drawn",
                                       file.string(), what));
    case CAIRO_STATUS_INVALID_SIZE:
      throw NumericalError(fmt::format("{}: {} is too large to draw", file.string(), what));
    default:
      throw NumericalError(fmt::format("{}: drawing {} failed (drawing library status {})",
                                       file.string(), what, static_cast<int>(status)));
  }
}

}  // namespace kytoon::render
