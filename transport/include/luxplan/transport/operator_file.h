// SPDX-License-Identifier: MIT
// The on-disk cache of a transport operator: a versioned binary file of named, typed arrays,
// keyed by a hash of everything the operator depends on. Written atomically (temporary file and
// rename), read through a memory map, and checked before use: a file that is truncated, of
// another version or key, or whose payload checksum does not match is reported, never trusted.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace luxplan::transport {

/// FNV-1a 64-bit running hash for cache keys: feed every input the result depends on.
class KeyHasher {
 public:
  KeyHasher& bytes(const void* data, std::size_t size);
  template <class T>
  KeyHasher& value(const T& v) {
    return bytes(&v, sizeof(T));
  }
  KeyHasher& text(const std::string& s);
  std::uint64_t digest() const { return m_state; }

 private:
  std::uint64_t m_state = 14695981039346656037ull;
};

enum class ArrayType : std::uint32_t {
  Float32 = 1,
  Float64 = 2,
  UInt32 = 3,
  Int32 = 4,
  UInt64 = 5
};

/// One named array to write; `data` must stay valid until writeOperatorFile() returns.
struct ArrayView {
  std::string name;  ///< at most 31 bytes
  ArrayType type = ArrayType::Float32;
  const void* data = nullptr;
  std::uint64_t count = 0;  ///< elements
};

/// Writes the arrays under `key` to `path` atomically (temporary file in the same directory,
/// fsync, rename); creates the parent directory. Throws luxplan::Error naming the file on I/O
/// failure (the temporary file is removed). A name that is empty, longer than 31 bytes or given
/// twice fails a check (core/check.h) before anything is written.
void writeOperatorFile(const std::filesystem::path& path, std::uint64_t key,
                       std::span<const ArrayView> arrays);

/// A read-only memory-mapped operator file whose header, key, sizes and checksum were verified.
class OperatorFile {
 public:
  /// Opens and verifies `path` against `key`. Returns nullopt and sets `reason` (e.g. "no such
  /// file", "truncated: 1024 of 4096 bytes", "not a luxplan operator file", "format version 3,
  /// expected 2", "key mismatch (computed for another model or settings)", "checksum mismatch
  /// (file corrupt)") when it cannot be used. Reads the whole payload once, for its checksum.
  static std::optional<OperatorFile> open(const std::filesystem::path& path, std::uint64_t key,
                                          std::string& reason);
  ~OperatorFile();
  OperatorFile(OperatorFile&&) noexcept;
  OperatorFile& operator=(OperatorFile&&) noexcept;
  OperatorFile(const OperatorFile&) = delete;
  OperatorFile& operator=(const OperatorFile&) = delete;

  bool has(const std::string& name) const;
  /// The array `name` as `T` (the stored type must match T's ArrayType); throws luxplan::Error
  /// naming the file when it is absent or of another type.
  template <class T>
  std::span<const T> array(const std::string& name) const;
  /// Size of the file in bytes.
  std::uint64_t fileBytes() const;
  const std::filesystem::path& path() const;

 private:
  struct Impl;
  explicit OperatorFile(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> m_impl;
};

extern template std::span<const float> OperatorFile::array<float>(const std::string&) const;
extern template std::span<const double> OperatorFile::array<double>(const std::string&) const;
extern template std::span<const std::uint32_t> OperatorFile::array<std::uint32_t>(
    const std::string&) const;
extern template std::span<const std::int32_t> OperatorFile::array<std::int32_t>(
    const std::string&) const;
extern template std::span<const std::uint64_t> OperatorFile::array<std::uint64_t>(
    const std::string&) const;

}  // namespace luxplan::transport
