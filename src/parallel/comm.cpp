#include "parallel/comm.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace sonodem {

namespace {
// Passes what a stream writes on to a FileSink at increasing offsets, through a 1 MiB buffer;
// writes of 1 MiB or more go out directly, uncopied. Stops at the first failure.
class ChunkBuffer final : public std::streambuf {
 public:
  ChunkBuffer(std::uint64_t offset, const FileSink& sink) : at_(offset), sink_(sink), buffer_(kBytes) { reset(); }
  const std::string& failure() const { return failure_; }
  std::uint64_t written() const { return written_; }
  bool flush_buffer() {
    const auto n = static_cast<std::size_t>(pptr() - pbase());
    reset();
    return n == 0 || emit(buffer_.data(), n);
  }

 protected:
  int_type overflow(int_type c) override {
    if (!flush_buffer()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (static_cast<std::size_t>(n) < kBytes) return std::streambuf::xsputn(s, n);
    return flush_buffer() && emit(s, static_cast<std::size_t>(n)) ? n : 0;
  }
  int sync() override { return flush_buffer() ? 0 : -1; }

 private:
  static constexpr std::size_t kBytes = std::size_t{1} << 20;
  void reset() { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  bool emit(const char* data, std::size_t n) {
    if (!failure_.empty()) return false;
    failure_ = sink_(at_, data, n);
    at_ += n;
    written_ += n;
    return failure_.empty();
  }
  std::uint64_t at_, written_ = 0;
  const FileSink& sink_;
  std::vector<char> buffer_;
  std::string failure_;
};
}  // namespace

std::uint64_t stream_through(const std::function<void(std::ostream&)>& produce, std::uint64_t offset,
                             const FileSink& sink, std::string& failure) {
  ChunkBuffer buffer(offset, sink);
  std::ostream out(&buffer);
  produce(out);
  buffer.flush_buffer();
  failure = buffer.failure();
  return buffer.written();
}

std::string write_piece(const FilePiece& piece, const FileSink& sink) {
  if (!piece.produce) return piece.bytes == 0 ? std::string() : sink(piece.offset, piece.data, piece.bytes);
  std::string failure;
  std::uint64_t written = 0;
  try {
    written = stream_through(piece.produce, piece.offset, sink, failure);
  } catch (const std::exception& e) {
    return std::string("serialise: ") + e.what();
  }
  if (!failure.empty()) return failure;
  if (written != piece.bytes)
    return "serialise: internal error: " + std::to_string(written) + " bytes produced, " +
           std::to_string(piece.bytes) + " expected";
  return {};
}

std::string write_file_posix(const std::string& path, const std::vector<FilePiece>& pieces) {
  const auto failed = [](const char* what, int err) { return std::string(what) + ": " + std::strerror(err); };
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return failed("open", errno);
  const FileSink sink = [&](std::uint64_t offset, const char* data, std::size_t n) -> std::string {
    for (std::size_t done = 0; done < n;) {
      const ssize_t w = ::pwrite(fd, data + done, n - done, static_cast<off_t>(offset + done));
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) return failed("write", w < 0 ? errno : ENOSPC);
      done += static_cast<std::size_t>(w);
    }
    return {};
  };
  for (const FilePiece& piece : pieces) {
    const std::string failure = write_piece(piece, sink);
    if (!failure.empty()) {
      ::close(fd);
      return failure;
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
