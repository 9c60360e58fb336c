#pragma once
// Runs a shell command and collects what it prints on stdout (append " 2>&1" for stderr too), for tests
// that drive the kicklab binary or the scripts.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace kicklab::testing {

struct CommandOutput {
  int status = -1;  // the exit code; -1 when the command could not start or did not exit normally
  std::string out;
};

inline CommandOutput run_command(const std::string& command) {
  CommandOutput r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace kicklab::testing
