// SPDX-License-Identifier: MIT
// Operator cache file: atomic writer, memory-mapped verified reader, and the FNV-1a key hasher.
//
// File layout, all integers little-endian, offsets in bytes from the start of the file:
//
//   Header, 64 bytes
//     0  char[8]   magic "LUXPLOP\0"
//     8  uint32    format version (kFormatVersion)
//    12  uint32    number of arrays
//    16  uint64    key (KeyHasher digest of everything the operator depends on)
//    24  uint64    payload bytes: everything after the header, so file size = 64 + payload bytes
//    32  uint64    payload checksum: FNV-1a 64 over the payload bytes
//    40  uint64    header checksum: FNV-1a 64 over these 64 bytes with this field zeroed
//    48  byte[16]  zero padding
//   Array table at offset 64, one 56-byte entry per array
//     0  char[32]  name, NUL-terminated (at most 31 bytes), NUL-padded
//    32  uint32    ArrayType
//    36  uint32    reserved, zero
//    40  uint64    element count
//    48  uint64    offset of the first element from the start of the file
//   Array data, in table order, each array starting on a 64-byte boundary (zero bytes between).
//
// The payload checksum covers the table, the padding and the data, so any flipped byte after
// the header is caught; the header checksum catches one inside the header.

#include "luxplan/transport/operator_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <limits>
#include <set>
#include <system_error>
#include <type_traits>
#include <utility>

#include "luxplan/core/error.h"

namespace luxplan::transport {
namespace {

// Records are read and written in the host's byte order, which the format fixes as little-endian.
static_assert(std::endian::native == std::endian::little,
              "the operator file format is little-endian");

constexpr char kMagic[8] = {'L', 'U', 'X', 'P', 'L', 'O', 'P', '\0'};
// 2: the operator's importance W in dense blocks within rooms and low-rank blocks between them
// (arrays WL.*), where version 1 held every block dense.
constexpr std::uint32_t kFormatVersion = 2;
constexpr std::uint64_t kAlignment = 64;
constexpr std::size_t kNameBytes = 32;

struct FileHeader {
  char magic[8];
  std::uint32_t version;
  std::uint32_t arrayCount;
  std::uint64_t key;
  std::uint64_t payloadBytes;
  std::uint64_t payloadChecksum;
  std::uint64_t headerChecksum;
  std::uint8_t padding[16];
};
static_assert(sizeof(FileHeader) == 64 && offsetof(FileHeader, headerChecksum) == 40);

struct TableEntry {
  char name[kNameBytes];
  std::uint32_t type;
  std::uint32_t reserved;
  std::uint64_t count;
  std::uint64_t offset;
};
static_assert(sizeof(TableEntry) == 56 && offsetof(TableEntry, offset) == 48);

constexpr std::uint64_t kHeaderBytes = sizeof(FileHeader);

std::uint64_t alignUp(std::uint64_t offset) {
  return (offset + kAlignment - 1) / kAlignment * kAlignment;
}

/// Element size in bytes, 0 for a value that is no ArrayType.
std::uint64_t elementBytes(std::uint32_t type) {
  switch (static_cast<ArrayType>(type)) {
    case ArrayType::Float32:
    case ArrayType::UInt32:
    case ArrayType::Int32:
      return 4;
    case ArrayType::Float64:
    case ArrayType::UInt64:
      return 8;
  }
  return 0;
}

const char* typeName(std::uint32_t type) {
  switch (static_cast<ArrayType>(type)) {
    case ArrayType::Float32:
      return "float32";
    case ArrayType::Float64:
      return "float64";
    case ArrayType::UInt32:
      return "uint32";
    case ArrayType::Int32:
      return "int32";
    case ArrayType::UInt64:
      return "uint64";
  }
  return "unknown";
}

std::uint64_t headerChecksum(FileHeader header) {
  header.headerChecksum = 0;
  return KeyHasher().bytes(&header, sizeof header).digest();
}

std::string errnoText() { return std::system_category().message(errno); }

/// Throws the I/O error `code` (errno, saved right after the failing call, before building
/// `what` can disturb it) for `file`.
[[noreturn]] void throwIoError(const std::filesystem::path& file, int code,
                               const std::string& what) {
  throw IoError(file.string(), what + ": " + std::system_category().message(code));
}

// ---------------------------------------------------------------------------------------------
// Writing

/// The temporary file beside the target: removed (and closed) unless commit() moved it into place.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::filesystem::path target) : m_target(std::move(target)) {
    // Unique per process (pid) and per write within it (counter), hidden beside the target so
    // the rename stays inside one file system. Built with append(): see atomic_file.cpp.
    static std::atomic<unsigned> counter{0};
    std::string name = ".";
    name.append(m_target.filename().string()).append(".tmp").append(std::to_string(::getpid()));
    name.append("-").append(std::to_string(counter++));
    m_path = m_target.parent_path() / name;
    m_fd = ::open(m_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (m_fd < 0) {
      const int code = errno;
      throwIoError(m_target, code, "cannot create temporary file " + m_path.string());
    }
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (m_fd >= 0) ::close(m_fd);
    if (!m_committed) ::unlink(m_path.c_str());
  }

