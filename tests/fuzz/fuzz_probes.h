// SPDX-License-Identifier: MIT
// The fuzz entry of the probes CSV reader, which lives in luxplan::study (above core), so it is
// kept out of the core targets' library: the reader tests build without transport and optimize.
#pragma once

#include <cstddef>
#include <cstdint>

namespace luxplan::fuzz {

/// Probes CSV (fuzz.csv: header x,y,z,nx,ny,nz, then one probe per line) through readProbes().
int fuzzProbes(const std::uint8_t* data, std::size_t size);

}  // namespace luxplan::fuzz
