// SPDX-License-Identifier: MIT
// Shared by the CLI test files: running the luxplan binary, a temporary directory of this test
// process's own, reading JSON output.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace cli_support {

struct CliRun {
  int exitCode = -1;
  std::string output;  // stdout and stderr
};

/// Runs `command` through the shell, with stderr folded into the output.
inline CliRun shell(const std::string& command) {
  CliRun run;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  run.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

/// Runs the luxplan binary with `arguments`.
inline CliRun luxplan(const std::string& arguments) {
  return shell(std::string(LUXPLAN_CLI_PATH) + " " + arguments);
}

/// A directory of this process's own under the temporary directory: several checkouts on one
/// machine run these tests at the same time, and a shared path let one run delete another's
/// files. Removed when the test program ends.
inline std::filesystem::path testRoot() {
  static const std::filesystem::path root = [] {
    const std::filesystem::path dir =
        std::filesystem::path(::testing::TempDir()) / ("luxplan-cli-" + std::to_string(::getpid()));
    struct Cleanup : ::testing::Environment {
      explicit Cleanup(std::filesystem::path d) : path(std::move(d)) {}
      void TearDown() override {
        std::error_code ignored;
        std::filesystem::remove_all(path, ignored);
      }
      std::filesystem::path path;
    };
    ::testing::AddGlobalTestEnvironment(new Cleanup(dir));
    return dir;
  }();
  return root;
}

/// An empty directory `name` under testRoot().
inline std::filesystem::path freshDir(const std::string& name) {
  const std::filesystem::path dir = testRoot() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The per-room table `analyze` and `design` print: from its header line ("room  area m² ...",
/// at the start of a line) to the blank line after it; empty when there is none.
inline std::string roomTable(const std::string& output) {
  const std::size_t header = output.find("\nroom ");
  if (header == std::string::npos) return {};
  const std::size_t from = header + 1;
  return output.substr(from, output.find("\n\n", from) - from);
}

inline nlohmann::json readJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

}  // namespace cli_support
