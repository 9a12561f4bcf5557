# SPDX-License-Identifier: MIT
# Warnings carried by an INTERFACE target: link luxplan::warnings PRIVATE to get them.
add_library(luxplan_warnings INTERFACE)
add_library(luxplan::warnings ALIAS luxplan_warnings)
target_compile_options(luxplan_warnings INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)
