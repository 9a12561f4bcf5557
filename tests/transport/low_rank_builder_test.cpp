// SPDX-License-Identifier: MIT
// The streaming Gram–Schmidt of the operator's importance blocks at the magnitudes real models
// give it: a far block's importance can be 1e-23 per node, whose squares underflow float.
#include "low_rank_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace luxplan::transport;

namespace {

// One block: samples of group 1 on the nodes of group 2, W = scale × (a rank-3 matrix + 1e-6
// noise), two batches of 8 samples. Returns the largest error of any entry relative to the
// largest entry.
double worstRelativeError(float scale) {
  constexpr std::size_t kNodes = 400, kSamples = 16, kBatch = 8;
  const std::vector<std::size_t> sampleStart{0, 0, kSamples, kSamples};
  const std::vector<std::size_t> nodeStart{0, 0, 0, kNodes};
  LowRankBlocks::Block block;
  block.sampleGroup = 1;
  block.nodeGroup = 2;
  block.rowBegin = 0;
  block.rowCount = kNodes;
  std::vector<float> sqrtArea(kNodes);
  std::mt19937 random(7);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  for (float& a : sqrtArea)
    a = std::sqrt(0.005f + 0.09f * uniform(random));  // patches of 0.005–0.095 m²
  Eigen::MatrixXf basis(kNodes, 3), mixing(3, kSamples);
  for (Eigen::Index i = 0; i < basis.size(); ++i) basis.data()[i] = uniform(random);
  for (Eigen::Index i = 0; i < mixing.size(); ++i) mixing.data()[i] = uniform(random);
  Eigen::MatrixXf w = basis * mixing;
  for (Eigen::Index i = 0; i < w.size(); ++i)
    w.data()[i] = scale * (w.data()[i] + 1e-6f * uniform(random));

  LowRankBuilder builder(sampleStart, nodeStart, {block}, sqrtArea, 3e-4);
  for (std::size_t first = 0; first < kSamples; first += kBatch)
    builder.add(0, first, w.middleCols(static_cast<Eigen::Index>(first), kBatch));
  const LowRankBlocks blocks = builder.finish();
  double worst = 0;
  const double peak = w.cwiseAbs().maxCoeff();
  for (std::size_t s = 0; s < kSamples; ++s)
    for (std::size_t row = 0; row < kNodes; ++row) {
      const double value = blocks.value(0, row, s);
      if (!std::isfinite(value)) return INFINITY;
      worst = std::max(
          worst,
          std::abs(value - w(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(s))) / peak);
    }
  return worst;
}

}  // namespace

TEST(LowRankBuilder, ReproducesABlockOfOrdinaryImportance) {
  EXPECT_LT(worstRelativeError(1.0f), 1e-3);
}

// The duplex's operator had NaN in W (and `design --lights auto` stopped with "nnls: A has a
// non-finite entry"): a direction's float norm underflowed to 0.
TEST(LowRankBuilder, ReproducesABlockOfImportanceAt1e23) {
  EXPECT_LT(worstRelativeError(1e-23f), 1e-3);
}
