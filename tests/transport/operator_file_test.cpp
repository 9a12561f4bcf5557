// SPDX-License-Identifier: MIT
// The operator cache file: round trip, and every way a file on disk can be unusable.
#include "luxplan/transport/operator_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "../check_failure.h"
#include "../core/test_files.h"
#include "luxplan/core/error.h"

namespace luxplan::transport {
namespace {

using luxplan::testing::kCheckFailed;

using luxplan::testing::readText;
using luxplan::testing::writeFile;

constexpr std::uint64_t kKey = 0x1234'5678'9abc'def0ull;

/// The running test's own empty directory; the pid keeps parallel test processes apart.
std::filesystem::path freshDirectory() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "luxplan" /
                              (std::string("OperatorFile-") + std::to_string(::getpid())) /
                              (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Arrays of every type, with counts that leave each array's end off the 64-byte grid.
struct Sample {
  std::vector<float> irradiance = {0.5f, -1.25f, 3.0e7f};
  std::vector<float> empty;
  std::vector<double> weights = std::vector<double>(1001);
  std::vector<double> area = {1.0 / 3.0};
  std::vector<std::uint32_t> rowStart = std::vector<std::uint32_t>(17);
  std::vector<std::uint32_t> flags = {0xffff'ffffu, 0u};
  std::vector<std::int32_t> column = {-7, 0, 42, 2'000'000'000, -2'000'000'000};
  std::vector<std::int32_t> parent = std::vector<std::int32_t>(65);
  std::vector<std::uint64_t> ids = {1ull << 63, 5};
  std::vector<std::uint64_t> offsets = std::vector<std::uint64_t>(9);

  Sample() {
    std::iota(weights.begin(), weights.end(), 0.125);
    std::iota(rowStart.begin(), rowStart.end(), 100u);
    std::iota(parent.begin(), parent.end(), -30);
    std::iota(offsets.begin(), offsets.end(), std::uint64_t{1} << 40);
  }

  std::vector<ArrayView> views() const {
    return {{"irradiance", ArrayType::Float32, irradiance.data(), irradiance.size()},
            {"empty", ArrayType::Float32, empty.data(), empty.size()},
            {"weights", ArrayType::Float64, weights.data(), weights.size()},
            {"area", ArrayType::Float64, area.data(), area.size()},
            {"rowStart", ArrayType::UInt32, rowStart.data(), rowStart.size()},
            {"flags", ArrayType::UInt32, flags.data(), flags.size()},
            {"column", ArrayType::Int32, column.data(), column.size()},
            {"parent", ArrayType::Int32, parent.data(), parent.size()},
            {"ids", ArrayType::UInt64, ids.data(), ids.size()},
            {"offsets", ArrayType::UInt64, offsets.data(), offsets.size()}};
  }
};

std::filesystem::path writeSample(const std::filesystem::path& path, std::uint64_t key = kKey) {
  const Sample sample;
  writeOperatorFile(path, key, sample.views());
  return path;
}

/// The reason open() gives for `path`; a test failure when it opens.
std::string rejection(const std::filesystem::path& path, std::uint64_t key = kKey) {
  std::string reason;
  EXPECT_FALSE(OperatorFile::open(path, key, reason).has_value()) << path << " opened";
  return reason;
}

template <class T>
void expectArray(const OperatorFile& file, const std::string& name,
                 const std::vector<T>& expected) {
  ASSERT_TRUE(file.has(name)) << name;
  const std::span<const T> stored = file.array<T>(name);
  EXPECT_EQ(std::vector<T>(stored.begin(), stored.end()), expected) << name;
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(stored.data()) % alignof(T), 0u) << name;
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(stored.data()) % 64, 0u)
      << name << ": 64-byte aligned";
}

TEST(OperatorFileRoundTrip, ArraysOfEveryTypeComeBackEqualAndAligned) {
  const std::filesystem::path path = freshDirectory() / "operator.bin";
  writeSample(path);

  std::string reason;
  const std::optional<OperatorFile> file = OperatorFile::open(path, kKey, reason);
  ASSERT_TRUE(file.has_value()) << reason;
  const Sample sample;
  expectArray(*file, "irradiance", sample.irradiance);
  expectArray(*file, "empty", sample.empty);
  expectArray(*file, "weights", sample.weights);
  expectArray(*file, "area", sample.area);
  expectArray(*file, "rowStart", sample.rowStart);
  expectArray(*file, "flags", sample.flags);
  expectArray(*file, "column", sample.column);
  expectArray(*file, "parent", sample.parent);
  expectArray(*file, "ids", sample.ids);
  expectArray(*file, "offsets", sample.offsets);
  EXPECT_FALSE(file->has("irradiance2"));
  EXPECT_EQ(file->fileBytes(), std::filesystem::file_size(path));
  EXPECT_EQ(file->path(), path);
}

TEST(OperatorFileRoundTrip, NoArraysAtAll) {
  const std::filesystem::path path = freshDirectory() / "empty.bin";
  writeOperatorFile(path, kKey, {});
  std::string reason;
  const std::optional<OperatorFile> file = OperatorFile::open(path, kKey, reason);
  ASSERT_TRUE(file.has_value()) << reason;
  EXPECT_FALSE(file->has("anything"));
}

TEST(OperatorFileRoundTrip, SpansStayValidAfterMove) {
  const std::filesystem::path path = freshDirectory() / "operator.bin";
  writeSample(path);
  std::string reason;
  std::optional<OperatorFile> opened = OperatorFile::open(path, kKey, reason);
  ASSERT_TRUE(opened.has_value()) << reason;
  const std::span<const double> weights = opened->array<double>("weights");
  OperatorFile moved = std::move(*opened);
  opened.reset();
  EXPECT_EQ(weights.data(), moved.array<double>("weights").data());
  EXPECT_EQ(weights[1000], 1000.125);
}

TEST(OperatorFileRoundTrip, WrongTypeOrMissingArrayThrowsErrorNamingTheFile) {
  const std::filesystem::path path = freshDirectory() / "operator.bin";
  writeSample(path);
  std::string reason;
  const std::optional<OperatorFile> file = OperatorFile::open(path, kKey, reason);
  ASSERT_TRUE(file.has_value()) << reason;
  try {
    file->array<float>("weights");
    ADD_FAILURE() << "float view of a float64 array";
  } catch (const Error& error) {
    EXPECT_EQ(error.file(), path.string());
    EXPECT_NE(error.message().find("float64"), std::string::npos) << error.message();
  }
  try {
    file->array<std::uint64_t>("nowhere");
    ADD_FAILURE() << "missing array";
  } catch (const Error& error) {
    EXPECT_EQ(error.file(), path.string());
    EXPECT_NE(error.message().find("nowhere"), std::string::npos) << error.message();
  }
}

TEST(OperatorFileWrite, NamesOfThirtyTwoBytesOrGivenTwiceAreRejected) {
  const std::filesystem::path dir = freshDirectory();
  const std::vector<float> values = {1.0f};
  const std::string longest(31, 'n');
  const std::vector<ArrayView> fits = {{longest, ArrayType::Float32, values.data(), 1}};
  EXPECT_NO_THROW(writeOperatorFile(dir / "fits.bin", kKey, fits));
  std::string reason;
  const std::optional<OperatorFile> file = OperatorFile::open(dir / "fits.bin", kKey, reason);
  ASSERT_TRUE(file.has_value()) << reason;
  EXPECT_TRUE(file->has(longest));

  const std::vector<ArrayView> tooLong = {{longest + "n", ArrayType::Float32, values.data(), 1}};
  EXPECT_DEATH(writeOperatorFile(dir / "long.bin", kKey, tooLong), kCheckFailed);
  const std::vector<ArrayView> twice = {{"a", ArrayType::Float32, values.data(), 1},
                                        {"a", ArrayType::Float32, values.data(), 1}};
  EXPECT_DEATH(writeOperatorFile(dir / "twice.bin", kKey, twice), kCheckFailed);
  EXPECT_FALSE(std::filesystem::exists(dir / "long.bin"));
  EXPECT_FALSE(std::filesystem::exists(dir / "twice.bin"));
}

TEST(OperatorFileWrite, CreatesParentDirectoriesAndLeavesNoTemporaryFile) {
  const std::filesystem::path dir = freshDirectory();
  const std::filesystem::path path = dir / "cache" / "room" / "operator.bin";
  writeSample(path);
  writeSample(path);  // again, over the existing file
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(path.parent_path()))
    names.push_back(entry.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"operator.bin"});
}

