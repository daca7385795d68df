// bench_latency: gazed end to end on ptys, beside a trivial echo program on the same rig
// (issue #5 "What it must show", the performance part; docs/performance.md has the figures).
//
//   bench_latency latency  [--frames 10000] [--rate 100]   VAL frame written -> motor command read
//   bench_latency idle-cpu [--seconds 60] [--rate 20]      CPU of a core at VAL's own rate
//   bench_latency rss      [--duration 3600] [--rate 1000] VmRSS every 10 s
//   bench_latency latency --programs gazed gazed+flood --flood-hz 10000
//                          the same with a second gazed whose control socket is flooded with
//                          `observe` lines (issue 14), both measured in one interleaved run
//
// Each prints a table and writes JSON (--json FILE, else stdout after the table). Exit status:
// 0 the run worked, 1 it did not (a frame without a command, gazed not stabilizing, ...), 3 it
// worked but a target was missed and --require-targets was given.

#include "rig.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <iostream>
#include <numeric>
#include <sstream>
#include <thread>

#ifndef GAZED_BENCH_GAZED
#define GAZED_BENCH_GAZED ""
#endif
#ifndef GAZED_BENCH_ECHO
#define GAZED_BENCH_ECHO ""
#endif

namespace {

using gazed::bench::FrameSource;
using gazed::bench::monotonic_ns;
using gazed::bench::Pacer;
using gazed::bench::Program;
using gazed::bench::Rig;
using gazed::bench::RigOptions;
using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Common {
  std::string gazed = GAZED_BENCH_GAZED;
  std::string echo = GAZED_BENCH_ECHO;
  std::string json_path;
  std::string scenario = "circle";
  int decimals = 4;
  int realtime = 0;
  bool keep = false;
  bool require_targets = false;
  std::vector<std::string> programs{"echo", "gazed"};
  double warmup_timeout_s = 30;
  double flood_hz = 10000;  ///< observations a second to "gazed+flood"'s control socket
};

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

json machine() {
  utsname u{};
  ::uname(&u);
  std::string model;
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return {{"cpus_online", ::sysconf(_SC_NPROCESSORS_ONLN)},
          {"cpu_model", model},
          {"kernel", std::string(u.release)},
          {"load_average_1min", [] {
             double l[1] = {0};
             return ::getloadavg(l, 1) == 1 ? l[0] : -1.0;
           }()}};
}

std::string make_work_dir(const std::string& name) {
  std::string tmpl = "/tmp/bench_latency-" + name + ".XXXXXX";
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

RigOptions rig_options(const Common& c, Program p, std::size_t max_events) {
  RigOptions o;
  o.program = p;
  o.executable = p == Program::gazed ? c.gazed : c.echo;
  if (o.executable.empty() || ::access(o.executable.c_str(), X_OK) != 0)
    throw std::runtime_error(std::string(to_string(p)) + " executable not found: '" + o.executable +
                             "' (--gazed / --echo)");
  o.work_dir = make_work_dir(to_string(p));
  o.sched_fifo_priority = c.realtime;
  o.max_events = max_events;
  return o;
}

Program program_of(const std::string& name) {
  if (name == "gazed" || name == "gazed+flood") return Program::gazed;
  if (name == "echo") return Program::echo;
  throw std::runtime_error("unknown program " + name + " (echo, gazed, gazed+flood)");
}

/// Frames at the rate until the program answers (gazed: its first V, i.e. stabilizing), then
/// `settle` more. Frame poses are those of the scenario at the moment they are sent.
void warm_up(Rig& rig, const FrameSource& frames, Pacer& pacer, std::uint64_t settle,
             double timeout_s) {
  std::uint64_t after = 0;
  while (after < settle) {
    pacer.wait_next();
    rig.send(frames.now());
    if (rig.answering()) ++after;
    if (pacer.now_s() > timeout_s && !rig.answering())
      throw std::runtime_error(std::string(to_string(rig.options().program)) +
                               " gave no command in " + std::to_string(timeout_s) +
                               " s of frames (log: " + rig.log_path() + ")");
    if (!rig.alive())
      throw std::runtime_error(std::string(to_string(rig.options().program)) +
                               " exited (log: " + rig.log_path() + ")");
  }
}

double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size(), std::max<std::size_t>(rank, 1)) - 1];
}

