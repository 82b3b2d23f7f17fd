// Helpers for the fuzz targets: the readers take file names, so each input
// is written to a file of this process (in /dev/shm when available).
#ifndef PATHWARP_TESTS_FUZZ_FUZZ_INPUT_H_
#define PATHWARP_TESTS_FUZZ_FUZZ_INPUT_H_

#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace pathwarp::fuzz {

// "<dir>/pathwarp-fuzz-<pid>/input<extension>", rewritten with `data`
inline std::string WriteInput(const uint8_t* data, size_t size, const std::string& extension) {
  static const std::string dir = [] {
    std::error_code ec;
    std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec)
                                     ? std::filesystem::path("/dev/shm")
                                     : std::filesystem::temp_directory_path();
    const std::filesystem::path d = base / ("pathwarp-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  const std::string path = dir + "/input" + extension;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) std::abort();
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n <= 0) std::abort();
    done += static_cast<size_t>(n);
  }
  ::close(fd);
  return path;
}

}  // namespace pathwarp::fuzz

#endif  // PATHWARP_TESTS_FUZZ_FUZZ_INPUT_H_
