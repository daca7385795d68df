// gazectl jog --interactive (interactive.hpp): a small key loop over the control socket.

#include "interactive.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

namespace gazectl {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

/// The axes as jog names them, and as status names them.
constexpr std::array<const char*, 3> kJogAxes{"tilt", "left", "right"};
constexpr std::array<const char*, 3> kStatusAxes{"tilt", "pan_left", "pan_right"};
/// The steps `<` and `>` choose from, deg; the first one is kSteps[kFirstStep].
constexpr std::array<double, 6> kSteps{0.01, 0.05, 0.1, 0.5, 1.0, 5.0};
constexpr std::size_t kFirstStep = 2;
/// The live line is redrawn this often while no key comes.
constexpr int kRefreshMs = 100;
/// An Esc followed within this time by more bytes is a key's escape sequence (an arrow).
constexpr int kEscapeSequenceMs = 50;
/// Before zero: how close each moved axis must be to its destination (P reports 0.001 deg),
/// and how long the slews may take.
constexpr double kArrivedDeg = 0.0015;
constexpr double kArriveTimeoutS = 10.0;

/// The terminal in raw mode (no line editing, no echo, no signals from keys) while alive.
class RawTerminal {
 public:
  explicit RawTerminal(int fd) : fd_(fd) {
    ok_ = ::tcgetattr(fd_, &saved_) == 0;
    if (!ok_) return;
    termios raw = saved_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO | ISIG);
    raw.c_iflag &= ~static_cast<tcflag_t>(ICRNL | IXON);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    ok_ = ::tcsetattr(fd_, TCSANOW, &raw) == 0;
  }
  ~RawTerminal() {
    if (ok_) ::tcsetattr(fd_, TCSANOW, &saved_);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;
  bool ok() const { return ok_; }

 private:
  int fd_;
  termios saved_{};
  bool ok_ = false;
};

enum class Key { none, plus, minus, finer, coarser, tilt, left, right, next_axis, store, leave };

/// The next key within timeout_ms (Key::none: none came).
Key read_key(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return Key::none;
  char c = 0;
  if (::read(fd, &c, 1) != 1) return Key::leave;  // the terminal went away
  switch (c) {
    case '+':
    case '=': return Key::plus;
    case '-':
    case '_': return Key::minus;
    case '<':
    case ',': return Key::finer;
    case '>':
    case '.': return Key::coarser;
    case 't': return Key::tilt;
    case 'l': return Key::left;
    case 'r': return Key::right;
    case '\t': return Key::next_axis;
    case '\r':
    case '\n': return Key::store;
    case 'q':
    case 3: return Key::leave;  // 3: Ctrl-C (signals are off in raw mode)
    case 27: break;
    default: return Key::none;
  }
  // Esc alone leaves; ESC [ A..D are the arrows (up/right: +, down/left: -).
  pollfd more{fd, POLLIN, 0};
  if (::poll(&more, 1, kEscapeSequenceMs) <= 0) return Key::leave;
  char seq[2] = {0, 0};
  if (::read(fd, &seq[0], 1) != 1 || seq[0] != '[') return Key::leave;
  if (::read(fd, &seq[1], 1) != 1) return Key::leave;
  if (seq[1] == 'A' || seq[1] == 'C') return Key::plus;
  if (seq[1] == 'B' || seq[1] == 'D') return Key::minus;
  return Key::none;
}

std::string fixed3(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

class Session {
 public:
  Session(const Ask& ask, std::ostream& out) : ask_(ask), out_(out) {}

  /// Reads where the head is; false (the reason on stderr) when it cannot start.
  bool start() {
    const auto s = status();
    if (!s) return false;
    state_ = s->value("state", std::string("?"));
    const json& head = (*s)["head_deg"];
    const json& offsets = (*s)["calibration_offsets_deg"];
    for (std::size_t i = 0; i < 3; ++i) {
      if (!head.is_object() || !head[kStatusAxes[i]].is_number()) {
        std::cerr << "gazectl: jog: the axis angles are not known yet (state " << state_ << ")\n";
        return false;
      }
      start_deg_[i] = head[kStatusAxes[i]].get<double>() + offsets.value(kStatusAxes[i], 0.0);
    }
    out_ << "jog: t l r (or Tab) choose the axis, + - (or the arrows) move it, < > change the "
            "step;\n     Enter stores the angles as the calibration (zero), Esc puts everything "
            "back\n";
    draw(*s);
    return true;
  }

  int run(int fd) {
    for (;;) {
      const Key k = read_key(fd, kRefreshMs);
      switch (k) {
        case Key::none: break;
        case Key::plus:
          if (!jog(+1)) return 1;
          break;
        case Key::minus:
          if (!jog(-1)) return 1;
          break;
        case Key::finer: step_ = step_ > 0 ? step_ - 1 : 0; break;
        case Key::coarser: step_ = std::min(step_ + 1, kSteps.size() - 1); break;
        case Key::tilt: axis_ = 0; break;
        case Key::left: axis_ = 1; break;
        case Key::right: axis_ = 2; break;
        case Key::next_axis: axis_ = (axis_ + 1) % 3; break;
        case Key::store: return store();
        case Key::leave: return leave();
      }
      const auto s = status();
      if (!s) return 1;
      draw(*s);
    }
  }

 private:
  std::optional<json> request(const json& req) {
    const auto reply = ask_(req);
    if (!reply) {
      std::cerr << "\ngazectl: gazed closed the connection\n";
      return std::nullopt;
    }
    if (!reply->value("ok", false)) {
      std::cerr << "\ngazectl: gazed refused: " << reply->value("error", std::string("?")) << "\n";
      return std::nullopt;
    }
    return reply;
  }
  std::optional<json> status() { return request({{"cmd", "status"}}); }

  void draw(const json& s) {
    const json& head = s["head_deg"];
    out_ << "\r\x1b[K";
    for (std::size_t i = 0; i < 3; ++i) {
      const json& v = head.is_object() ? head[kStatusAxes[i]] : json();
      out_ << (i == axis_ ? "[" : " ") << kJogAxes[i] << " "
           << (v.is_number() ? fixed3(v.get<double>()) : std::string("-")) << "°"
           << (i == axis_ ? "]" : " ") << " ";
    }
    out_ << " step " << fixed3(kSteps[step_]) << "°" << std::flush;
  }

  void say(const std::string& line) { out_ << "\r\x1b[K" << line << "\n"; }

  bool jog(int sign) {
    const auto r =
        request({{"cmd", "jog"}, {"axis", kJogAxes[axis_]}, {"deg", sign * kSteps[step_]}});
    if (!r) return false;
    const json& slew = (*r)["slews"][0];
    goal_deg_[axis_] = slew.value("to_deg", 0.0);
    moved_[axis_] = true;
    if (slew.value("clamped", false))
      say(std::string(kJogAxes[axis_]) + " at its limit: " + fixed3(goal_deg_[axis_]) + " deg");
    return true;
  }

  /// Waits for every moved axis to reach its destination, so that zero measures it there.
  bool arrived() {
    const auto end = Clock::now() + std::chrono::duration<double>(kArriveTimeoutS);
    while (Clock::now() < end) {
      const auto s = status();
      if (!s) return false;
      bool all = true;
      for (std::size_t i = 0; i < 3; ++i) {
        if (!moved_[i]) continue;
        const json& h = (*s)["head_deg"][kStatusAxes[i]];
        const double motor = (h.is_number() ? h.get<double>() : std::nan("")) +
                             (*s)["calibration_offsets_deg"].value(kStatusAxes[i], 0.0);
        all &= std::abs(motor - goal_deg_[i]) <= kArrivedDeg;
      }
      draw(*s);
      if (all) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(kRefreshMs));
    }
    std::cerr << "\ngazectl: the axes did not reach their angles within "
              << static_cast<int>(kArriveTimeoutS) << " s: nothing stored\n";
    return false;
  }

  int store() {
    if (!arrived()) return 1;
    const auto r = request({{"cmd", "zero"}});
    if (!r) return 1;
    say("stored: " + r->value("message", std::string("calibration saved")) +
        " (holding; gazectl resume to stabilize)");
    return 0;
  }

  int leave() {
    if (state_ == "holding") {
      // The axes back to where they were; gazed stays holding.
      for (std::size_t i = 0; i < 3; ++i)
        if (moved_[i] &&
            !request({{"cmd", "jog"}, {"axis", kJogAxes[i]}, {"to_deg", start_deg_[i]}}))
          return 1;
    } else if (moved_[0] || moved_[1] || moved_[2]) {
      // gazed was stabilizing (or waiting): it re-aims at its target as it would have.
      if (!request({{"cmd", "resume"}})) return 1;
    }
    say("left as it was: nothing stored (state " + state_ + ")");
    return 0;
  }

  const Ask& ask_;
  std::ostream& out_;
  std::string state_;
  std::array<double, 3> start_deg_{};  ///< motor angles at the start
  std::array<double, 3> goal_deg_{};   ///< where each moved axis is slewing
  std::array<bool, 3> moved_{};
  std::size_t axis_ = 0;
  std::size_t step_ = kFirstStep;
};

}  // namespace

int interactive_jog(const Ask& ask, int tty_fd, std::ostream& out) {
  if (!::isatty(tty_fd)) {
    std::cerr << "gazectl: jog --interactive needs a terminal on stdin\n";
    return 1;
  }
  RawTerminal raw(tty_fd);
  if (!raw.ok()) {
    std::cerr << "gazectl: jog --interactive: cannot set the terminal to raw mode\n";
    return 1;
  }
  Session s(ask, out);
  if (!s.start()) return 1;
  return s.run(tty_fd);
}

}  // namespace gazectl