void emit(const Common& c, const json& j) {
  if (c.json_path.empty()) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::ofstream out(c.json_path, std::ios::trunc);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + c.json_path);
  std::cout << "JSON: " << c.json_path << "\n";
}

void cleanup(const Common& c, const Rig& rig) {
  if (!c.keep) std::filesystem::remove_all(rig.options().work_dir);
}

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

// --- latency ---------------------------------------------------------------------------------

struct LatencyArgs {
  std::uint64_t frames = 10000;
  double rate_hz =
      100;  // at 200 Hz on a busy machine the predictive method leaves stabilizing now and then
  std::uint64_t settle = 200;
};

constexpr std::int64_t kAnswerTimeoutNs = 100'000'000;  // well under gazed's VAL watchdog (250 ms)
constexpr std::int64_t kQuietNs = 2'000'000;

void sleep_ns(long ns) {
  timespec ts{0, ns};
  ::nanosleep(&ts, nullptr);
}

/// A tracker gone wild (issue 14): `observe` lines at `hz` on gazed's control socket, each a
/// LAB point stamped now, in batches every millisecond; the replies are read and dropped.
class Flooder {
 public:
  Flooder(const std::string& socket_path, double hz) : hz_(hz) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, socket_path.c_str(), sizeof addr.sun_path - 1);
    if (fd_ < 0 || ::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
      throw std::runtime_error("flood: cannot connect to " + socket_path);
    thread_ = std::thread([this] { run(); });
  }
  ~Flooder() {
    stop_.store(true);
    thread_.join();
    ::close(fd_);
  }
  std::uint64_t sent() const { return sent_.load(); }

 private:
  void run() {
    const std::int64_t start = monotonic_ns();
    char buf[65536];
    std::string out;
    while (!stop_.load()) {
      const std::int64_t now = monotonic_ns();
      const auto due = static_cast<std::uint64_t>(static_cast<double>(now - start) * 1e-9 * hz_);
      out.clear();
      for (std::uint64_t n = sent_.load(); n < due; ++n)
        out += "{\"cmd\":\"observe\",\"lab_mm\":[2140,-170,805],\"t_us\":" +
               std::to_string(now / 1000) + "}\n";
      std::size_t done = 0;
      while (done < out.size() && !stop_.load()) {
        pollfd p{fd_, POLLOUT | POLLIN, 0};
        ::poll(&p, 1, 10);
        if (p.revents & POLLIN) (void)::read(fd_, buf, sizeof buf);
        if (p.revents & POLLOUT) {
          const ssize_t w = ::send(fd_, out.data() + done, out.size() - done, MSG_NOSIGNAL);
          if (w > 0) done += static_cast<std::size_t>(w);
        }
      }
      sent_.store(due);
      pollfd p{fd_, POLLIN, 0};
      while (::poll(&p, 1, 0) > 0 && (p.revents & POLLIN) && ::read(fd_, buf, sizeof buf) > 0) {
      }
      sleep_ns(1'000'000);
    }
  }
  double hz_;
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> sent_{0};
  std::thread thread_;
};

/// A program under test in the latency run: its rig and the stamps of its frames.
struct Subject {
  explicit Subject(RigOptions o, std::string n = "") : rig(std::move(o)), name(std::move(n)) {}
  Rig rig;
  std::string name;  ///< as --programs gave it
  std::unique_ptr<Flooder> flood;
  std::vector<std::int64_t> t0;      // after the write() returned
  std::vector<std::int64_t> before;  // right before the write()
};

