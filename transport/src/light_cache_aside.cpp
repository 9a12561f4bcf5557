// SPDX-License-Identifier: MIT
// Setting a LightRefinementCache's large arrays aside in a temporary file between lightings.
#include "luxplan/core/error.h"
#include "luxplan/core/memory.h"
#include "luxplan/transport/radiosity.h"

namespace luxplan::transport {

namespace {

// Calls f on every large array of the cache, always in the same order.
template <class Cache, class F>
void forEachArray(Cache& cache, F&& f) {
  if (cache.links) {
    f(cache.links->links);
    f(cache.links->start);
    f(cache.links->adjacency);
  }
  for (auto& chunk : cache.gather.chunks) {
    f(chunk.start);
    f(chunk.node);
    f(chunk.weight);
  }
  for (auto& [pair, part] : cache.direct.parts) f(part);
}

}  // namespace

std::size_t LightRefinementCache::largeBytes() const {
  std::size_t bytes = 0;
  forEachArray(*this, [&](const auto& values) { bytes += values.size() * sizeof(values[0]); });
  return bytes;
}

bool LightRefinementCache::setAside(const std::filesystem::path& directory, std::string& reason) {
  LUXPLAN_CHECK(!isAside());
  AsideFile file;
  if (!file.create(directory, reason)) return false;
  bool written = true;
  std::vector<std::size_t> counts;
  forEachArray(*this, [&](const auto& values) {
    written = written && file.write(values, reason);
    counts.push_back(values.size());
  });
  if (!written || !file.finishWriting(reason))
    return false;  // the file closes and goes; the arrays stay
  forEachArray(*this, [](auto& values) { releaseStorage(values); });
  asideFile = std::move(file);
  asideCounts = std::move(counts);
  releaseFreedMemory();
  return true;
}

void LightRefinementCache::bringBack() {
  LUXPLAN_CHECK(isAside());
  asideFile.rewind();
  std::size_t k = 0;
  forEachArray(*this, [&](auto& values) { asideFile.read(values, asideCounts.at(k++)); });
  LUXPLAN_CHECK(k == asideCounts.size());
  asideFile.close();
  asideCounts.clear();
}

}  // namespace luxplan::transport