  /// Writes `size` bytes at `offset`, retrying short writes and interrupted calls.
  void write(const void* data, std::uint64_t size, std::uint64_t offset) {
    const auto* bytes = static_cast<const std::byte*>(data);
    while (size > 0) {
      const ssize_t written = ::pwrite(m_fd, bytes, size, static_cast<off_t>(offset));
      if (written < 0) {
        const int code = errno;
        if (code == EINTR) continue;
        throwIoError(m_target, code, "write failed");
      }
      bytes += written;
      size -= static_cast<std::uint64_t>(written);
      offset += static_cast<std::uint64_t>(written);
    }
  }

  /// Flushes the data to disk, then renames the file onto the target. The directory is not
  /// synced: a rename lost in a crash leaves the previous file, which open() verifies anyway.
  void commit() {
    if (::fsync(m_fd) != 0) {
      const int code = errno;
      throwIoError(m_target, code, "fsync failed");
    }
    if (::close(std::exchange(m_fd, -1)) != 0) {
      const int code = errno;
      throwIoError(m_target, code, "close failed");
    }
    if (::rename(m_path.c_str(), m_target.c_str()) != 0) {
      const int code = errno;
      throwIoError(m_target, code, "cannot rename " + m_path.string() + " into place");
    }
    m_committed = true;
  }

 private:
  std::filesystem::path m_target;
  std::filesystem::path m_path;
  int m_fd = -1;
  bool m_committed = false;
};

/// The table for `arrays` laid out after the header. Names, types or sizes the format cannot
/// hold are the caller's bug: a failed check.
std::vector<TableEntry> layOut(std::span<const ArrayView> arrays) {
  LUXPLAN_CHECK_LE(arrays.size(), std::size_t{std::numeric_limits<std::uint32_t>::max()});
  std::vector<TableEntry> table(arrays.size());
  std::set<std::string, std::less<>> names;
  std::uint64_t offset = alignUp(kHeaderBytes + sizeof(TableEntry) * arrays.size());
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    const ArrayView& array = arrays[i];
    const auto reject = [&array](const char* why) {
      LUXPLAN_CHECK_MSG(false, "operator file: array '" + array.name + "'" + why);
    };
    if (array.name.empty() || array.name.size() >= kNameBytes ||
        array.name.find('\0') != std::string::npos)
      reject(": a name must have 1 to 31 bytes and no NUL");
    if (!names.insert(array.name).second) reject(" given twice");
    const std::uint64_t size = elementBytes(static_cast<std::uint32_t>(array.type));
    if (size == 0) reject(": unknown type");
    if (array.count > 0 && array.data == nullptr) reject(": no data");
    if (array.count > (std::numeric_limits<std::uint64_t>::max() - offset) / size)
      reject(": too large");

    TableEntry& entry = table[i];  // value-initialised: name padding and reserved are zero
    std::memcpy(entry.name, array.name.data(), array.name.size());
    entry.type = static_cast<std::uint32_t>(array.type);
    entry.count = array.count;
    entry.offset = offset;
    offset = alignUp(offset + array.count * size);
  }
  return table;
}

// ---------------------------------------------------------------------------------------------
// Reading

struct ArrayEntry {
  std::uint32_t type;
  std::uint64_t count;
  std::uint64_t offset;
};

/// A read-only mapping of a whole file, unmapped on destruction.
class Mapping {
 public:
  Mapping(const std::byte* data, std::uint64_t size) : m_data(data), m_size(size) {}
  Mapping(Mapping&& other) noexcept
      : m_data(std::exchange(other.m_data, nullptr)), m_size(std::exchange(other.m_size, 0)) {}
  Mapping& operator=(Mapping&&) = delete;
  Mapping(const Mapping&) = delete;
  Mapping& operator=(const Mapping&) = delete;
  ~Mapping() {
    if (m_data != nullptr) ::munmap(const_cast<std::byte*>(m_data), m_size);
  }

  const std::byte* data() const { return m_data; }
  std::uint64_t size() const { return m_size; }

 private:
  const std::byte* m_data = nullptr;
  std::uint64_t m_size = 0;
};

