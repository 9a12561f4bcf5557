# SPDX-License-Identifier: MIT
# The model's layers, one target each. A target links only what ../docs/architecture.md's table
# (after DESIGN.md) lets it depend on, and sees only those targets' headers, so an include
# against the arrows fails to compile:
#   core  <-  photometry  <-  compliance  <-  io
# No Qt, VTK or Embree in any of them.
add_subdirectory(core)
add_subdirectory(photometry)
add_subdirectory(compliance)
add_subdirectory(io)
