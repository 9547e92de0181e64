#pragma once
// PNG files through libpng (Debian libpng-dev): 8-bit RGB, no interlace. Not RT.

#include <string>

#include "tools/ga/offscreen_renderer.hpp"

namespace poise::ga {

// Throws std::runtime_error when the file cannot be written.
void write_png(const std::string& path, const RgbImage& image);
// Reads an 8-bit RGB PNG as written above (for tests). Throws std::runtime_error.
RgbImage read_png(const std::string& path);

}  // namespace poise::ga
