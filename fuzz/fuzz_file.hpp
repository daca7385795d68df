#pragma once
// A scratch folder per fuzzer process for the targets whose entry reads a file (the config
// loader, the calibration file, gazereplay's inputs): each input is written to a file there
// and the file's path given to the same function the program calls.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <string>
#include <string_view>

namespace gazed::fuzz {

class ScratchDir {
 public:
  ScratchDir() {
    // Under $TMPDIR when it is set, as mkdtemp(1) does.
    const char* parent = std::getenv("TMPDIR");
    std::string tmpl =
        std::string(parent != nullptr && *parent != 0 ? parent : "/tmp") + "/gazed-fuzz-XXXXXX";
    if (::mkdtemp(tmpl.data()) == nullptr) std::abort();
    path_ = tmpl;
  }
  ~ScratchDir() {
    // Only the files the targets write (write()); the folder goes last.
    for (const std::string& f : written_) std::remove(f.c_str());
    ::rmdir(path_.c_str());
  }
  const std::string& path() const { return path_; }
  /// Writes `bytes` to <folder>/<name> (replacing it) and returns its path.
  std::string write(const std::string& name, std::string_view bytes) {
    const std::string p = path_ + "/" + name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) std::abort();
    written_.insert(p);
    return p;
  }

 private:
  std::string path_;
  std::set<std::string> written_;
};

}  // namespace gazed::fuzz
