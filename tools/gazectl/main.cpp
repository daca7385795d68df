// gazectl: talks to a running gazed over its control socket (one JSON object per line).
// Human-readable by default, --json for the raw replies. See docs/daemon.md "Control socket".

#include "gazed/common/cli.hpp"
#include "interactive.hpp"
#include "observe.hpp"

#include <nlohmann/json.hpp>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

std::string default_socket() {
  if (const char* env = std::getenv("GAZED_SOCKET")) return env;
  return "/run/gazed/gazed.sock";
}

/// A blocking line-oriented client: this is a person's tool, not the control path.
class Client {
 public:
  explicit Client(const std::string& path) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (path.size() >= sizeof(addr.sun_path))
      throw std::runtime_error("socket path too long: " + path);
    std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0)
      throw std::runtime_error("cannot connect to gazed at " + path + ": " + std::strerror(errno) +
                               " (is gazed running? --socket or $GAZED_SOCKET names the socket)");
  }
  ~Client() {
    if (fd_ >= 0) ::close(fd_);
  }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  void send(const json& request) {
    const std::string line = request.dump() + "\n";
    std::size_t done = 0;
    while (done < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error(std::string("write: ") + std::strerror(errno));
      done += static_cast<std::size_t>(n);
    }
  }

  /// The next reply line, or nullopt at end of stream.
  std::optional<json> receive() {
    for (;;) {
      if (auto nl = buffer_.find('\n'); nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        json reply = json::parse(line, nullptr, false);
        if (reply.is_discarded())
          throw std::runtime_error("gazed sent a line that is not JSON: " + line);
        return reply;
      }
      char chunk[4096];
      const ssize_t n = ::read(fd_, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw std::runtime_error(std::string("read: ") + std::strerror(errno));
      if (n == 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

 private:
  int fd_ = -1;
  std::string buffer_;
};

std::string fixed(const json& v, int digits) {
  if (!v.is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v.get<double>());
  return buf;
}

std::string triple(const json& v, int digits, const char* unit) {
  if (!v.is_array() || v.size() != 3) return "-";
  return fixed(v[0], digits) + " " + fixed(v[1], digits) + " " + fixed(v[2], digits) + " " + unit;
}

std::string axes(const json& v, int digits, const char* unit) {
  if (!v.is_object()) return "-";
  return "tilt " + fixed(v.value("tilt", json()), digits) + unit + "  left " +
         fixed(v.value("pan_left", json()), digits) + unit + "  right " +
         fixed(v.value("pan_right", json()), digits) + unit;
}

std::string counters_line(const json& c) {
  if (!c.is_object()) return "-";
  std::ostringstream out;
  out << c.value("frames", 0) << " frames";
  if (auto r = c.find("rejects"); r != c.end() && r->is_object()) {
    std::ostringstream why;
    long total = 0;
    for (const auto& [name, n] : r->items())
      if (n.is_number_integer() && n.get<long>() > 0) {
        total += n.get<long>();
        why << (why.tellp() > 0 ? ", " : "") << name << " " << n.get<long>();
      }
    out << ", " << total << " rejected";
    if (total > 0) out << " (" << why.str() << ")";
  }
  // Non-zero counters only: a healthy line prints a short row (--json shows them all).
  for (const auto& [name, n] : c.items()) {
    if (name == "frames" || name == "rejects" || !n.is_primitive()) continue;
    if (name == "up") {  // a motor line: said only when it is lost
      if (n.is_boolean() && !n.get<bool>()) out << ", line down";
      continue;
    }
    if (n.is_number() && n.get<double>() == 0) continue;
    out << ", " << name << " " << (n.is_string() ? n.get<std::string>() : n.dump());
  }
  return out.str();
}

/// One line of `gazectl watch` (docs/daemon.md "gazectl"): the phase, the stabilizer's error
/// per axis (the aim minus the model's angle where the commands take effect) and the commanded
/// velocities.
void print_watch_line(const json& s) {
  std::cout << s.value("state", "?") << " (" << s.value("mode", "?") << ")  error "
            << axes(s.value("aim_error_deg", json()), 4, "°") << "  commanded "
            << axes(s.value("commanded_dps", json()), 3, "°/s") << "\n";
}

/// Issue 16: per axis the identified dead time and lag with one sigma, and the head's lag
/// behind the aim (docs/daemon.md "gazectl status").
template <class Row>
void print_timing(const json& t, const Row& row) {
  if (!t.is_object()) return;
  for (const char* axis : {"tilt", "pan_left", "pan_right"}) {
    const json& a = t.value(axis, json());
    if (!a.is_object()) continue;
    const std::string name = std::string("timing ") + (axis[0] == 't'   ? "T"
                                                       : axis[4] == 'l' ? "L"
                                                                        : "R");
    row(name.c_str(), "dead " + fixed(a.value("dead_time_ms", json()), 1) + " ± " +
                          fixed(a.value("sigma_dead_time_ms", json()), 1) + " ms, lag " +
                          fixed(a.value("lag_ms", json()), 1) + " ± " +
                          fixed(a.value("sigma_lag_ms", json()), 1) + " ms" +
                          (a.value("confident", false) ? "" : " (not confident)") + ", " +
                          t.value("mode", std::string("?")) + "; behind aim " +
                          fixed(a.value("lag_behind_aim_ms", json()), 1) + " ms");
  }
}

void print_status(const json& s) {
  auto row = [](const char* name, const std::string& value) {
    std::cout << "  " << name << std::string(13 - std::strlen(name), ' ') << value << "\n";
  };
  row("state",
      s.value("state", "?") + " (" + s.value("mode", "?") + ")" +
          (s.contains("state_reason") ? " - " + s["state_reason"].get<std::string>() : ""));
  // The phase as the service manager has it (STATUS=, `systemctl status`).
  if (const auto& sv = s.value("service", json()); sv.is_object()) {
    const std::string name = sv.value("instance", std::string());
    row("service", (name.empty() ? std::string() : "instance " + name + ", ") +
                       (sv.value("ready", false) ? "ready" : "not ready") + ": " +
                       sv.value("status", std::string("-")));
  }
  row("target", triple(s.value("target_lab_mm", json()), 1, "mm (LAB)"));
  if (const auto& ls = s.value("last_sample", json()); ls.is_object())
    row("last sample",
        triple(json::array({ls["loc"][0], ls["loc"][1], ls["loc"][2]}), 1, "mm") + "  O,A,T " +
            triple(json::array({ls["loc"][3], ls["loc"][4], ls["loc"][5]}), 2, "deg") + "  (" +
            fixed(ls.value("age_ms", json()), 0) + " ms ago)");
  else
    row("last sample", "none yet");
  row("head", axes(s.value("head_deg", json()), 3, "°"));
  row("commanded", axes(s.value("commanded_dps", json()), 3, "°/s"));
  print_timing(s.value("timing", json()), row);
  if (const auto& c = s.value("counters", json()); c.is_object())
    for (const auto& [line, counters] : c.items())
      row(("line " + line).c_str(), counters_line(counters));
  row("motor faults", std::to_string(s.value("motor_faults", 0)));
  if (const auto& cfg = s.value("config", json()); cfg.is_object())
    row("config", "generation " + std::to_string(cfg.value("generation", 0)) + ", " +
                      cfg.value("path", std::string("?")) + ", last reload " +
                      cfg.value("last_reload", std::string("-")));
  // docs/daemon.md "Latency": the host's own time, the wait for the motor window, and the two
  // with the write, apart.
  auto latency = [&](const char* name, const char* key, const char* what) {
    if (const auto& l = s.value(key, json()); l.is_object())
      row(name, std::string(what) + " p50 " + fixed(l.value("p50", json()), 0) + " µs, p99 " +
                    fixed(l.value("p99", json()), 0) + " µs, max " +
                    fixed(l.value("max", json()), 0) + " µs over " +
                    std::to_string(l.value("count", 0)));
  };
  latency("compute", "compute_us", "VAL read to commands handed out");
  latency("motor wait", "motor_wait_us", "sample to commands let out by the window");
  latency("latency", "latency_us", "sample to commands written");
  if (s.contains("last_error") && !s["last_error"].is_null())
    row("last error", s["last_error"].get<std::string>());
  if (const auto& t = s.value("tracker", json()); t.is_object()) {
    std::string counts;
    if (const auto it = t.find("observations"); it != t.end() && it->is_object())
      for (auto c = it->begin(); c != it->end(); ++c)
        if (c->is_number() && c->get<std::uint64_t>() > 0)
          counts += " " + c.key() + " " + c->dump();
    row("tracker", std::string(t.value("target_stale", false) ? "target_stale"
                               : t.value("tracking", false)   ? "tracking"
                                                              : "not tracking") +
                       ";" + counts);
  }
}

void print_reply(const json& reply, bool as_json) {
  if (as_json) {
    std::cout << reply.dump() << "\n";
    return;
  }
  if (!reply.value("ok", false)) {
    std::cerr << "gazectl: gazed refused: "
              << reply.value("error", std::string("(no reason given)")) << "\n";
    return;
  }
  if (reply.contains("state")) return print_status(reply);
  if (reply.contains("angles_deg")) {
    const auto& a = reply["angles_deg"];
    std::cout << "  angles       " << (a.is_object() ? axes(a, 3, "°") : "none: no aim exists")
              << "\n";
    if (const auto& in = reply.value("in_range", json()); in.is_object() && a.is_object()) {
      auto yes = [&](const char* k) { return in.value(k, false) ? "yes" : "no"; };
      std::cout << "  in range     tilt " << yes("tilt") << "  left " << yes("pan_left")
                << "  right " << yes("pan_right") << "\n";
    }
    std::cout << "  reachable    " << (reply.value("reachable", false) ? "yes" : "no") << "\n";
    if (reply.contains("reason"))
      std::cout << "  reason       " << reply["reason"].get<std::string>() << "\n";
    if (reply.value("dry_run", false)) std::cout << "  (dry run: nothing moved)\n";
    return;
  }
  if (reply.contains("verdict")) {
    std::cout << reply["verdict"].get<std::string>();
    if (const auto& p = reply.value("point_lab_mm", json()); p.is_array())
      std::cout << "  point " << fixed(p[0], 1) << " " << fixed(p[1], 1) << " " << fixed(p[2], 1)
                << " mm";
    if (reply.contains("gap_mm")) std::cout << "  gap " << fixed(reply["gap_mm"], 2) << " mm";
    std::cout << "\n";
    return;
  }
  std::cout << reply.value("message", std::string("ok")) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gazectl: control a running gazed over its control socket"};
  app.require_subcommand(1);
  std::string socket_path = default_socket();
  bool as_json = false;
  std::string instance;
  auto* socket_opt =
      app.add_option("--socket", socket_path,
                     "control socket of gazed (default $GAZED_SOCKET or /run/gazed/gazed.sock)");
  // gazed@NAME.service listens on its RuntimeDirectory's socket (gazed(8) INSTANCES).
  app.add_option("--instance", instance,
                 "talk to gazed@NAME: its socket /run/gazed/NAME/gazed.sock")
      ->excludes(socket_opt);
  app.add_flag("--json", as_json, "print gazed's JSON replies as they are");

  auto* status =
      app.add_subcommand("status", "show state, mode, target, last sample, angles, counters");
  double watch_hz = 2;
  auto* watch = app.add_subcommand("watch", "stream the status until interrupted");
  watch->add_option("--rate", watch_hz, "updates per second")->check(gazed::cli::number(0.1, 50.0));
  std::vector<double> target;
  std::vector<double> target_velocity;
  bool dry_run = false;
  auto* tgt = app.add_subcommand("target", "set the LAB target (mm); refused if unreachable");
  tgt->add_option("xyz", target, "X Y Z in LAB, mm")
      ->expected(3)
      ->required()
      ->check(gazed::cli::number());
  tgt->add_option("--velocity", target_velocity, "target velocity VX VY VZ, mm/s")
      ->expected(3)
      ->check(gazed::cli::number());
  tgt->add_flag("--dry-run", dry_run,
                "show the angles and whether they are reachable, move nothing");
  std::string mode_name;
  auto* mode = app.add_subcommand("mode", "switch the stabilization method (bumpless)");
  mode->add_option("name", mode_name, "predictive | differencing | jacobian")
      ->required()
      ->check(gazed::cli::one_of({"predictive", "differencing", "jacobian"}));
  auto* hold = app.add_subcommand("hold", "stop the motors and hold the head");
  auto* resume = app.add_subcommand("resume", "re-aim at the target and stabilize again");
  auto* reload = app.add_subcommand("reload", "re-read the config file (as SIGHUP)");
  std::string jog_axis;
  double jog_deg = 0;
  bool jog_interactive = false;
  auto* jog = app.add_subcommand("jog", "move one axis by DEG degrees (calibration, TR394 6.2)");
  auto* jog_axis_opt = jog->add_option("axis", jog_axis, "tilt | left | right")
                           ->check(gazed::cli::one_of({"tilt", "left", "right"}));
  auto* jog_deg_opt =
      jog->add_option("deg", jog_deg, "relative move, degrees")->check(gazed::cli::number());
  jog->add_flag("--interactive,-i", jog_interactive,
                "move the axes with keys, Enter stores the calibration, Esc puts everything back")
      ->excludes(jog_axis_opt)
      ->excludes(jog_deg_opt);
  auto* parallel = app.add_subcommand(
      "parallel", "slew both pans parallel and the tilt level, for the two-dots check (TR394 6.2)");
  auto* zero =
      app.add_subcommand("zero", "make the present angles the straight-ahead, parallel reference");

  std::vector<double> obs_lab, obs_left, obs_right;
  std::optional<std::int64_t> obs_t_us;
  std::string obs_file;
  bool obs_paced = false;
  auto* observe = app.add_subcommand(
      "observe", "send the target stream one observation (LAB point or pixels) or a file of them");
  auto* obs_lab_opt = observe->add_option("--lab", obs_lab, "the target at X Y Z in LAB, mm")
                          ->expected(3)
                          ->check(gazed::cli::number());
  auto* obs_left_opt = observe->add_option("--left", obs_left, "its pixel U V in the left camera")
                           ->expected(2)
                           ->check(gazed::cli::number());
  auto* obs_right_opt =
      observe->add_option("--right", obs_right, "its pixel U V in the right camera")
          ->expected(2)
          ->check(gazed::cli::number());
  observe->add_option("--t-us", obs_t_us,
                      "when the image was taken, CLOCK_MONOTONIC microseconds (default: now)");
  auto* obs_file_opt =
      observe->add_option("--file", obs_file, "a file of observations, one JSON object a line")
          ->excludes(obs_lab_opt)
          ->excludes(obs_left_opt)
          ->excludes(obs_right_opt);
  observe->add_flag("--paced", obs_paced,
                    "with --file: move the first t_us to now and send each line at its time");
  obs_lab_opt->excludes(obs_left_opt)->excludes(obs_right_opt);
  obs_left_opt->needs(obs_right_opt);
  obs_right_opt->needs(obs_left_opt);

  if (const int rc = gazed::cli::parse(app, argc, argv); rc >= 0) return rc;
  if (*observe && !*obs_file_opt && !*obs_lab_opt && !*obs_left_opt)
    return gazed::cli::usage_error(gazed::cli::program_name(argv[0]),
                                   "observe: give --lab, --left and --right, or --file");
  if (*jog && !jog_interactive && (!*jog_axis_opt || !*jog_deg_opt))
    return gazed::cli::usage_error(gazed::cli::program_name(argv[0]),
                                   std::string("jog: ") +
                                       (*jog_axis_opt ? "deg is" : "axis and deg are") +
                                       " required (or --interactive)");
  if (!instance.empty()) socket_path = "/run/gazed/" + instance + "/gazed.sock";

  json request;
  if (*status) request = {{"cmd", "status"}};
  if (*watch) request = {{"cmd", "watch"}, {"rate_hz", watch_hz}};
  if (*tgt) {
    request = {{"cmd", "target"}, {"target_lab_mm", target}, {"dry_run", dry_run}};
    if (!target_velocity.empty()) request["velocity_lab_mm_s"] = target_velocity;
  }
  if (*mode) request = {{"cmd", "mode"}, {"mode", mode_name}};
  if (*hold) request = {{"cmd", "hold"}};
  if (*resume) request = {{"cmd", "resume"}};
  if (*reload) request = {{"cmd", "reload"}};
  if (*jog) request = {{"cmd", "jog"}, {"axis", jog_axis}, {"deg", jog_deg}};
  if (*parallel) request = {{"cmd", "parallel"}};
  if (*zero) request = {{"cmd", "zero"}};
  if (*observe && !*obs_file_opt) {
    request = {{"cmd", "observe"}, {"t_us", obs_t_us ? *obs_t_us : gazectl::monotonic_us()}};
    if (*obs_lab_opt) request["lab_mm"] = obs_lab;
    if (*obs_left_opt) {
      request["pixel_left"] = obs_left;
      request["pixel_right"] = obs_right;
    }
  }

  try {
    Client client(socket_path);
    if (*jog && jog_interactive)
      return gazectl::interactive_jog(
          [&](const json& req) {
            client.send(req);
            return client.receive();
          },
          STDIN_FILENO, std::cout);
    if (*observe && *obs_file_opt)
      return gazectl::observe_file(
          [&](const json& req) {
            client.send(req);
            return client.receive();
          },
          obs_file, obs_paced, as_json, std::cout);
    client.send(request);
    if (*watch) {
      // One readable line per update; --json: the replies as they are.
      while (auto reply = client.receive()) {
        if (as_json || !reply->contains("state"))
          print_reply(*reply, as_json);
        else
          print_watch_line(*reply);
        std::cout.flush();
      }
      return 0;
    }
    const auto reply = client.receive();
    if (!reply) {
      std::cerr << "gazectl: gazed closed the connection without replying\n";
      return 1;
    }
    print_reply(*reply, as_json);
    return reply->value("ok", false) ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "gazectl: " << e.what() << "\n";
    return 1;
  }
}
