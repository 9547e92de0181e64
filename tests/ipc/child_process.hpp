#pragma once
// A child process for the cross-process tests: spawn, wait with a timeout, kill.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace poise::test {

class ChildProcess final {
 public:
  // stdout_file: where the child's stdout goes ("" = inherit). pipe_stdin: the child reads
  // what write_stdin() sends.
  explicit ChildProcess(const std::vector<std::string>& argv, const std::string& stdout_file = "",
                        bool pipe_stdin = false) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    int in[2] = {-1, -1};
    if (pipe_stdin && pipe(in) == 0) {
      posix_spawn_file_actions_adddup2(&fa, in[0], STDIN_FILENO);
      posix_spawn_file_actions_addclose(&fa, in[1]);
      stdin_ = in[1];
    }
    if (!stdout_file.empty()) {
      posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, stdout_file.c_str(),
                                       O_WRONLY | O_CREAT | O_TRUNC, 0644);
    }
    if (posix_spawn(&pid_, args[0], &fa, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    if (in[0] >= 0) ::close(in[0]);
  }
  ~ChildProcess() {
    close_stdin();
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }

  bool write_stdin(const std::string& s) {
    return stdin_ >= 0 && ::write(stdin_, s.data(), s.size()) == static_cast<ssize_t>(s.size());
  }
  void close_stdin() {
    if (stdin_ >= 0) ::close(stdin_);
    stdin_ = -1;
  }

  // True once the child has exited (then exit_code() is valid).
  bool poll_exit() {
    if (exited_ || pid_ <= 0) return exited_;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    return exited_;
  }
  bool wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!poll_exit()) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }
  int exit_code() const { return code_; }

 private:
  pid_t pid_ = -1;
  int stdin_ = -1;  // the write end of the child's stdin, with pipe_stdin
  bool exited_ = false;
  int code_ = -1;
};

}  // namespace poise::test