template <class T>
constexpr ArrayType arrayTypeOf() {
  if constexpr (std::is_same_v<T, float>) {
    return ArrayType::Float32;
  } else if constexpr (std::is_same_v<T, double>) {
    return ArrayType::Float64;
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    return ArrayType::UInt32;
  } else if constexpr (std::is_same_v<T, std::int32_t>) {
    return ArrayType::Int32;
  } else {
    static_assert(std::is_same_v<T, std::uint64_t>, "no ArrayType for this element type");
    return ArrayType::UInt64;
  }
}

}  // namespace

KeyHasher& KeyHasher::bytes(const void* data, std::size_t size) {
  constexpr std::uint64_t kPrime = 1099511628211ull;
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) m_state = (m_state ^ p[i]) * kPrime;
  return *this;
}

KeyHasher& KeyHasher::text(const std::string& s) {
  // The length first, so that consecutive texts cannot run into each other ("ab","c" vs "a","bc").
  const std::uint64_t length = s.size();
  value(length);
  return bytes(s.data(), s.size());
}

void writeOperatorFile(const std::filesystem::path& path, std::uint64_t key,
                       std::span<const ArrayView> arrays) {
  const std::vector<TableEntry> table = layOut(arrays);

  if (const std::filesystem::path parent = path.parent_path(); !parent.empty()) {
    std::error_code error;
    std::filesystem::create_directories(parent, error);
    if (error)
      throw IoError(path.string(),
                    "cannot create directory " + parent.string() + ": " + error.message());
  }
  TemporaryFile file(path);

  // The payload goes out in order and is hashed on the way; the header, which carries the
  // checksum, is written last.
  static constexpr std::byte kZeros[kAlignment] = {};
  KeyHasher payload;
  std::uint64_t offset = kHeaderBytes;
  const auto put = [&](const void* data, std::uint64_t size) {
    file.write(data, size, offset);
    payload.bytes(data, size);
    offset += size;
  };
  put(table.data(), sizeof(TableEntry) * table.size());
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    put(kZeros, table[i].offset - offset);
    put(arrays[i].data, arrays[i].count * elementBytes(table[i].type));
  }

  FileHeader header{};
  std::memcpy(header.magic, kMagic, sizeof kMagic);
  header.version = kFormatVersion;
  header.arrayCount = static_cast<std::uint32_t>(table.size());
  header.key = key;
  header.payloadBytes = offset - kHeaderBytes;
  header.payloadChecksum = payload.digest();
  header.headerChecksum = headerChecksum(header);
  file.write(&header, sizeof header, 0);
  file.commit();
}

struct OperatorFile::Impl {
  std::filesystem::path path;
  Mapping mapping;
  std::map<std::string, ArrayEntry, std::less<>> arrays;
};