/// Sends one frame to `s` and waits, so that each frame is handled before the next even when the
/// machine is busy: for the frame's first command (at most kAnswerTimeout), then for the motor
/// line to be quiet for kQuiet (gazed's third V of a frame goes out after the first K). The
/// frame's window is then its own.
void send_closed_loop(Subject& s, std::string_view frame, std::uint64_t i) {
  s.t0[i] = s.rig.send(frame, &s.before[i]);
  const std::int64_t give_up = s.t0[i] + kAnswerTimeoutNs;
  while (s.rig.last_command_ns() < s.before[i] && monotonic_ns() < give_up) sleep_ns(100'000);
  while (monotonic_ns() - s.rig.last_read_ns() < kQuietNs) sleep_ns(200'000);
}

json result_of(Subject& s, std::uint64_t frames, double rate_hz, double wall_s,
               std::uint64_t late) {
  const std::uint64_t flooded = s.flood ? s.flood->sent() : 0;
  s.flood.reset();  // stopped before the status is read
  const auto status = s.rig.status();
  const bool alive = s.rig.alive();
  const int exit_status = s.rig.stop();
  // Frame i's command: the first command line whose first byte was read after the write() of
  // frame i began and before that of frame i+1 (the line was quiet before each write). On a
  // busy machine the writer can be preempted inside write(), by the very program it woke,
  // long enough for the answer to be read before t0 is taken: such a frame counts 0 µs.
  const auto& starts = s.rig.command_starts();
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate_hz);
  std::vector<double> us;
  us.reserve(frames);
  std::uint64_t unanswered = 0;
  std::uint64_t before_t0 = 0;
  json unanswered_frames = json::array();  // the first few, by index in the measured run
  for (std::uint64_t i = 0; i < frames; ++i) {
    const std::int64_t end = i + 1 < frames ? s.before[i + 1] : s.t0[i] + period_ns;
    const auto it = std::lower_bound(starts.begin(), starts.end(), s.before[i]);
    if (it != starts.end() && *it < end) {
      if (*it < s.t0[i]) ++before_t0;
      us.push_back(static_cast<double>(std::max<std::int64_t>(0, *it - s.t0[i])) * 1e-3);
    } else {
      ++unanswered;
      if (unanswered_frames.size() < 20) unanswered_frames.push_back(i);
    }
  }
  std::sort(us.begin(), us.end());
  const Program p = s.rig.options().program;
  json r{{"program", s.name.empty() ? std::string(to_string(p)) : s.name},
         {"observations_flooded", flooded},
         {"frames", frames},
         {"answered", us.size()},
         {"unanswered", unanswered},
         {"unanswered_frames", unanswered_frames},
         {"answered_before_write_returned", before_t0},
         {"command_lines", starts.size()},
         {"late_wakeups", late},
         {"write_stalls", s.rig.write_stalls()},
         {"wall_s", wall_s},
         {"rate_achieved_hz", static_cast<double>(frames) / wall_s},
         {"p50_us", percentile(us, 0.50)},
         {"p90_us", percentile(us, 0.90)},
         {"p99_us", percentile(us, 0.99)},
         {"max_us", us.empty() ? 0.0 : us.back()},
         {"mean_us",
          us.empty() ? 0.0
                     : std::accumulate(us.begin(), us.end(), 0.0) / static_cast<double>(us.size())},
         {"alive_at_end", alive},
         {"exit_status", exit_status}};
  if (status) {
    r["state"] = (*status).value("state", "");
    if (status->contains("latency_us")) {
      json self = (*status)["latency_us"];
      self.erase("histogram");
      r["self_reported_sample_to_write_us"] = self;
    }
    // docs/performance.md: the host's own time and the wait for the motor window, apart.
    if (status->contains("compute_us")) r["self_reported_compute_us"] = (*status)["compute_us"];
    if (status->contains("motor_wait_us"))
      r["self_reported_motor_wait_us"] = (*status)["motor_wait_us"];
    if (status->contains("counters")) r["gazed_counters"] = (*status)["counters"];
    if (status->contains("tracker")) r["gazed_tracker"] = (*status)["tracker"];
  }
  return r;
}

/// Every program gets the same frames at the same moments: each slot sends to each program in
/// turn (the order alternating), so that a busy machine's load falls on them alike.
std::vector<json> latency_interleaved(const Common& c, const LatencyArgs& a) {
  std::vector<std::unique_ptr<Subject>> subjects;
  for (const auto& name : c.programs)
    subjects.push_back(
        std::make_unique<Subject>(rig_options(c, program_of(name), a.frames * 8 + 64), name));
  const FrameSource frames(c.scenario, a.rate_hz, c.decimals);
  for (auto& s : subjects) {
    s->rig.start();
    Pacer pacer(a.rate_hz);
    warm_up(s->rig, frames, pacer, a.settle, c.warmup_timeout_s);
    s->t0.resize(a.frames);
    s->before.resize(a.frames);
  }
  // The programs warmed up one after the other, so an earlier one sat idle during the later
  // ones' warm-up (gazed's watchdog would have stopped its motors): all get `settle` frames
  // more, together, before anything is measured.
  Pacer pacer(a.rate_hz);
  for (std::uint64_t i = 0; i < a.settle; ++i) {
    pacer.wait_next();
    const std::string f = frames.now();
    for (auto& s : subjects) s->rig.send(f);
  }
  for (auto& s : subjects)
    if (s->name == "gazed+flood")
      s->flood = std::make_unique<Flooder>(s->rig.options().work_dir + "/gazed.sock", c.flood_hz);
  for (auto& s : subjects) s->rig.set_recording(true);
  const std::int64_t began = monotonic_ns();
  for (std::uint64_t i = 0; i < a.frames; ++i) {
    pacer.wait_next();
    const std::string f = frames.now();
    for (std::size_t j = 0; j < subjects.size(); ++j) {
      auto& s = subjects[(i + j) % subjects.size()];
      send_closed_loop(*s, f, i);
    }
  }
  pacer.wait_next();  // one more period for the last frame's answer
  const double wall_s = static_cast<double>(monotonic_ns() - began) * 1e-9;
  std::vector<json> results;
  for (auto& s : subjects) {
    s->rig.set_recording(false);
    results.push_back(result_of(*s, a.frames, a.rate_hz, wall_s, pacer.late()));
    cleanup(c, s->rig);
  }
  return results;
}

int run_latency(const Common& c, const LatencyArgs& a, const std::string& cmd) {
  json out{{"benchmark", "latency"},
           {"command", cmd},
           {"date", utc_now()},
           {"machine", machine()},
           {"frames", a.frames},
           {"rate_hz", a.rate_hz},
           {"settle_frames", a.settle},
           {"sched_fifo_priority", c.realtime},
           {"definition",
            "t0: CLOCK_MONOTONIC after write() of a VAL frame (whole frame, one write) to the VAL "
            "pty master returned; t1: CLOCK_MONOTONIC after the read() of the motor pty master "
            "that returned the first byte of the first command line (gazed: V, echo: the C line) "
            "after the write began and before the next frame's; each slot sends the same frame to "
            "each program in turn "
            "(order alternating), each waiting for its first command and 2 ms of quiet on the "
            "motor line"}};
  bool ok = true;
  std::printf("latency: %llu frames at %.0f Hz after a warm-up (start-up slew, then %llu frames)\n",
              static_cast<unsigned long long>(a.frames), a.rate_hz,
              static_cast<unsigned long long>(a.settle));
  std::printf("%-6s %9s %9s %9s %9s %9s %10s\n", "", "p50 us", "p90 us", "p99 us", "max us",
              "mean us", "unanswered");
  const std::vector<json> results = latency_interleaved(c, a);
  for (const json& r : results) {
    const std::string name = r["program"];
    const Program p = program_of(name);
    std::printf("%-6s %9.1f %9.1f %9.1f %9.1f %9.1f %10llu\n", name.c_str(),
                r["p50_us"].get<double>(), r["p90_us"].get<double>(), r["p99_us"].get<double>(),
                r["max_us"].get<double>(), r["mean_us"].get<double>(),
                static_cast<unsigned long long>(r["unanswered"].get<std::uint64_t>()));
    if (r["unanswered"].get<std::uint64_t>() != 0) ok = false;
    if (p == Program::gazed && r.value("state", "") != "stabilizing") ok = false;
    out[name] = r;
  }
  bool targets = true;
  if (out.contains("gazed") && out.contains("gazed+flood")) {
    // Issue 14: the flood must not delay the VAL path: p99 within 1.2x of gazed without it.
    const double ratio =
        out["gazed+flood"]["p99_us"].get<double>() / out["gazed"]["p99_us"].get<double>();
    out["ratio_p99_flood_over_gazed"] = ratio;
    std::printf("p99 gazed+flood/gazed %.2f (target <= 1.2): %s\n", ratio,
                ratio <= 1.2 ? "pass" : "FAIL");
    targets = ratio <= 1.2;
    out["targets"] = {{"p99_flood_within_1.2x", targets}, {"pass", targets}};
  } else if (out.contains("gazed")) {
    const double g99 = out["gazed"]["p99_us"];
    json t{{"p99_le_200_us", g99 <= 200.0}};
    targets = g99 <= 200.0;
    if (out.contains("echo")) {
      const double e99 = out["echo"]["p99_us"];
      const double ratio = e99 > 0 ? g99 / e99 : kInf;
      out["ratio_p99_gazed_over_echo"] = ratio;
      out["ratio_p50_gazed_over_echo"] =
          out["echo"]["p50_us"].get<double>() > 0
              ? out["gazed"]["p50_us"].get<double>() / out["echo"]["p50_us"].get<double>()
              : kInf;
      t["p99_within_2x_echo"] = ratio <= 2.0;
      targets = targets && ratio <= 2.0;
      std::printf("p99 gazed/echo %.2f (target <= 2): %s;", ratio, ratio <= 2.0 ? "pass" : "FAIL");
    }
    std::printf(" p99 gazed %.1f us (target <= 200): %s\n", g99, g99 <= 200.0 ? "pass" : "FAIL");
    t["pass"] = targets;
    out["targets"] = t;
  }
  out["run_ok"] = ok;
  emit(c, out);
  if (!ok) return 1;
  return c.require_targets && !targets ? 3 : 0;
}

// --- idle-cpu --------------------------------------------------------------------------------

struct CpuArgs {
  double seconds = 60;
  double rate_hz = 20;
  std::uint64_t settle = 40;
};

int run_cpu(const Common& c, const CpuArgs& a, const std::string& cmd) {
  json out{{"benchmark", "idle_cpu"},
           {"command", cmd},
           {"date", utc_now()},
           {"machine", machine()},
           {"rate_hz", a.rate_hz},
           {"seconds", a.seconds},
           {"definition",
            "(utime + stime) of /proc/PID/stat over the wall time, after the warm-up, as % of one "
            "core"}};
  bool ok = true;
  std::printf("idle CPU: %.0f s at %.0f Hz VAL input\n%-6s %10s %10s %12s\n", a.seconds, a.rate_hz,
              "", "cpu %", "cpu s", "cmds/frame");
  for (const auto& name : c.programs) {
    const Program p = program_of(name);
    Rig rig(rig_options(c, p, 0));
    rig.start();
    const FrameSource frames(c.scenario, a.rate_hz, c.decimals);
    Pacer pacer(a.rate_hz);
    warm_up(rig, frames, pacer, a.settle, c.warmup_timeout_s);
    const auto cpu0 = gazed::bench::process_cpu_s(rig.pid());
    const std::int64_t w0 = monotonic_ns();
    const std::uint64_t lines0 = rig.command_lines();
    const auto n = static_cast<std::uint64_t>(a.seconds * a.rate_hz);
    for (std::uint64_t i = 0; i < n; ++i) {
      pacer.wait_next();
      rig.send(frames.now());
    }
    pacer.wait_next();
    const auto cpu1 = gazed::bench::process_cpu_s(rig.pid());
    const double wall = static_cast<double>(monotonic_ns() - w0) * 1e-9;
    const double per_frame =
        static_cast<double>(rig.command_lines() - lines0) / static_cast<double>(n);
    const auto status = rig.status();
    rig.stop();
    if (!cpu0 || !cpu1) throw std::runtime_error("cannot read /proc/PID/stat of " + name);
    const double pct = 100.0 * (*cpu1 - *cpu0) / wall;
    std::printf("%-6s %10.3f %10.2f %12.2f\n", name.c_str(), pct, *cpu1 - *cpu0, per_frame);
    json r{{"cpu_percent_of_one_core", pct},
           {"cpu_s", *cpu1 - *cpu0},
           {"wall_s", wall},
           {"frames", n},
           {"command_lines_per_frame", per_frame},
           {"late_wakeups", pacer.late()}};
    if (status) r["state"] = (*status).value("state", "");
    if (p == Program::gazed && r.value("state", "") != "stabilizing") ok = false;
    if (per_frame < 0.99) ok = false;
    out[name] = r;
    cleanup(c, rig);
  }
  if (out.contains("gazed")) {
    const bool pass = out["gazed"]["cpu_percent_of_one_core"].get<double>() <= 1.0;
    out["targets"] = {{"gazed_le_1_percent", pass}, {"pass", pass}};
    std::printf("gazed idle CPU <= 1%% of a core: %s\n", pass ? "pass" : "FAIL");
  }
  out["run_ok"] = ok;
  emit(c, out);
  if (!ok) return 1;
  return c.require_targets && out.contains("targets") && !out["targets"]["pass"].get<bool>() ? 3
                                                                                             : 0;
}

// --- rss -------------------------------------------------------------------------------------

struct RssArgs {
  double duration_s = 3600;
  double rate_hz = 1000;
  double sample_every_s = 10;
  std::uint64_t settle = 1000;
};

int run_rss(const Common& c, const RssArgs& a, const std::string& cmd) {
  Rig rig(rig_options(c, Program::gazed, 0));
  rig.start();
  const FrameSource frames(c.scenario, a.rate_hz, c.decimals);
  Pacer pacer(a.rate_hz);
  warm_up(rig, frames, pacer, a.settle, c.warmup_timeout_s);
  const std::int64_t w0 = monotonic_ns();
  const auto cpu0 = gazed::bench::process_cpu_s(rig.pid());
  const std::uint64_t lines0 = rig.command_lines();
  const std::uint64_t late0 = pacer.late();
  json samples = json::array();
  std::vector<std::pair<double, double>> pts;
  double next_sample = 0;
  // Until the wall time is up (slots a busy machine made the pacer skip are not made up).
  std::uint64_t n = 0;
  for (double t = 0; t < a.duration_s;) {
    pacer.wait_next();
    rig.send(frames.now());
    const std::uint64_t i = n++;
    t = static_cast<double>(monotonic_ns() - w0) * 1e-9;
    if (t >= next_sample) {
      next_sample += a.sample_every_s;
      const auto rss = gazed::bench::process_rss_kb(rig.pid());
      if (!rss) throw std::runtime_error("gazed exited (log: " + rig.log_path() + ")");
      pts.emplace_back(t, static_cast<double>(*rss));
      samples.push_back({std::round(t * 1000) / 1000, *rss});
      std::fprintf(stderr, "t %7.1f s  VmRSS %ld kB  commands/frame %.2f\n", t, *rss,
                   static_cast<double>(rig.command_lines() - lines0) / static_cast<double>(i + 1));
    }
  }
  const double wall = static_cast<double>(monotonic_ns() - w0) * 1e-9;
  const auto cpu1 = gazed::bench::process_cpu_s(rig.pid());
  const double per_frame =
      static_cast<double>(rig.command_lines() - lines0) / static_cast<double>(n);
  const auto status = rig.status();
  rig.stop();

  const double minute = std::min(60.0, wall / 4);
  auto mean_in = [&](double lo, double hi) {
    double s = 0;
    int m = 0;
    for (const auto& [t, v] : pts)
      if (t >= lo && t <= hi) s += v, ++m;
    return m ? s / m : std::numeric_limits<double>::quiet_NaN();
  };
  const double first = mean_in(0, minute);
  const double last = mean_in(wall - minute, wall + 1);
  // Least-squares slope of RSS over time, kB per hour.
  double mt = 0, mv = 0;
  for (const auto& [t, v] : pts) mt += t, mv += v;
  mt /= static_cast<double>(pts.size());
  mv /= static_cast<double>(pts.size());
  double stt = 0, stv = 0;
  for (const auto& [t, v] : pts) stt += (t - mt) * (t - mt), stv += (t - mt) * (v - mv);
  const double slope = stt > 0 ? stv / stt * 3600.0 : 0;
  double peak = 0;
  for (const auto& p : pts) peak = std::max(peak, p.second);
  // Flat: the last minute within 1 % (at least 100 kB) of the first.
  const double allowed = std::max(100.0, 0.01 * first);
  const bool flat = last - first <= allowed;
  std::printf(
      "RSS: gazed at %.0f Hz for %.0f s: first %.0f s mean %.0f kB, last %.0f s mean %.0f kB, peak "
      "%.0f kB, "
      "slope %.1f kB/h; flat (growth <= %.0f kB): %s; commands/frame %.2f\n",
      a.rate_hz, wall, minute, first, minute, last, peak, slope, allowed, flat ? "pass" : "FAIL",
      per_frame);
  json out{{"benchmark", "rss"},
           {"command", cmd},
           {"date", utc_now()},
           {"machine", machine()},
           {"rate_hz", a.rate_hz},
           {"duration_s", wall},
           {"window_s", minute},
           {"first_window_mean_kb", first},
           {"last_window_mean_kb", last},
           {"peak_kb", peak},
           {"slope_kb_per_hour", slope},
           {"cpu_percent_of_one_core", cpu0 && cpu1 ? 100.0 * (*cpu1 - *cpu0) / wall : -1.0},
           {"command_lines_per_frame", per_frame},
           {"frames", n},
           {"late_wakeups", pacer.late() - late0},
           {"write_stalls", rig.write_stalls()},
           {"samples_t_s_rss_kb", samples},
           {"targets", {{"flat", flat}, {"allowed_growth_kb", allowed}, {"pass", flat}}}};
  if (status) out["state"] = (*status).value("state", "");
  const bool ok = out.value("state", "") == "stabilizing" && per_frame >= 0.99;
  out["run_ok"] = ok;
  emit(c, out);
  cleanup(c, rig);
  if (!ok) return 1;
  return c.require_targets && !flat ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "bench_latency: gazed end to end on ptys beside an echo baseline (docs/performance.md)"};
  cli.require_subcommand(1);
  Common c;
  LatencyArgs la;
  CpuArgs ca;
  RssArgs ra;
  auto common = [&](CLI::App* s) {
    s->add_option("--gazed", c.gazed, "the gazed binary")->capture_default_str();
    s->add_option("--echo", c.echo, "the echo baseline (gazed_echo_line)")->capture_default_str();
    s->add_option("--json", c.json_path, "write the JSON here (default: stdout)");
    s->add_option("--scenario", c.scenario, "the arm's motion (sim scenarios)")
        ->capture_default_str();
    s->add_option("--decimals", c.decimals, "fraction digits of the frames (VAL: 1)")
        ->capture_default_str()
        ->check(CLI::Range(0, 6));
    s->add_option("--realtime", c.realtime,
                  "run the program and the rig SCHED_FIFO at this priority (0: normal)");
    s->add_flag("--keep", c.keep, "keep the work directory (config, logs)");
    s->add_flag("--require-targets", c.require_targets, "exit 3 when a target is missed");
    s->add_option("--warmup-timeout", c.warmup_timeout_s,
                  "seconds of frames to wait for the first command")
        ->capture_default_str();
  };
  auto* lat =
      cli.add_subcommand("latency", "VAL frame written -> first byte of the motor command read");
  common(lat);
  lat->add_option("--frames", la.frames, "frames measured")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  lat->add_option("--rate", la.rate_hz, "frames per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 2000.0));
  lat->add_option("--settle", la.settle, "frames after the first command before measuring")
      ->capture_default_str();
  lat->add_option("--programs", c.programs, "which, in order (echo gazed gazed+flood)")
      ->capture_default_str();
  lat->add_option("--flood-hz", c.flood_hz, "gazed+flood: observe lines a second on its socket")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e6));
  auto* cpu = cli.add_subcommand("idle-cpu", "CPU share of one core at a low VAL rate");
  common(cpu);
  cpu->add_option("--seconds", ca.seconds, "measured time")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cpu->add_option("--rate", ca.rate_hz, "frames per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 2000.0));
  cpu->add_option("--programs", c.programs, "which, in order (echo gazed)")->capture_default_str();
  auto* rss = cli.add_subcommand("rss", "gazed's VmRSS over a long run at a high VAL rate");
  common(rss);
  rss->add_option("--duration", ra.duration_s, "measured time, s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  rss->add_option("--rate", ra.rate_hz, "frames per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 2000.0));
  rss->add_option("--sample-every", ra.sample_every_s, "s between samples")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(cli, argc, argv);

  const std::string cmd = command_line(argc, argv);
  if (c.realtime > 0) {
    // The rig's own threads too (they inherit it): its wake-ups are half of every figure.
    sched_param sp{};
    sp.sched_priority = c.realtime;
    if (::sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
      std::fprintf(stderr, "bench_latency: --realtime %d: SCHED_FIFO refused (%s)\n", c.realtime,
                   std::strerror(errno));
      return 1;
    }
  }
  try {
    if (*lat) return run_latency(c, la, cmd);
    if (*cpu) return run_cpu(c, ca, cmd);
    return run_rss(c, ra, cmd);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_latency: %s\n", e.what());
    return 1;
  }
}
