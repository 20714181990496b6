#include "parallel/comm.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace sonodem {

std::string write_file_posix(const std::string& path, const std::vector<FilePiece>& pieces) {
  const auto failed = [](const char* what, int err) { return std::string(what) + ": " + std::strerror(err); };
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return failed("open", errno);
  for (const FilePiece& piece : pieces) {
    std::uint64_t done = 0;
    while (done < piece.bytes) {
      const ssize_t w = ::pwrite(fd, piece.data + done, piece.bytes - done, static_cast<off_t>(piece.offset + done));
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        const int err = w < 0 ? errno : ENOSPC;
        ::close(fd);
        return failed("write", err);
      }
      done += static_cast<std::uint64_t>(w);
    }
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    return failed("fsync", err);
  }
  if (::close(fd) != 0) return failed("close", errno);
  return {};
}

}  // namespace sonodem