OperatorFile::OperatorFile(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
OperatorFile::~OperatorFile() = default;
OperatorFile::OperatorFile(OperatorFile&&) noexcept = default;
OperatorFile& OperatorFile::operator=(OperatorFile&&) noexcept = default;

std::optional<OperatorFile> OperatorFile::open(const std::filesystem::path& path, std::uint64_t key,
                                               std::string& reason) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    reason = errno == ENOENT ? "no such file" : "cannot open: " + errnoText();
    return std::nullopt;
  }
  struct stat status {};
  if (::fstat(fd, &status) != 0) {
    reason = "cannot stat: " + errnoText();
    ::close(fd);
    return std::nullopt;
  }
  if (!S_ISREG(status.st_mode)) {
    reason = "not a regular file";
    ::close(fd);
    return std::nullopt;
  }
  const auto size = static_cast<std::uint64_t>(status.st_size);
  if (size == 0) {  // mmap cannot map zero bytes
    ::close(fd);
    reason = "truncated: 0 of 64 header bytes";
    return std::nullopt;
  }
  void* mapped = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  const std::string mapError = mapped == MAP_FAILED ? errnoText() : std::string();
  ::close(fd);  // the mapping keeps the file's pages reachable
  if (mapped == MAP_FAILED) {
    reason = "cannot map: " + mapError;
    return std::nullopt;
  }
  // From here on, returning releases the mapping.
  auto impl =
      std::make_unique<Impl>(Impl{path, Mapping(static_cast<const std::byte*>(mapped), size), {}});
  const std::byte* base = impl->mapping.data();

  const auto fail = [&reason](std::string why) {
    reason = std::move(why);
    return std::nullopt;
  };
  if (size < kHeaderBytes) {
    // A prefix of our own magic is a cut-off write; anything else is some other file.
    if (std::memcmp(base, kMagic, std::min<std::uint64_t>(size, sizeof kMagic)) != 0)
      return fail("not a luxplan operator file");
    return fail("truncated: " + std::to_string(size) + " of 64 header bytes");
  }
  FileHeader header;
  std::memcpy(&header, base, sizeof header);
  if (std::memcmp(header.magic, kMagic, sizeof kMagic) != 0)
    return fail("not a luxplan operator file");
  if (header.version != kFormatVersion)
    return fail("format version " + std::to_string(header.version) + ", expected " +
                std::to_string(kFormatVersion));
  if (header.headerChecksum != headerChecksum(header))
    return fail("header checksum mismatch (file corrupt)");
  if (header.payloadBytes > std::numeric_limits<std::uint64_t>::max() - kHeaderBytes)
    return fail("payload size out of range (file corrupt)");
  const std::uint64_t expected = kHeaderBytes + header.payloadBytes;
  if (size < expected)
    return fail("truncated: " + std::to_string(size) + " of " + std::to_string(expected) +
                " bytes");
  if (size > expected)
    return fail("size mismatch: " + std::to_string(size) + " bytes, the header says " +
                std::to_string(expected));
  // The key before the checksum: a file computed for other inputs is rejected without reading it.
  if (header.key != key) return fail("key mismatch (computed for another model or settings)");
  const std::uint64_t tableEnd = kHeaderBytes + sizeof(TableEntry) * header.arrayCount;
  if (tableEnd > size) return fail("array table extends past the end of the file (file corrupt)");
  if (KeyHasher().bytes(base + kHeaderBytes, header.payloadBytes).digest() !=
      header.payloadChecksum)
    return fail("checksum mismatch (file corrupt)");

  // The checksum matched, so these only fail for a file from a faulty writer; checked all the
  // same, since a span past the mapping would be a crash rather than a message.
  for (std::uint32_t i = 0; i < header.arrayCount; ++i) {
    TableEntry entry;
    std::memcpy(&entry, base + kHeaderBytes + sizeof(TableEntry) * i, sizeof entry);
    const auto badEntry = [&fail, i](const std::string& what) {
      return fail("array table entry " + std::to_string(i) + ": " + what + " (file corrupt)");
    };
    if (std::memchr(entry.name, '\0', kNameBytes) == nullptr || entry.name[0] == '\0')
      return badEntry("bad name");
    const std::string name(entry.name);
    const std::uint64_t element = elementBytes(entry.type);
    if (element == 0)
      return badEntry("'" + name + "' has unknown type " + std::to_string(entry.type));
    // A 64-byte aligned offset into the page-aligned mapping keeps every span aligned to its type.
    if (entry.offset % kAlignment != 0 || entry.offset < tableEnd)
      return badEntry("'" + name + "' has bad offset " + std::to_string(entry.offset));
    if (entry.offset > size || entry.count > (size - entry.offset) / element)
      return badEntry("'" + name + "' extends past the end of the file");
    if (!impl->arrays.emplace(name, ArrayEntry{entry.type, entry.count, entry.offset}).second)
      return badEntry("'" + name + "' given twice");
  }
  return OperatorFile(std::move(impl));
}

bool OperatorFile::has(const std::string& name) const {
  LUXPLAN_CHECK(m_impl);
  return m_impl->arrays.contains(name);
}

template <class T>
std::span<const T> OperatorFile::array(const std::string& name) const {
  LUXPLAN_CHECK(m_impl);
  const auto found = m_impl->arrays.find(name);
  if (found == m_impl->arrays.end()) throw Error(m_impl->path.string(), "no array '" + name + "'");
  const ArrayEntry& entry = found->second;
  constexpr auto wanted = static_cast<std::uint32_t>(arrayTypeOf<T>());
  if (entry.type != wanted)
    throw Error(m_impl->path.string(),
                "array '" + name + "' holds " + typeName(entry.type) + ", not " + typeName(wanted));
  return {reinterpret_cast<const T*>(m_impl->mapping.data() + entry.offset), entry.count};
}

std::uint64_t OperatorFile::fileBytes() const {
  LUXPLAN_CHECK(m_impl);
  return m_impl->mapping.size();
}

const std::filesystem::path& OperatorFile::path() const {
  LUXPLAN_CHECK(m_impl);
  return m_impl->path;
}

template std::span<const float> OperatorFile::array<float>(const std::string&) const;
template std::span<const double> OperatorFile::array<double>(const std::string&) const;
template std::span<const std::uint32_t> OperatorFile::array<std::uint32_t>(
    const std::string&) const;
template std::span<const std::int32_t> OperatorFile::array<std::int32_t>(const std::string&) const;
template std::span<const std::uint64_t> OperatorFile::array<std::uint64_t>(
    const std::string&) const;

}  // namespace luxplan::transport
