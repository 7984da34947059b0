#pragma once

// A test's scratch folder that is removed when the test passes.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

namespace test_support {

/// A fresh folder `<temp>/mg_<name>_<pid>` for the files of one test (or one test suite): emptied
/// when created, removed with everything in it when destroyed, unless a test of this process has
/// failed by then. A failed test's folder is kept and its path printed, so that its logs and outputs
/// can be read. Not copyable: one owner removes it.
class ScratchDir {
 public:
  /// Creates the folder; throws std::filesystem::filesystem_error when it cannot.
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("mg_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    if (::testing::Test::HasFailure() || ::testing::UnitTest::GetInstance()->failed_test_count() > 0) {
      std::fprintf(stderr, "test files kept in %s\n", path_.string().c_str());
      return;
    }
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }

  /// The folder's absolute path.
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace test_support
