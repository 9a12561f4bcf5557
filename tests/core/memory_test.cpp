// SPDX-License-Identifier: MIT
#include "luxplan/core/memory.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <vector>

#include "test_files.h"

namespace luxplan {
namespace {

// The process's resident bytes, from /proc/self/statm (its second field, in pages).
long residentBytes() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * sysconf(_SC_PAGESIZE);
}

TEST(Memory, FreedBlocksUnderALiveOneGoBackToTheSystem) {
#if !defined(__GLIBC__)
  GTEST_SKIP() << "glibc's allocator only; elsewhere releaseFreedMemory() does nothing";
#else
  if (luxplan::testing::kAddressSanitizer) GTEST_SKIP() << "ASan's allocator is not glibc's";
  // 128 MiB in 64 KiB blocks (under the allocator's mapping threshold: from its heap), and one
  // block after them that stays: freed, they are a hole the heap's top cannot shrink past,
  // resident until handed back. (releaseFreedMemory() was once compiled to nothing: its C
  // library check came before any header that defines __GLIBC__.)
  constexpr std::size_t kBlock = std::size_t{64} << 10, kBlocks = 2048;
  constexpr long kHeld = static_cast<long>(kBlock * kBlocks);
  std::vector<std::vector<char> > blocks;
  blocks.reserve(kBlocks);
  for (std::size_t b = 0; b < kBlocks; ++b) blocks.emplace_back(kBlock, static_cast<char>(b));
  std::vector<char> live(kBlock, 1);
  // Written, so resident, and read back, so not optimised away.
  for (std::size_t b = 0; b < kBlocks; ++b) ASSERT_EQ(blocks[b][kBlock / 2], static_cast<char>(b));
  blocks.clear();
  blocks.shrink_to_fit();
  const long freed = residentBytes();
  releaseFreedMemory();
  const long released = residentBytes();
  EXPECT_GT(freed - released, kHeld / 2)
      << "resident " << freed << " bytes before, " << released << " after";
  EXPECT_EQ(live[kBlock - 1], 1);
#endif
}

}  // namespace
}  // namespace luxplan
