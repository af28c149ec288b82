#pragma once
// A child process whose standard output a test reads line by line while it runs (the
// learner processes of the PostgreSQL tests), and may kill.

#include <sys/types.h>

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace sbcorla::test {

class ChildProcess {
 public:
  /// Starts argv[0] with the rest as its arguments, standard input /dev/null, standard
  /// error inherited; std::runtime_error when it cannot.
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();  ///< kills it (SIGKILL) if it still runs, and reaps it
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The next line of its output, without the newline; nullopt at its end.
  std::optional<std::string> line();
  /// Every line left.
  std::vector<std::string> rest();
  void kill(int signal);
  /// Waits for it: its exit code, or 128 + the signal that ended it.
  int wait();
  [[nodiscard]] pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::FILE* out_ = nullptr;
  std::optional<int> status_;
};

}  // namespace sbcorla::test
