#pragma once
// One writer per results folder: a run, a merge or a grasp-eval holds an exclusive advisory lock
// (flock) on `<folder>/.lock` for as long as it writes there. A second writer fails at once with
// an error naming the folder and the holder (its process id and command line, which the holder
// writes into the lock file), instead of both writing and losing each other's attempts. The lock
// goes with the process: a killed run leaves no stale lock, only the file.
// Test: Cli.TwoRunsOnOneFolderTheSecondIsRefused (tests/app/cli_test.cpp).

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace scooter::durable {

class FolderLock {
 public:
  /// Creates `folder` if need be and locks it; throws std::runtime_error naming the folder and
  /// the process that holds it, or the system's reason when the lock file cannot be opened.
  explicit FolderLock(const std::filesystem::path& folder)
      : file_((folder.empty() ? std::filesystem::path(".") : folder) / ".lock") {
    std::filesystem::create_directories(file_.parent_path());
    fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw std::runtime_error(file_.string() +
                               ": cannot open the folder's lock file: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      std::string holder;
      std::ifstream in(file_);
      std::getline(in, holder);
      ::close(fd_);
      fd_ = -1;
      if (error != EWOULDBLOCK)
        throw std::runtime_error(file_.string() +
                                 ": cannot lock the folder: " + std::strerror(error));
      throw std::runtime_error(file_.parent_path().string() +
                               ": another process is writing there (" +
                               (holder.empty() ? std::string("its process unknown") : holder) +
                               "); one writer per results folder: wait for it, or use another "
                               "--out");
    }
    // Who holds it, for the next one to be told.
    const std::string who = "process " + std::to_string(::getpid()) + ": " + commandLine() + "\n";
    if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, who.data(), who.size(), 0);
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  /// This process's command line, its arguments separated by spaces (/proc/self/cmdline).
  static std::string commandLine() {
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (char& c : text)
      if (c == '\0') c = ' ';
    while (!text.empty() && text.back() == ' ') text.pop_back();
    return text.empty() ? "?" : text;
  }

  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace scooter::durable
