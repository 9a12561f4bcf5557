// SPDX-License-Identifier: MIT
// Columns near candidates: direct light exact, interreflected light interpolated between the
// candidates around a position (operator.h, NearCandidateColumns).
#include "luxplan/core/error.h"
#include "luxplan/transport/operator.h"

namespace luxplan::transport {

NearCandidateColumns::NearCandidateColumns(const TransportOperator& op, std::size_t first,
                                           std::size_t last)
    : m_op(&op),
      m_first(first),
      m_last(last),
      m_lattice(op.candidates()),
      m_indirect(op.candidates().size()) {
  LUXPLAN_CHECK(first <= last && last <= op.samples().size());
}

const Eigen::VectorXd& NearCandidateColumns::indirectOf(std::size_t candidate) {
  std::optional<Eigen::VectorXd>& kept = m_indirect[candidate];
  if (!kept) {
    // At the candidate itself evaluate() gives its column of T, and the direct light is
    // computed as for any other position: their difference is the light's interreflected part.
    const Vec3 at = m_op->candidates().positions[candidate];
    const std::span<const Vec3> one(&at, 1);
    kept = m_op->evaluate(one, m_first, m_last).col(0) -
           m_op->evaluateDirect(one, m_first, m_last).col(0);
  }
  return *kept;
}

Eigen::MatrixXd NearCandidateColumns::evaluate(std::span<const Vec3> positions) {
  const auto rows = static_cast<Eigen::Index>(m_last - m_first);
  Eigen::MatrixXd result(rows, static_cast<Eigen::Index>(positions.size()));
  std::vector<Vec3> full;
  std::vector<Eigen::Index> fullColumn;
  std::vector<Vec3> near;
  std::vector<Eigen::Index> nearColumn;
  std::vector<std::vector<CandidateLattice::Corner>> nearCorners;
  for (std::size_t j = 0; j < positions.size(); ++j) {
    if (m_lattice.corners(positions[j], m_op->roomOf(positions[j]), m_corners)) {
      near.push_back(positions[j]);
      nearColumn.push_back(static_cast<Eigen::Index>(j));
      nearCorners.push_back(m_corners);
    } else {
      full.push_back(positions[j]);
      fullColumn.push_back(static_cast<Eigen::Index>(j));
    }
  }
  if (!near.empty()) {
    const Eigen::MatrixXd direct = m_op->evaluateDirect(near, m_first, m_last);
    for (std::size_t k = 0; k < near.size(); ++k) {
      auto column = result.col(nearColumn[k]);
      column = direct.col(static_cast<Eigen::Index>(k));
      for (const CandidateLattice::Corner& corner : nearCorners[k])
        column += corner.weight * indirectOf(corner.candidate);
    }
  }
  if (!full.empty()) {
    const Eigen::MatrixXd columns = m_op->evaluate(full, m_first, m_last);
    for (std::size_t k = 0; k < full.size(); ++k)
      result.col(fullColumn[k]) = columns.col(static_cast<Eigen::Index>(k));
  }
  m_interpolated += near.size();
  m_computed += full.size();
  return result;
}

}  // namespace luxplan::transport
