// SPDX-License-Identifier: MIT
#include "fuzz_targets.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "ifc/step.h"
#include "luxplan/core/diagnostics.h"
#include "luxplan/core/error.h"
#include "luxplan/io/ifc_reader.h"
#include "luxplan/io/luminaire_file.h"
#include "luxplan/io/obj_reader.h"
#include "luxplan/io/plan_reader.h"
#include "luxplan/io/project.h"
#include "luxplan/photometry/photometry.h"
#include "luxplan/photometry/ugr.h"
#include "scratch.h"

namespace luxplan::fuzz {
namespace {

std::string_view bytesOf(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs one read; luxplan::Error is the readers' answer to bad input, so it ends the run quietly
// (LUXPLAN_FUZZ_VERBOSE=1 prints it, to see which seeds a reader accepts).
template <typename Read>
int guarded(Read&& read) {
  static const bool verbose = std::getenv("LUXPLAN_FUZZ_VERBOSE") != nullptr;
  try {
    read();
    if (verbose) std::fprintf(stderr, "fuzz: accepted\n");
  } catch (const luxplan::Error& error) {
    if (verbose) std::fprintf(stderr, "fuzz: luxplan::Error: %s\n", error.what());
  }
  return 0;
}

// What a caller does with a photometry the reader accepted: the flux (computed on
// construction), the summary, intensities in a few directions and the UGR table (at spacing 1,
// a sixteenth of the luminaires of 0.25 and the same arithmetic), all of which must work or
// throw luxplan::Error.
void usePhotometry(const photometry::Photometry& p) {
  (void)photometry::summarize(p);
  for (double c : {0.0, 45.0, 90.0, 180.0, 270.0, 359.0})
    for (double gamma : {0.0, 30.0, 90.0, 150.0, 180.0}) (void)p.intensity(c, gamma);
  (void)p.intensity(Vec3(0.3, -0.2, -0.93).normalized());
  (void)p.scaled(0.5);
  (void)photometry::ugrTable(p, "fuzz", 1.0);  // last: it refuses a file with no luminous area
}

}  // namespace

int fuzzIes(const std::uint8_t* data, std::size_t size) {
  const auto path = writeScratch("fuzz.ies", bytesOf(data, size));
  return guarded([&] { usePhotometry(photometry::readIes(path)); });
}

int fuzzLdt(const std::uint8_t* data, std::size_t size) {
  const auto path = writeScratch("fuzz.ldt", bytesOf(data, size));
  return guarded([&] { usePhotometry(photometry::readEulumdat(path)); });
}

int fuzzObj(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = bytesOf(data, size);
  const std::size_t split = bytes.find(kMtlSeparator);
  const auto path = writeScratch("fuzz.obj", bytes.substr(0, split));
  writeScratch("fuzz.mtl", split == std::string_view::npos
                               ? std::string_view()
                               : bytes.substr(split + kMtlSeparator.size()));
  return guarded([&] {
    Diagnostics diagnostics;
    (void)io::readObj(path, io::ObjOptions{}, diagnostics);
  });
}

int fuzzPlan(const std::uint8_t* data, std::size_t size) {
  provideExampleFiles();
  const auto path = writeScratch("fuzz.plan.json", bytesOf(data, size));
  return guarded([&] {
    Diagnostics diagnostics;
    (void)io::readPlan(path, diagnostics);
  });
}

int fuzzProject(const std::uint8_t* data, std::size_t size) {
  provideExampleFiles();
  const auto path = writeScratch("fuzz.luxplan.json", bytesOf(data, size));
  return guarded([&] {
    Diagnostics diagnostics;
    (void)io::loadProject(path, io::LoadOptions{}, diagnostics);
  });
}

int fuzzLuminaires(const std::uint8_t* data, std::size_t size) {
  provideExampleFiles();
  const auto path = writeScratch("fuzz.luminaires.json", bytesOf(data, size));
  return guarded([&] {
    Diagnostics diagnostics;
    (void)io::readLuminaireFile(path, diagnostics);
  });
}

int fuzzStep(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = bytesOf(data, size);
  return guarded([&] {
    const auto file = io::step::File::parse(std::string(bytes), "fuzz.ifc");
    // The parser keeps no list of ids; take them from the text ("#12=" or "#12 =") and decode
    // each instance on its own, as the IFC reader does on first use.
    std::set<std::uint32_t> ids;
    for (std::size_t i = bytes.find('#'); i != std::string_view::npos && ids.size() < 4096;
         i = bytes.find('#', i + 1)) {
      std::uint64_t id = 0;
      std::size_t j = i + 1;
      while (j < bytes.size() && j < i + 11 && bytes[j] >= '0' && bytes[j] <= '9')
        id = id * 10 + static_cast<std::uint64_t>(bytes[j++] - '0');
      if (j > i + 1 && id <= 0xffffffffu) ids.insert(static_cast<std::uint32_t>(id));
    }
    for (std::uint32_t id : ids) {
      if (!file->contains(id)) continue;
      try {
        (void)file->type(id);
        (void)file->line(id);
        (void)file->arguments(id);
        (void)file->referrers(id);
      } catch (const luxplan::Error&) {
      }
    }
  });
}

int fuzzIfc(const std::uint8_t* data, std::size_t size) {
  const auto path = writeScratch("fuzz.ifc", bytesOf(data, size));
  return guarded([&] {
    Diagnostics diagnostics;
    io::IfcReport report;
    (void)io::readIfc(path, io::IfcOptions{}, diagnostics, &report);
  });
}

std::span<const Target> coreTargets() {
  static constexpr std::array<Target, 8> kTargets{{
      {"ies", &fuzzIes},
      {"ldt", &fuzzLdt},
      {"obj", &fuzzObj},
      {"plan", &fuzzPlan},
      {"project", &fuzzProject},
      {"luminaires", &fuzzLuminaires},
      {"step", &fuzzStep},
      {"ifc", &fuzzIfc},
  }};
  return kTargets;
}

}  // namespace luxplan::fuzz
