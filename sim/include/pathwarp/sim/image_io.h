// PNG stills through libpng: 8-bit RGB, written atomically.
#ifndef PATHWARP_SIM_IMAGE_IO_H_
#define PATHWARP_SIM_IMAGE_IO_H_

#include <span>
#include <string>
#include <vector>

namespace pathwarp {

// An 8-bit RGB image, height x width x 3 bytes, row-major, top row first.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgb;
};

// Writes `rgb` (height x width x 3 bytes, top row first) to `path` as a PNG.
// Writes a temporary file beside `path` and renames it, so `path` is either
// untouched or complete. Throws std::invalid_argument when the buffer size
// does not match width x height x 3 or a size is not positive, and
// std::runtime_error naming the file when it cannot be written (no file is
// left behind).
void WritePng(const std::string& path, int width, int height, std::span<const unsigned char> rgb);

// Reads an 8-bit or 16-bit gray, gray-alpha, RGB or RGBA PNG (palette
// images too) into RGB. Throws std::runtime_error naming the file on failure.
RgbImage ReadPng(const std::string& path);

}  // namespace pathwarp

#endif  // PATHWARP_SIM_IMAGE_IO_H_
