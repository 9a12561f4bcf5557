// SPDX-License-Identifier: MIT
#include "luxplan/io/luminaire_file.h"

#include <fmt/format.h>

#include <map>
#include <set>

#include "luxplan/core/error.h"
#include "luxplan/core/limits.h"
#include "luxplan/photometry/photometry.h"

namespace luxplan::io {

std::vector<Luminaire> parseLuminaires(const JsonObject& object, const std::string& key,
                                       const std::filesystem::path& baseDir,
                                       Diagnostics& diagnostics) {
  std::map<std::string, std::shared_ptr<const photometry::Photometry>> loaded;
  std::vector<Luminaire> luminaires;
  std::set<std::string> ids;
  object.forEachObject(key, [&](const JsonObject& entry) {
    Luminaire lum;
    lum.id = entry.string("id");
    if (!ids.insert(lum.id).second) entry.fail("duplicate luminaire id \"" + lum.id + "\"", "id");
    lum.position = entry.position("position");
    if (auto aim = entry.optionalVec3("aim")) {
      if (aim->norm() < 1e-9) entry.fail("aim must not be the zero vector", "aim");
      lum.aim = aim->normalized();
    }
    lum.spinDeg = entry.optionalNumber("spin_deg").value_or(0.0);
    const std::string source = entry.string("photometry");
    const std::optional<double> flux = entry.optionalNumber("flux_lm");
    if (flux && (*flux <= 0 || *flux > limits::kFluxLm))
      entry.fail(fmt::format("flux_lm must be positive and at most {:g} lm", limits::kFluxLm),
                 "flux_lm");
    photometry::Photometry base;
    if (source == photometry::kDefaultLuminaire) {
      base = photometry::defaultLuminaire();
      if (flux) base = base.scaled(*flux / base.flux());
      lum.photometrySource = source;
    } else if (photometry::isBuiltIn(source)) {
      if (!flux) entry.fail("flux_lm is required for the built-in photometry \"" + source + "\"");
      base = source == "isotropic" ? photometry::Photometry::isotropic(*flux)
                                   : photometry::Photometry::lambertian(*flux);
      lum.photometrySource = source;
    } else {
      const std::filesystem::path path = entry.path("photometry", baseDir);
      auto it = loaded.find(path.string());
      if (it == loaded.end())
        it = loaded
                 .emplace(path.string(),
                          entry.loading("photometry",
                                        [&] {
                                          return std::make_shared<const photometry::Photometry>(
                                              photometry::readFile(path));
                                        }))
                 .first;
      base = *it->second;
      lum.photometrySource = path.string();
      if (flux) {
        if (base.flux() <= 0) entry.fail("photometry " + source + " emits no light", "photometry");
        base = base.scaled(*flux / base.flux());
      }
    }
    lum.powerW = entry.optionalNumber("power_w").value_or(base.metadata().inputPowerW);
    if (lum.powerW < 0 || lum.powerW > limits::kPowerW)
      entry.fail(fmt::format("power_w must lie within 0..{:g} W", limits::kPowerW), "power_w");
    if (const std::optional<double> ra = entry.optionalNumber("ra")) {
      if (*ra < 0 || *ra > 100)
        entry.fail("ra (colour rendering index) must lie within 0..100", "ra");
      lum.colourRenderingOverride = *ra;
    }
    lum.photometry = std::make_shared<const photometry::Photometry>(std::move(base));
    entry.finish(diagnostics);
    luminaires.push_back(std::move(lum));
  });
  return luminaires;
}

std::vector<Luminaire> readLuminaireFile(const std::filesystem::path& file,
                                         Diagnostics& diagnostics) {
  const nlohmann::json root = readJsonFile(file);
  JsonObject object(root, file.string(), "");
  if (!object.has("luminaires")) object.fail("missing required key \"luminaires\"");
  std::vector<Luminaire> luminaires =
      parseLuminaires(object, "luminaires", file.parent_path(), diagnostics);
  object.optionalString("format");
  object.finish(diagnostics);
  return luminaires;
}

}  // namespace luxplan::io
