#pragma once
// Runs a built program through the shell with its arguments quoted: its exit status, stdout
// and stderr (the tests of tools/ and of the command-line rule share this).
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gazed::test {

struct ProgramRun {
  int status = -1;  ///< the exit status, -1 when the program did not exit (a signal)
  std::string out, err;
};

/// `s` as one shell word.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// `prefix program args...` run by the shell (prefix: e.g. "cd DIR && VAR=x ", or "").
inline ProgramRun run_program(const std::string& program, const std::vector<std::string>& args,
                              const std::string& prefix = "") {
  ProgramRun r;
  char err_name[] = "/tmp/run_program_errXXXXXX";
  const int fd = mkstemp(err_name);
  if (fd < 0) return r;
  close(fd);
  std::string cmd = prefix + shell_quote(program);
  for (const std::string& a : args) cmd.append(" ").append(shell_quote(a));
  cmd.append(" 2>").append(shell_quote(err_name));
  if (FILE* p = popen(cmd.c_str(), "r")) {
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    const int status = pclose(p);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::ifstream in(err_name);
  std::ostringstream err;
  err << in.rdbuf();
  r.err = err.str();
  std::remove(err_name);
  return r;
}

}  // namespace gazed::test
