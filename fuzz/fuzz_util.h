// Shared by the fuzz targets (docs/reliability.md). A target feeds untrusted bytes to one of
// seer's parsers. The only clean outcome of bad input is a seer::Error (a message naming the
// file, key or line); any other exception escapes LLVMFuzzerTestOneInput and the fuzzer (or the
// corpus replay of the test suite) reports it, as it reports a crash, a hang or a sanitizer
// finding.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <string_view>

#include "seer/core/error.h"

namespace seer::fuzz {

// Runs fn; true when it returned, false when it threw seer::Error.
template <class F>
bool Clean(F&& fn) {
  try {
    fn();
    return true;
  } catch (const seer::Error&) {
    return false;
  }
}

// A file holding the input, for the parsers that read a path; removed when it goes.
// In /dev/shm where there is one (the fuzzer writes hundreds of thousands of them).
class TempFile {
 public:
  explicit TempFile(std::span<const uint8_t> data, const std::string& suffix = "") {
    const std::string dir = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
    path_ = dir + "/seer_fuzz_" + std::to_string(getpid()) + "_" + std::to_string(counter_++) +
            suffix;
    std::ofstream f(path_, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size()));
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  static inline uint64_t counter_ = 0;
  std::string path_;
};

inline std::string_view AsText(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The input cut at the first line "%%": what comes before, and what comes after.
inline std::pair<std::string_view, std::string_view> SplitParts(std::string_view text) {
  const size_t at = text.find("\n%%\n");
  if (at == std::string_view::npos) return {text, {}};
  return {text.substr(0, at), text.substr(at + 4)};
}

}  // namespace seer::fuzz
