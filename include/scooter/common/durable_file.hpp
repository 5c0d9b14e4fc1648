#pragma once
// Files a user must not lose: a whole file is written to a temporary beside it,
// flushed to the disk and checked, then renamed over the old one, so a full disk, a file-size
// limit or a kill leaves the old file whole; an append-only log checks every write. Errors name
// the file and the system's reason ("No space left on device", "File too large").
// Test: Cli.AFullDiskStopsTheRunWithNothingLostAndResumeContinuesIt (tests/app/cli_test.cpp).

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace scooter::durable {

/// A write that did not reach the file: the file, what was being done, the system's reason.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

[[noreturn]] inline void fail(const std::filesystem::path& file, const char* doing, int error) {
  throw WriteError(file.string() + ": " + doing + " failed: " + std::strerror(error));
}

/// Writes all of `text` to `fd`, or throws naming `file`.
inline void writeAll(int fd, const std::string& text, const std::filesystem::path& file) {
  const char* at = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, at, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(file, "write", n < 0 ? errno : ENOSPC);
    at += n;
    left -= static_cast<std::size_t>(n);
  }
}

}  // namespace detail

/// Replaces `file` by `content`: written to `<file>.tmp`, fsync'ed, closed, renamed over `file`.
/// On any error the temporary is removed, `file` is as it was, and WriteError is thrown.
inline void replaceFile(const std::filesystem::path& file, const std::string& content) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) detail::fail(tmp, "open", errno);
  try {
    detail::writeAll(fd, content, tmp);
    if (::fsync(fd) != 0) detail::fail(tmp, "fsync", errno);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    detail::fail(tmp, "close", error);
  }
  if (::rename(tmp.c_str(), file.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    detail::fail(file, "rename", error);
  }
  // The rename itself survives a crash once the folder is on the disk.
  const std::filesystem::path dir = file.parent_path().empty() ? "." : file.parent_path();
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

/// An append-only file whose every append is written at once and checked.
class AppendFile {
 public:
  /// Opens (creating) `file` for appending; throws WriteError.
  explicit AppendFile(const std::filesystem::path& file) : file_(file) {
    fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) detail::fail(file, "open", errno);
  }
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  ~AppendFile() {
    if (fd_ >= 0) ::close(fd_);
  }

  const std::filesystem::path& path() const { return file_; }
  /// Appends `text`; throws WriteError if not all of it was written (a part may have been: a
  /// line cut at the end, which --resume drops).
  void append(const std::string& text) { detail::writeAll(fd_, text, file_); }

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace scooter::durable