TEST(OperatorFileWrite, ReplacesAnExistingFileWhole) {
  const std::filesystem::path path = freshDirectory() / "operator.bin";
  writeSample(path);
  std::string reason;
  const std::optional<OperatorFile> old = OperatorFile::open(path, kKey, reason);
  ASSERT_TRUE(old.has_value()) << reason;

  const std::vector<std::int32_t> smaller = {3, 2, 1};
  const std::vector<ArrayView> views = {
      {"smaller", ArrayType::Int32, smaller.data(), smaller.size()}};
  writeOperatorFile(path, kKey + 1, views);

  // The new file alone, nothing left of the old one's tail.
  const std::optional<OperatorFile> replaced = OperatorFile::open(path, kKey + 1, reason);
  ASSERT_TRUE(replaced.has_value()) << reason;
  EXPECT_LT(replaced->fileBytes(), old->fileBytes());
  EXPECT_EQ(replaced->fileBytes(), std::filesystem::file_size(path));
  EXPECT_FALSE(replaced->has("weights"));
  const std::span<const std::int32_t> stored = replaced->array<std::int32_t>("smaller");
  EXPECT_EQ(std::vector<std::int32_t>(stored.begin(), stored.end()), smaller);
  EXPECT_NE(rejection(path).find("key mismatch"), std::string::npos);
  // The rename left the old file's mapping intact for whoever still reads it.
  EXPECT_EQ(old->array<double>("weights")[1000], 1000.125);
}

