#pragma once

// Runs the built `medial_grasp` executable (path from the MEDIAL_GRASP_CLI compile definition) and
// captures its exit status, stdout and stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "child_process.hpp"  // read_text

namespace test_support {

struct RunResult {
  int code = -1;
  std::string out;
  std::string err;
};

/// Runs `medial_grasp <args>` in `dir` (arguments are passed to the shell as given).
inline RunResult run_cli(const std::string& args, const std::filesystem::path& dir) {
  static int counter = 0;
  const std::filesystem::path out = dir / ("stdout_" + std::to_string(counter) + ".txt");
  const std::filesystem::path err = dir / ("stderr_" + std::to_string(counter++) + ".txt");
  const std::string cmd = "cd '" + dir.string() + "' && '" + std::string(MEDIAL_GRASP_CLI) + "' " + args + " >'" +
                          out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

inline std::filesystem::path make_temp_dir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mg_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace test_support
