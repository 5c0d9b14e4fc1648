#pragma once
// Test utility: runs the scooter-twin binary (SCOOTER_TWIN_BIN, set by CMake) as a user would,
// through the shell, and returns its exit code and its stdout and stderr together.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace scooter::testing_cli {

struct CommandResult {
  int exit_code = 0;
  std::string output;  // stdout and stderr
};

/// `prefix` goes before the binary (e.g. "prlimit --fsize=5000"), `args` after it.
inline CommandResult run(const std::string& args, const std::string& prefix = "") {
  const std::string command =
      prefix + (prefix.empty() ? "" : " ") + std::string(SCOOTER_TWIN_BIN) + " " + args + " 2>&1";
  CommandResult r;
  FILE* pipe = popen(command.c_str(), "r");
  std::array<char, 4096> buffer;
  while (fgets(buffer.data(), buffer.size(), pipe)) r.output += buffer.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace scooter::testing_cli