TEST(OperatorFileWrite, UnwritableDirectoryThrowsErrorNamingThePath) {
  const std::filesystem::path dir = freshDirectory() / "locked";
  std::filesystem::create_directories(dir);
  std::filesystem::permissions(
      dir, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  if (::access(dir.c_str(), W_OK) == 0) {
    std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
    GTEST_SKIP() << "this user may write into a read-only directory (root); "
                    "ParentThatIsAFile and FailedRename cover the error path";
  }
  const std::filesystem::path path = dir / "operator.bin";
  try {
    writeSample(path);
    ADD_FAILURE() << "wrote into a read-only directory";
  } catch (const Error& error) {
    EXPECT_EQ(error.file(), path.string());
    EXPECT_NE(error.message().find("Permission denied"), std::string::npos) << error.message();
  }
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(OperatorFileWrite, ParentThatIsAFileThrowsErrorNamingThePath) {
  const std::filesystem::path dir = freshDirectory();
  writeFile(dir / "plain", "not a directory");
  const std::filesystem::path path = dir / "plain" / "operator.bin";
  try {
    writeSample(path);
    ADD_FAILURE() << "wrote below a regular file";
  } catch (const Error& error) {
    EXPECT_EQ(error.file(), path.string());
    EXPECT_NE(error.message().find("cannot create directory"), std::string::npos)
        << error.message();
  }
}

TEST(OperatorFileWrite, FailedRenameRemovesTheTemporaryFile) {
  // A directory in the target's place: everything succeeds up to the rename.
  const std::filesystem::path dir = freshDirectory();
  const std::filesystem::path path = dir / "operator.bin";
  std::filesystem::create_directories(path / "occupied");
  try {
    writeSample(path);
    ADD_FAILURE() << "renamed a file over a directory";
  } catch (const Error& error) {
    EXPECT_EQ(error.file(), path.string());
    EXPECT_NE(error.message().find("cannot rename"), std::string::npos) << error.message();
  }
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"operator.bin"});
}

