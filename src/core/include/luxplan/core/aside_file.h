// SPDX-License-Identifier: MIT
// Large arrays set aside on disk while other work needs the memory, and read back bit for bit.
#pragma once

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace luxplan {

namespace detail {
// Arrays that go to the file as their bytes: trivially copyable values, and pairs of them.
template <class T>
struct PlainData : std::is_trivially_copyable<T> {};
template <class A, class B>
struct PlainData<std::pair<A, B>>
    : std::bool_constant<std::is_trivially_copyable_v<A> && std::is_trivially_copyable_v<B>> {};
}  // namespace detail

/// An unnamed temporary file (its name is removed as soon as it is open, so nothing is left
/// behind however the process ends) that arrays are written to in turn and read back in the
/// same order. What owns the arrays writes them all, frees them only once every write has
/// succeeded (so a full disk loses nothing), and reads them back with the lengths it wrote.
class AsideFile {
 public:
  /// Creates the file in `directory` (made if missing). False, with why in `reason`, when it
  /// cannot be made.
  bool create(const std::filesystem::path& directory, std::string& reason);
  bool isOpen() const { return m_file != nullptr; }

  /// Appends `values`; false, with why in `reason`, when they cannot be written (a full disk).
  template <class T>
  bool write(const std::vector<T>& values, std::string& reason) {
    static_assert(detail::PlainData<T>::value);
    return writeBytes(values.data(), values.size() * sizeof(T), reason);
  }
  /// Flushes what was written; false, with why in `reason`, when it cannot be.
  bool finishWriting(std::string& reason);

  /// Goes back to the first array for reading.
  void rewind();
  /// The next array, of `count` values; throws luxplan::Error when the file is short or
  /// unreadable.
  template <class T>
  void read(std::vector<T>& values, std::size_t count) {
    static_assert(detail::PlainData<T>::value);
    values.resize(count);
    readBytes(values.data(), count * sizeof(T));
  }
  /// Closes the file, which frees its space.
  void close() { m_file.reset(); }

  std::size_t bytesWritten() const { return m_written; }

 private:
  bool writeBytes(const void* data, std::size_t bytes, std::string& reason);
  void readBytes(void* data, std::size_t bytes);

  std::unique_ptr<std::FILE, int (*)(std::FILE*)> m_file{nullptr, &std::fclose};
  std::filesystem::path m_directory;
  std::size_t m_written = 0;
};

/// Frees a vector's storage (clear() keeps it).
template <class T>
void releaseStorage(std::vector<T>& values) {
  std::vector<T>().swap(values);
}

}  // namespace luxplan
