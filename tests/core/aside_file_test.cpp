// SPDX-License-Identifier: MIT
#include "luxplan/core/aside_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "luxplan/core/error.h"

namespace luxplan {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "luxplan" /
                   (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(AsideFile, ArraysComeBackInTheOrderWrittenBitForBit) {
  const std::vector<float> floats{1.5f, -0.0f, std::numeric_limits<float>::denorm_min(),
                                  std::numeric_limits<float>::quiet_NaN()};
  const std::vector<std::uint32_t> empty;
  const std::vector<std::pair<std::uint32_t, float>> pairs{{7, 0.25f}, {0xffffffffu, -3.0f}};
  std::vector<double> large(300'000);
  for (std::size_t k = 0; k < large.size(); ++k) large[k] = 1.0 / static_cast<double>(k + 1);

  const auto dir = scratch("AsideFile");
  AsideFile file;
  std::string reason;
  ASSERT_TRUE(file.create(dir, reason)) << reason;  // the directory is made
  EXPECT_TRUE(std::filesystem::is_empty(dir));      // and holds no name for the file
  ASSERT_TRUE(file.write(floats, reason) && file.write(empty, reason) &&
              file.write(pairs, reason) && file.write(large, reason) && file.finishWriting(reason))
      << reason;
  EXPECT_EQ(file.bytesWritten(), 4 * sizeof(float) + 2 * 8 + large.size() * sizeof(double));

  file.rewind();
  std::vector<float> f;
  std::vector<std::uint32_t> e{1, 2};
  std::vector<std::pair<std::uint32_t, float>> p;
  std::vector<double> l;
  file.read(f, floats.size());
  file.read(e, 0);
  file.read(p, pairs.size());
  file.read(l, large.size());
  ASSERT_EQ(f.size(), floats.size());
  for (std::size_t k = 0; k < f.size(); ++k)  // NaN and −0 too: bytes, not values
    EXPECT_EQ(std::memcmp(&f[k], &floats[k], sizeof(float)), 0) << k;
  EXPECT_TRUE(e.empty());
  EXPECT_EQ(p, pairs);
  EXPECT_EQ(l, large);

  // Asking for more than was written is an error that names the directory, not a short array.
  file.rewind();
  std::vector<double> tooMany;
  try {
    file.read(tooMany, large.size() + 10);
    FAIL() << "a short file was read";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(dir.string()), std::string::npos) << error.what();
  }
  file.close();
  EXPECT_FALSE(file.isOpen());
  std::filesystem::remove_all(dir);
}

TEST(AsideFile, NoFileBelowAFileSaysWhy) {
  const auto dir = scratch("AsideFileBelowAFile");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "plain") << "x";
  AsideFile file;
  std::string reason;
  EXPECT_FALSE(file.create(dir / "plain" / "below", reason));
  EXPECT_FALSE(file.isOpen());
  EXPECT_NE(reason.find("plain"), std::string::npos) << reason;
  std::vector<float> values{1.0f};
  EXPECT_FALSE(file.write(values, reason));  // nothing to write to
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace luxplan