TEST(OperatorFileVerify, KeyMismatch) {
  const std::filesystem::path path = writeSample(freshDirectory() / "operator.bin");
  EXPECT_EQ(rejection(path, kKey ^ 1), "key mismatch (computed for another model or settings)");
}

TEST(OperatorFileVerify, MissingFile) {
  EXPECT_EQ(rejection(freshDirectory() / "absent.bin"), "no such file");
}

TEST(OperatorFileVerify, DirectoryIsNotARegularFile) {
  EXPECT_EQ(rejection(freshDirectory()), "not a regular file");
}

TEST(OperatorFileVerify, TruncatedAtAnyLengthIsReportedNeverTrusted) {
  const std::filesystem::path dir = freshDirectory();
  const std::string whole = readText(writeSample(dir / "operator.bin"));
  // Inside the magic, inside the header, at its end, inside the table, inside the data, one short.
  for (const std::size_t length :
       {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{8}, std::size_t{40},
        std::size_t{63}, std::size_t{64}, std::size_t{100}, std::size_t{700}, whole.size() / 2,
        whole.size() - 1}) {
    const std::filesystem::path cut = writeFile(dir / "cut.bin", whole.substr(0, length));
    const std::string reason = rejection(cut);
    EXPECT_EQ(reason.rfind("truncated: " + std::to_string(length) + " of ", 0), 0u)
        << length << " bytes: " << reason;
  }
  EXPECT_EQ(rejection(writeFile(dir / "cut.bin", whole.substr(0, 100))),
            "truncated: 100 of " + std::to_string(whole.size()) + " bytes");
}

TEST(OperatorFileVerify, TrailingBytesAreASizeMismatch) {
  const std::filesystem::path dir = freshDirectory();
  const std::string whole = readText(writeSample(dir / "operator.bin"));
  const std::string reason = rejection(writeFile(dir / "longer.bin", whole + "x"));
  EXPECT_EQ(reason.rfind("size mismatch", 0), 0u) << reason;
}

TEST(OperatorFileVerify, FlippedPayloadByteIsAChecksumMismatch) {
  const std::filesystem::path dir = freshDirectory();
  const std::string whole = readText(writeSample(dir / "operator.bin"));
  // In the array table, in the padding between arrays, in the last array's last byte.
  for (const std::size_t at :
       {std::size_t{64 + 3}, std::size_t{64 + 56 * 10 + 1}, whole.size() - 1}) {
    std::string corrupt = whole;
    corrupt[at] = static_cast<char>(corrupt[at] ^ 0x10);
    EXPECT_EQ(rejection(writeFile(dir / "corrupt.bin", corrupt)),
              "checksum mismatch (file corrupt)")
        << "byte " << at;
  }
}

TEST(OperatorFileVerify, FlippedHeaderByteIsAHeaderChecksumMismatch) {
  const std::filesystem::path dir = freshDirectory();
  const std::string whole = readText(writeSample(dir / "operator.bin"));
  // Array count, key, payload size, payload checksum, header checksum, padding.
  for (const std::size_t at : {12, 17, 24, 33, 41, 60}) {
    std::string corrupt = whole;
    corrupt[at] = static_cast<char>(corrupt[at] ^ 0x01);
    EXPECT_EQ(rejection(writeFile(dir / "corrupt.bin", corrupt)),
              "header checksum mismatch (file corrupt)")
        << "byte " << at;
  }
}

TEST(OperatorFileVerify, WrongMagicIsNotAnOperatorFile) {
  const std::filesystem::path dir = freshDirectory();
  std::string other = readText(writeSample(dir / "operator.bin"));
  other[3] = 'X';
  EXPECT_EQ(rejection(writeFile(dir / "other.bin", other)), "not a luxplan operator file");
  EXPECT_EQ(rejection(writeFile(dir / "short.txt", "hello")), "not a luxplan operator file");
  EXPECT_EQ(rejection(writeFile(dir / "text.txt", std::string(200, 'z'))),
            "not a luxplan operator file");
}

