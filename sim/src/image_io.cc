#include "pathwarp/sim/image_io.h"

#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "pathwarp/output_file.h"

namespace pathwarp {

void WritePng(const std::string& path, int width, int height, std::span<const unsigned char> rgb) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("WritePng '" + path + "': expected a positive size, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  const size_t expected = static_cast<size_t>(width) * height * 3;
  if (rgb.size() != expected) {
    throw std::invalid_argument("WritePng '" + path + "': expected " + std::to_string(expected) +
                                " bytes for " + std::to_string(width) + "x" +
                                std::to_string(height) + " RGB, got " + std::to_string(rgb.size()));
  }

  // write beside the target, then rename over it
  const std::string tmp = path + ".tmp" + std::to_string(getpid());
  const TemporaryFileGuard guard(tmp);  // removed if the process is interrupted
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) {
    throw OutputError("cannot write PNG '" + path + "': " + std::strerror(errno));
  }
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  const int ok = png_image_write_to_stdio(&image, f, 0, rgb.data(), width * 3, nullptr);
  const std::string message = ok ? "" : image.message;
  png_image_free(&image);
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    std::remove(tmp.c_str());
    throw OutputError("cannot write PNG '" + path +
                      "': " + (ok ? std::string(std::strerror(errno)) : message));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw OutputError("cannot write PNG '" + path + "': " + reason);
  }
}

RgbImage ReadPng(const std::string& path) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    const std::string message = image.message;
    png_image_free(&image);
    throw std::runtime_error("cannot read PNG '" + path + "': " + message);
  }
  image.format = PNG_FORMAT_RGB;
  RgbImage out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    throw std::runtime_error("cannot read PNG '" + path + "': " + message);
  }
  return out;
}

}  // namespace pathwarp
