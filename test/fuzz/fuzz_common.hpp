#pragma once

// Shared helpers of the libFuzzer targets (issue 9): a private scratch folder per process and a
// file writer. Fuzz targets only; not installed.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace medial_grasp::fuzz {

/// A scratch folder unique to this process, removed when the fuzzer exits normally (a crash leaves
/// it, with the input that crashed in libFuzzer's own artifact file).
inline const std::filesystem::path& scratch_dir() {
  // Never destroyed, so that the exit handler can still read it.
  static const std::filesystem::path* const dir = [] {
    const auto* d =
        new std::filesystem::path(std::filesystem::temp_directory_path() / ("mg_fuzz_" + std::to_string(::getpid())));
    std::filesystem::create_directories(*d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch_dir(), ignored);
    });
    return d;
  }();
  return *dir;
}

/// Writes `size` bytes to scratch_dir()/name and returns the path.
inline std::string write_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path p = scratch_dir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p.string();
}

/// Stops the fuzzer with a message: libFuzzer records the input as a crash.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

}  // namespace medial_grasp::fuzz
