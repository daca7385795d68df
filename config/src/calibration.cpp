// The calibration file (calibration.hpp): read with yaml_read.hpp's readers, written with
// yaml-cpp's emitter through a temporary file, fsync and rename.

#include "gazed/config/calibration.hpp"

#include "yaml_read.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string_view>

namespace gazed::config {
namespace {

using detail::Place;
using detail::Reporter;

constexpr std::array<const char*, 3> kAxes{"tilt", "pan_left", "pan_right"};
constexpr const char* kSection = "offsets_deg";

void read_offsets(const Place& p, std::array<double, 3>& out, Reporter& r) {
  if (!p.value.IsMap()) {
    r.error(p.mark(), kSection,
            "expected a mapping {tilt, pan_left, pan_right}, got " + detail::describe(p.value));
    return;
  }
  const std::vector<std::string> names(kAxes.begin(), kAxes.end());
  const detail::Bounds<double> bounds{-kMaxCalibrationOffsetDeg, kMaxCalibrationOffsetDeg};
  std::array<bool, 3> given{};
  detail::for_each_key(p.value, kSection, r, [&](const std::string& path, const Place& kv) {
    for (std::size_t i = 0; i < kAxes.size(); ++i) {
      if (kv.key.Scalar() == kAxes[i]) {
        given[i] = true;
        if (const auto v = detail::read_real_in(kv, r, path, bounds)) out[i] = *v;
        return;
      }
    }
    r.error(kv.key.Mark(), path,
            detail::unknown_key(kv.key.Scalar(), names, std::string(kSection) + "."));
  });
  for (std::size_t i = 0; i < kAxes.size(); ++i) {
    if (!given[i]) r.error(p.mark(), std::string(kSection) + "." + kAxes[i], "missing");
  }
}

CalibrationLoad parse(std::string_view text, Reporter& r) {
  CalibrationLoad result;
  const std::optional<YAML::Node> root = detail::parse_yaml(text, r);
  if (root) {
    try {
      if (!root->IsMap()) {
        r.error(root->IsDefined() && !root->IsNull() ? root->Mark() : YAML::Mark::null_mark(), "",
                "expected a mapping with offsets_deg: {tilt, pan_left, pan_right}");
      } else {
        bool found = false;
        detail::for_each_key(*root, "", r, [&](const std::string& key, const Place& kv) {
          if (key == kSection) {
            found = true;
            read_offsets(kv, result.offsets_deg, r);
          } else {
            r.error(kv.key.Mark(), key, detail::unknown_key(key, {kSection}));
          }
        });
        if (!found) r.error(kSection, "missing");
      }
    } catch (const YAML::Exception& e) {  // yaml-cpp may still throw on odd trees
      r.error(e.mark, "", "YAML error: " + e.msg);
    }
  }
  result.errors = r.take_errors();
  if (!result.errors.empty()) result.offsets_deg = {};
  return result;
}

std::string errno_text() { return std::strerror(errno); }

// Writes all of `bytes` to fd; false with errno set on failure.
bool write_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

}  // namespace

std::string CalibrationLoad::error_message() const {
  std::string out;
  for (const Error& e : errors) out += (out.empty() ? "" : "; ") + format(e);
  return out;
}

CalibrationLoad load_calibration(const std::string& path) {
  if (path.empty()) return {};
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) && !ec) return {};
  Reporter r{path};
  const std::optional<std::string> text = detail::read_text_file(path, r);
  if (!text) return CalibrationLoad{{}, r.take_errors()};
  return parse(*text, r);
}

std::optional<std::string> save_calibration(const std::string& path,
                                            const std::array<double, 3>& offsets_deg) {
  const std::string what = "calibration file " + path + ": ";
  if (path.empty()) return std::string("calibration.path is empty: calibration not saved");
  for (std::size_t i = 0; i < kAxes.size(); ++i) {
    if (!(std::abs(offsets_deg[i]) <= kMaxCalibrationOffsetDeg))
      return what + "not written: " + kAxes[i] + " offset " + detail::number_text(offsets_deg[i]) +
             " deg is not within ±" + detail::number_text(kMaxCalibrationOffsetDeg);
  }
  YAML::Emitter out;
  out << YAML::Comment(
             "gazed calibration (gazectl zero): motor angle minus kinematic angle, "
             "degrees")
      << YAML::Newline;
  out << YAML::BeginMap << YAML::Key << kSection << YAML::Value << YAML::Flow << YAML::BeginMap;
  // Each number as the shortest text that reads back to it (the emitter's own would write
  // 0.1 as 0.10000000000000001).
  for (std::size_t i = 0; i < kAxes.size(); ++i)
    out << YAML::Key << kAxes[i] << YAML::Value << detail::number_text(offsets_deg[i]);
  out << YAML::EndMap << YAML::EndMap << YAML::Newline;
  if (!out.good()) return what + "not written: " + out.GetLastError();

  const std::filesystem::path target(path);
  const std::filesystem::path folder =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::string name = ".";  // hidden, beside the file: .calibration.yaml.XXXXXX
  name.append(target.filename().string()).append(".XXXXXX");
  std::string tmp = (folder / name).string();
  const int fd = ::mkostemp(tmp.data(), O_CLOEXEC);
  if (fd < 0)
    return what + "cannot create a temporary file in " + folder.string() + ": " + errno_text();
  std::string failed;
  if (::fchmod(fd, 0644) != 0)  // mkostemp makes it 0600; the file is no secret
    failed = "cannot set the mode of " + tmp + ": " + errno_text();
  else if (!write_all(fd, std::string_view(out.c_str(), out.size())))
    failed = "cannot write " + tmp + ": " + errno_text();
  else if (::fsync(fd) != 0)
    failed = "cannot fsync " + tmp + ": " + errno_text();
  if (::close(fd) != 0 && failed.empty()) failed = "cannot close " + tmp + ": " + errno_text();
  if (failed.empty() && ::rename(tmp.c_str(), path.c_str()) != 0)
    failed = "cannot rename " + tmp + " to it: " + errno_text();
  if (!failed.empty()) {
    ::unlink(tmp.c_str());
    return what + failed;
  }
  // The rename itself is durable once the folder is.
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir < 0) return what + "written, but cannot open its folder to fsync it: " + errno_text();
  const bool synced = ::fsync(dir) == 0;
  const std::string sync_error = synced ? "" : errno_text();
  ::close(dir);
  if (!synced) return what + "written, but fsync of its folder failed: " + sync_error;
  return std::nullopt;
}

}  // namespace gazed::config