TEST(OperatorFileVerify, OtherFormatVersionIsNamed) {
  const std::filesystem::path dir = freshDirectory();
  std::string future = readText(writeSample(dir / "operator.bin"));
  // Version 3 with a valid header checksum (FNV-1a over the header with the checksum zeroed),
  // as a later writer would produce it.
  const std::uint32_t version = 3;
  std::memcpy(future.data() + 8, &version, sizeof version);
  std::memset(future.data() + 40, 0, 8);
  const std::uint64_t checksum = KeyHasher().bytes(future.data(), 64).digest();
  std::memcpy(future.data() + 40, &checksum, sizeof checksum);
  EXPECT_EQ(rejection(writeFile(dir / "future.bin", future)), "format version 3, expected 2");
}

/// `bytes` with both checksums recomputed, as a faulty writer would seal a bad table.
std::string resealed(std::string bytes) {
  const std::uint64_t payload = KeyHasher().bytes(bytes.data() + 64, bytes.size() - 64).digest();
  std::memcpy(bytes.data() + 32, &payload, sizeof payload);
  std::memset(bytes.data() + 40, 0, 8);
  const std::uint64_t header = KeyHasher().bytes(bytes.data(), 64).digest();
  std::memcpy(bytes.data() + 40, &header, sizeof header);
  return bytes;
}

TEST(OperatorFileVerify, SealedButImpossibleTableIsRejected) {
  const std::filesystem::path dir = freshDirectory();
  const std::string whole = readText(writeSample(dir / "operator.bin"));
  // Table entry 2 ("weights") at 64 + 2 * 56: count at +40, offset at +48.
  const std::size_t entry = 64 + 2 * 56;
  const auto withField = [&](std::size_t at, std::uint64_t value) {
    std::string forged = whole;
    std::memcpy(forged.data() + entry + at, &value, sizeof value);
    return writeFile(dir / "forged.bin", resealed(forged));
  };
  EXPECT_EQ(rejection(withField(40, std::uint64_t{1} << 61)),
            "array table entry 2: 'weights' extends past the end of the file (file corrupt)");
  EXPECT_EQ(rejection(withField(48, (whole.size() / 64 + 1) * 64)),
            "array table entry 2: 'weights' extends past the end of the file (file corrupt)");
  EXPECT_EQ(rejection(withField(48, 644)),
            "array table entry 2: 'weights' has bad offset 644 (file corrupt)");
  EXPECT_EQ(rejection(withField(48, 0)),
            "array table entry 2: 'weights' has bad offset 0 (file corrupt)");
  std::string unterminated = whole;
  std::memset(unterminated.data() + entry, 'w', 32);
  EXPECT_EQ(rejection(writeFile(dir / "forged.bin", resealed(unterminated))),
            "array table entry 2: bad name (file corrupt)");
}

TEST(OperatorFileKeyHasher, IsFnv1a64) {
  // Reference values of the FNV-1a 64 specification (offset basis; "a"; "foobar").
  EXPECT_EQ(KeyHasher().digest(), 0xcbf29ce484222325ull);
  EXPECT_EQ(KeyHasher().bytes("a", 1).digest(), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(KeyHasher().bytes("foobar", 6).digest(), 0x85944171f73967e8ull);
}

TEST(OperatorFileKeyHasher, DistinguishesTextSplitsAndValueChanges) {
  EXPECT_NE(KeyHasher().text("ab").text("c").digest(), KeyHasher().text("a").text("bc").digest());
  EXPECT_NE(KeyHasher().text("").text("x").digest(), KeyHasher().text("x").text("").digest());
  EXPECT_EQ(KeyHasher().text("ab").text("c").digest(), KeyHasher().text("ab").text("c").digest());
  EXPECT_NE(KeyHasher().value(0.5).digest(), KeyHasher().value(std::nextafter(0.5, 1.0)).digest());
  EXPECT_NE(KeyHasher().value(1).value(2).digest(), KeyHasher().value(2).value(1).digest());
  EXPECT_NE(KeyHasher().value(std::int32_t{7}).digest(),
            KeyHasher().value(std::int64_t{7}).digest());
}

}  // namespace
}  // namespace luxplan::transport
