#pragma once
// For the tests that run the built programs (e2e, the gazectl suite): a folder of the test's
// own, kept when the test failed; a child process, spawned with its stdin and outputs given as
// files or as descriptors (a pty), waited for with a timeout, killed (SIGKILL) if still running
// when destroyed, so a failing test leaves nothing behind.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace gazed::test_support {

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A folder under the temporary directory, /tmp/<prefix>-XXXXXX. Kept when the test failed
/// (its path is printed), removed otherwise.
class TempDir {
 public:
  /// Under $GAZED_E2E_TMP when it is set (scripts/soak: a parent of its own, out of reach of
  /// whatever clears /tmp during an hour's run), else the system's temporary folder.
  explicit TempDir(const std::string& prefix) {
    const char* parent = std::getenv("GAZED_E2E_TMP");
    const std::filesystem::path base = parent != nullptr && *parent != 0
                                           ? std::filesystem::path(parent)
                                           : std::filesystem::temp_directory_path();
    std::string tmpl = (base / (prefix + "-XXXXXX")).string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    if (::testing::Test::HasFailure()) {
      std::fprintf(stderr, "outputs kept in %s\n", path_.c_str());
      return;
    }
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// Where a child's stdin, stdout and stderr go: a descriptor (>= 0, e.g. a pty's slave) or,
/// when it is -1, the path (stdin /dev/null when the path is empty too).
struct Stdio {
  std::string in_path, out_path, err_path;
  int in_fd = -1, out_fd = -1, err_fd = -1;
};

class Process {
 public:
  Process(std::vector<std::string> argv, const std::string& out_path, const std::string& err_path)
      : Process(std::move(argv), Stdio{{}, out_path, err_path}) {}
  Process(std::vector<std::string> argv, const Stdio& io)
      : out_path_(io.out_path), err_path_(io.err_path) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    auto route = [&](int fd, int target, const std::string& path, int flags) {
      if (fd >= 0)
        posix_spawn_file_actions_adddup2(&fa, fd, target);
      else
        posix_spawn_file_actions_addopen(&fa, target, path.empty() ? "/dev/null" : path.c_str(),
                                         flags, 0644);
    };
    route(io.in_fd, STDIN_FILENO, io.in_path, O_RDONLY);
    route(io.out_fd, STDOUT_FILENO, io.out_path, O_WRONLY | O_CREAT | O_TRUNC);
    route(io.err_fd, STDERR_FILENO, io.err_path, O_WRONLY | O_CREAT | O_TRUNC);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    if (io.in_fd >= 0) posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSID);  // the pty's session
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    const int rc = ::posix_spawn(&pid_, args[0], &fa, &attr, args.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) throw std::runtime_error("cannot spawn " + argv[0] + ": " + std::strerror(rc));
  }
  ~Process() {
    if (pid_ > 0 && !status_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) const {
    if (!status_) ::kill(pid_, sig);
  }
  /// Still running (reaps it if it ended).
  bool running() {
    if (status_) return false;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) status_ = st;
    return !status_;
  }
  /// The exit code once ended (-signal when killed by one), nullopt while running.
  std::optional<int> exit_code() {
    if (running()) return std::nullopt;
    return WIFEXITED(*status_) ? WEXITSTATUS(*status_) : -WTERMSIG(*status_);
  }
  /// Waits up to timeout_s; the exit code, or nullopt if still running.
  std::optional<int> wait(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (running() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return exit_code();
  }
  std::string out() const { return read_text(out_path_); }
  std::string err() const { return read_text(err_path_); }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string out_path_, err_path_;
};

}  // namespace gazed::test_support
