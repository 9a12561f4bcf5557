// SPDX-License-Identifier: MIT
#include "scratch.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

namespace luxplan::fuzz {
namespace {

struct ScratchRoot {
  std::filesystem::path root;
  std::filesystem::path model;
  ScratchRoot() {
    root = std::filesystem::temp_directory_path() / ("luxplan-fuzz-" + std::to_string(::getpid()));
    model = root / "model";
    std::error_code error;
    std::filesystem::create_directories(model, error);
    if (error) {
      std::fprintf(stderr, "fuzz harness: cannot create %s: %s\n", model.c_str(),
                   error.message().c_str());
      std::abort();
    }
  }
  ~ScratchRoot() {
    std::error_code ignored;
    std::filesystem::remove_all(root, ignored);
  }
};

ScratchRoot& scratchRoot() {
  static ScratchRoot root;
  return root;
}

void copyFiles(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::error_code error;
  std::filesystem::create_directories(to, error);
  for (const auto& entry : std::filesystem::directory_iterator(from, error)) {
    if (!entry.is_regular_file() || entry.path().extension() == ".md") continue;
    std::filesystem::copy_file(entry.path(), to / entry.path().filename(),
                               std::filesystem::copy_options::overwrite_existing, error);
  }
}

}  // namespace

const std::filesystem::path& scratchDirectory() { return scratchRoot().model; }

std::filesystem::path writeScratch(const std::string& name, std::string_view bytes) {
  const std::filesystem::path path = scratchDirectory() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz harness: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

void provideExampleFiles() {
  static const bool provided = [] {
    const std::filesystem::path data = LUXPLAN_FUZZ_DATA_DIR;
    for (const char* folder : {"studio", "apartment", "cornell_box"})
      copyFiles(data / folder, scratchDirectory());
    copyFiles(data / "photometry", scratchDirectory().parent_path() / "photometry");
    return true;
  }();
  (void)provided;
}

}  // namespace luxplan::fuzz
