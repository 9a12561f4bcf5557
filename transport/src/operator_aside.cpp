// SPDX-License-Identifier: MIT
// Setting the operator's importance W aside in a temporary file while T alone is needed.
#include "luxplan/core/error.h"
#include "luxplan/core/memory.h"
#include "luxplan/transport/operator.h"

namespace luxplan::transport {

std::size_t TransportOperator::importanceBytes() const {
  return sizeof(float) * (m_WT.data().size() + m_WL.basis().size() + m_WL.coefficients().size());
}

bool TransportOperator::setImportanceAside(const std::filesystem::path& directory,
                                           std::string& reason) {
  LUXPLAN_CHECK(!importanceAside());
  std::vector<float>& dense = m_WT.data();
  std::vector<float>& basis = m_WL.basisStorage();
  std::vector<float>& coefficients = m_WL.coefficientStorage();
  // W does not change once built: the file written the first time holds it for every later time.
  if (!m_aside.file.isOpen()) {
    AsideFile file;
    if (!file.create(directory, reason) || !file.write(dense, reason) ||
        !file.write(basis, reason) || !file.write(coefficients, reason) ||
        !file.finishWriting(reason))
      return false;  // the file closes and goes; W stays
    m_aside.file = std::move(file);
    m_aside.dense = dense.size();
    m_aside.basis = basis.size();
    m_aside.coefficients = coefficients.size();
  }
  releaseStorage(dense);
  releaseStorage(basis);
  releaseStorage(coefficients);
  releaseFreedMemory();
  m_aside.out = true;
  return true;
}

void TransportOperator::bringImportanceBack() {
  LUXPLAN_CHECK(importanceAside());
  m_aside.file.rewind();
  m_aside.file.read(m_WT.data(), m_aside.dense);
  m_aside.file.read(m_WL.basisStorage(), m_aside.basis);
  m_aside.file.read(m_WL.coefficientStorage(), m_aside.coefficients);
  m_aside.out = false;
}

}  // namespace luxplan::transport
