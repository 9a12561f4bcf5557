# SPDX-License-Identifier: MIT
# Warnings carried by an INTERFACE target: link luxplan::warnings PRIVATE to get them.
add_library(luxplan_warnings INTERFACE)
add_library(luxplan::warnings ALIAS luxplan_warnings)
target_compile_options(luxplan_warnings INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)
# GCC 12 reports -Wrestrict falsely inside std::string at -O3 (GCC bug 105329); Debian 12 ships
# GCC 12.2, so the warning is off for it alone.
target_compile_options(luxplan_warnings INTERFACE
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
