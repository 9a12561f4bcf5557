# SPDX-License-Identifier: MIT
# The libraries name a user's settings (luxplan/core/setting.h), never a CLI flag: a message
# with "--lights" in it reads wrong in the GUI. Fails naming each string literal in a library
# source that holds a flag ("--" and a letter). Run by ctest as Lint.NoCliFlagInTheLibraries:
#   cmake -DSOURCE_DIR=<checkout> -P tests/lint/no_flags_in_libraries.cmake
set(libraries src/core src/photometry src/compliance src/io src/report src/study transport optimize)
set(found 0)
foreach(library IN LISTS libraries)
  file(GLOB_RECURSE sources "${SOURCE_DIR}/${library}/*.cpp" "${SOURCE_DIR}/${library}/*.h")
  foreach(source IN LISTS sources)
    file(STRINGS "${source}" lines)
    set(number 0)
    foreach(line IN LISTS lines)
      math(EXPR number "${number} + 1")
      # Comments may name flags (they explain the CLI); string literals may not.
      string(REGEX REPLACE "^[ ]*//.*$" "" code "${line}")
      string(REGEX REPLACE "[ ]//[^\"]*$" "" code "${code}")
      if(code MATCHES "\"[^\"]*--[a-z][^\"]*\"")
        file(RELATIVE_PATH where "${SOURCE_DIR}" "${source}")
        message(SEND_ERROR "${where}:${number}: a CLI flag in a library: ${line}")
        math(EXPR found "${found} + 1")
      endif()
    endforeach()
  endforeach()
endforeach()
if(found GREATER 0)
  message(FATAL_ERROR "${found} library line(s) name a CLI flag: throw SettingError, or say it in words")
endif()
