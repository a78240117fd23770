#pragma once
// A GoogleTest fixture for end-to-end tests of one `flsim` subcommand: a scratch directory of
// its own per test, and run() executing the built binary from the source tree with stdout and
// stderr captured. FLSIM_SOURCE_DIR and FLSIM_BINARY come from flsim_test().
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

#include "read_file.h"

namespace flsim::testing {

class CliTest : public ::testing::Test {
 protected:
  /// `command`: the subcommand every run() calls ("mission", "eval", ...).
  explicit CliTest(std::string command) : command_(std::move(command)) {}

  void SetUp() override {
    dir_ =
        std::filesystem::path(::testing::TempDir()) / ("flsim_" + command_ + "cmd_" + std::to_string(::getpid()) + "_" +
                                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Runs `flsim <global> <command> <args>` in the source directory; out_ and err_ receive its
  /// output. Returns the exit status (-1 when it did not exit normally).
  int run(const std::string& args, const std::string& global = "") {
    const std::filesystem::path out = dir_ / "out.txt", err = dir_ / "err.txt";
    const std::string cmd = "cd '" + std::string(FLSIM_SOURCE_DIR) + "' && '" + FLSIM_BINARY + "' " + global + " " +
                            command_ + " " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    out_ = readFile(out);
    err_ = readFile(err);
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::string command_;
  std::filesystem::path dir_;
  std::string out_, err_;
};

}  // namespace flsim::testing
