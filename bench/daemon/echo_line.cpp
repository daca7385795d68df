// gazed_echo_line IN OUT: the baseline of bench_latency. Reads lines from the tty IN and writes
// each one, as soon as its LF has arrived, to the tty OUT: what the simplest program on the
// same two ptys would do (raw mode, a blocking read(), one write() a line). The latency of this
// path is the floor of the ptys, the scheduler and the harness; gazed's path is compared to it.

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace {

int open_raw(const char* path) {
  const int fd = ::open(path, O_RDWR | O_NOCTTY);
  if (fd < 0) {
    std::fprintf(stderr, "gazed_echo_line: open %s: %s\n", path, std::strerror(errno));
    return -1;
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) == 0) {
    ::cfmakeraw(&tio);
    tio.c_cc[VMIN] = 1;
    tio.c_cc[VTIME] = 0;
    ::tcsetattr(fd, TCSANOW, &tio);
  }
  return fd;
}

bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: gazed_echo_line IN OUT (copies each line read from IN to OUT)\n");
    return 2;
  }
  const int in = open_raw(argv[1]);
  const int out = open_raw(argv[2]);
  if (in < 0 || out < 0) return 1;
  char line[256];
  std::size_t used = 0;
  char buf[256];
  for (;;) {
    const ssize_t n = ::read(in, buf, sizeof buf);
    if (n == 0) return 0;
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno == EIO ? 0 : 1;  // EIO: the pty was hung up
    }
    for (ssize_t i = 0; i < n; ++i) {
      if (used < sizeof line) line[used++] = buf[i];
      if (buf[i] == '\n') {
        if (!write_all(out, line, used)) return 1;
        used = 0;
      }
    }
  }
}
