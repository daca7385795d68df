#include "observe.hpp"

#include <time.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>

namespace gazectl {

using nlohmann::json;

std::int64_t monotonic_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

int observe_file(const Ask& ask, const std::string& path, bool paced, bool as_json,
                 std::ostream& out) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << "gazectl: observe: cannot read " << path << "\n";
    return 2;
  }
  std::map<std::string, std::uint64_t> verdicts;
  std::string line;
  std::size_t number = 0;
  bool shifted = false;
  double shift_us = 0, start_us = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    json req = json::parse(line, nullptr, false);
    if (!req.is_object() || !req.contains("t_us") || !req["t_us"].is_number()) {
      std::cerr << "gazectl: observe: " << path << ":" << number
                << ": not an observation (a JSON object with a numeric t_us)\n";
      return 2;
    }
    req["cmd"] = "observe";
    if (paced) {
      const double t = req["t_us"].get<double>();
      if (!shifted) {
        start_us = static_cast<double>(monotonic_us());
        shift_us = start_us - t;
        shifted = true;
      }
      const double due = t + shift_us;
      const double wait = due - static_cast<double>(monotonic_us());
      if (wait > 0) std::this_thread::sleep_for(std::chrono::microseconds(std::int64_t(wait)));
      req["t_us"] = static_cast<std::int64_t>(due);
    }
    const auto reply = ask(req);
    if (!reply) {
      std::cerr << "gazectl: gazed closed the connection at " << path << ":" << number << "\n";
      return 1;
    }
    if (as_json) out << reply->dump() << "\n";
    ++verdicts[reply->value("verdict", reply->value("error", std::string("?")))];
  }
  std::uint64_t refused = 0;
  for (const auto& [verdict, n] : verdicts) {
    if (!as_json) out << "  " << verdict << "  " << n << "\n";
    if (verdict != "accepted") refused += n;
  }
  return refused == 0 ? 0 : 1;
}

}  // namespace gazectl
