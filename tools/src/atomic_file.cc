#include "pathwarp/tools/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include "pathwarp/output_file.h"

namespace pathwarp {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& reason) {
  throw OutputError("cannot write " + path + ": " + reason);
}

// writes all of `data`, retrying on short writes and EINTR; false with errno set on failure
bool WriteAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  namespace fs = std::filesystem;
  if (path.empty()) Fail(path, "empty path");
  const fs::path target(path);
  if (!target.has_filename()) Fail(path, "not a file name");

  // create the parent directories
  const fs::path parent = target.parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) Fail(path, "cannot create directory " + parent.string() + ": " + ec.message());
  }
  std::error_code ec;
  if (fs::is_directory(target, ec)) Fail(path, "is a directory");

  // a unique temporary name beside the target
  static std::atomic<unsigned long> counter{0};
  const std::string tmp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));

  const TemporaryFileGuard guard(tmp);  // removed if the process is interrupted
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) Fail(path, std::strerror(errno));

  // write, flush, close; on any failure remove the temporary file
  bool ok = WriteAll(fd, contents.data(), contents.size());
  int saved_errno = errno;
  if (ok && ::fsync(fd) != 0) {
    ok = false;
    saved_errno = errno;
  }
  if (::close(fd) != 0 && ok) {
    ok = false;
    saved_errno = errno;
  }
  if (ok && ::rename(tmp.c_str(), path.c_str()) != 0) {
    ok = false;
    saved_errno = errno;
  }
  if (!ok) {
    ::unlink(tmp.c_str());
    Fail(path, std::strerror(saved_errno));
  }

  // make the rename durable (best effort)
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

}  // namespace pathwarp
