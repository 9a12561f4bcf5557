# SPDX-License-Identifier: MIT
# LUXPLAN_FUZZ=ON: every target of this build is compiled for libFuzzer's coverage feedback with
# AddressSanitizer and UndefinedBehaviorSanitizer; tests/fuzz links the fuzz_<target> binaries
# with -fsanitize=fuzzer. tools/fuzz.sh configures such a build in build/fuzz.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR
    "LUXPLAN_FUZZ=ON needs clang (libFuzzer is part of clang), but the C++ compiler is "
    "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} (${CMAKE_CXX_COMPILER}). Configure a "
    "fresh build directory with -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14, or "
    "run tools/fuzz.sh.")
endif()

include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,address,undefined")
check_cxx_source_compiles(
  "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
  LUXPLAN_HAS_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
if(NOT LUXPLAN_HAS_LIBFUZZER)
  message(FATAL_ERROR
    "LUXPLAN_FUZZ=ON: ${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer,address,undefined; "
    "install clang's runtime libraries (Debian: libclang-rt-14-dev).")
endif()

# The libraries get fuzzer-no-link (coverage counters without libFuzzer's main); a UBSan report
# must stop the run like an ASan one, or libFuzzer would not keep the input.
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)
