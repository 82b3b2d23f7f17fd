#include "pathwarp/tools/text_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "pathwarp/tools/input_error.h"

namespace pathwarp {

std::string ReadTextFile(const std::string& path, size_t max_bytes) {
  if (path.empty()) throw InputError(path, "", "empty file name");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));

  struct stat info {};
  if (::fstat(fd, &info) == 0 && S_ISDIR(info.st_mode)) {
    ::close(fd);
    throw InputError(path, "", "cannot read: is a directory");
  }

  // read to the end, retrying on EINTR
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int saved_errno = errno;
      ::close(fd);
      throw InputError(path, "", std::string("cannot read: ") + std::strerror(saved_errno));
    }
    if (text.size() + static_cast<size_t>(n) > max_bytes) {
      ::close(fd);
      throw InputError(
          path, "", "file larger than the maximum of " + std::to_string(max_bytes >> 20) + " MiB");
    }
    text.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return text;
}

}  // namespace pathwarp
