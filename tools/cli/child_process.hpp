// Child processes of `spacs` (the bridge, the plant, the controller): started
// with their output in a log file, watched, and stopped in order.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace spacs::tools {

class ChildProcess {
 public:
  // Starts `program` with `args`, stdout and stderr appended to `log_path`.
  // Throws std::runtime_error when it cannot be started.
  ChildProcess(std::string name, const std::string& program, const std::vector<std::string>& args,
               const std::string& log_path);
  ~ChildProcess();  // kills (SIGKILL) a child still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }

  // Exit status if it has ended (exit code, or 128 + signal), without blocking.
  std::optional<int> poll();
  // Sends `signal`, then waits up to `grace` and kills it if it is still there.
  int stop(int signal, std::chrono::milliseconds grace);
  // Waits up to `timeout` for it to end by itself.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  // How the last status reads: "exited with code 3", "killed by signal 9 (Killed)".
  static std::string describe(int status);

 private:
  std::string name_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// Directory of the running executable (build/bin or <prefix>/bin): where the
// sibling programs spacs-bridge, spacs-plant and spacs-controller live.
std::string executable_dir();

}  // namespace spacs::tools
