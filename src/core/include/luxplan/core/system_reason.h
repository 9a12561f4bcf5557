// SPDX-License-Identifier: MIT
// The system's reason for a failed call, for the messages of IoError and the like.
#pragma once

#include <string>
#include <string_view>
#include <system_error>

namespace luxplan {

/// The system's words for errno value `code` ("Permission denied"), or `otherwise` when the
/// failed call set none (0). Read errno into `code` right after the call: building a message
/// can change it.
inline std::string systemReason(int code,
                                std::string_view otherwise = "the system gave no reason") {
  return code != 0 ? std::system_category().message(code) : std::string(otherwise);
}

}  // namespace luxplan
