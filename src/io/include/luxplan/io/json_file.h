// SPDX-License-Identifier: MIT
// Strict reading of luxplan's JSON inputs: errors name the file and the JSON pointer, unknown
// keys are reported, numbers must be finite and of plausible magnitude (core/limits.h).
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>

#include "luxplan/core/diagnostics.h"
#include "luxplan/core/error.h"
#include "luxplan/core/geometry.h"

namespace luxplan::io {

/// Parses a JSON file; a syntax error (NaN and Infinity are not JSON) throws luxplan::Error with
/// the line and column.
nlohmann::json readJsonFile(const std::filesystem::path& file);

/// A view of one JSON object that knows where it is (file, pointer) and which keys were read.
/// Call finish() when done to report the keys nobody asked for.
class JsonObject {
 public:
  JsonObject(const nlohmann::json& node, std::string file, std::string pointer);

  bool has(const std::string& key) const;
  /// A required finite number; `what` is the unit or meaning for messages ("m", "lm").
  double number(const std::string& key) const;
  std::optional<double> optionalNumber(const std::string& key) const;
  /// A required number that must lie in [lo, hi].
  double numberIn(const std::string& key, double lo, double hi) const;
  std::string string(const std::string& key) const;
  std::optional<std::string> optionalString(const std::string& key) const;
  std::optional<bool> optionalBool(const std::string& key) const;
  /// A required array of exactly three finite numbers.
  Vec3 vec3(const std::string& key) const;
  std::optional<Vec3> optionalVec3(const std::string& key) const;
  /// A required position, m: vec3() within limits::kCoordinateM of the origin.
  Vec3 position(const std::string& key) const;
  /// A required array of [x, y] points, m, each within limits::kCoordinateM of the origin.
  Polygon2 polygon(const std::string& key) const;
  /// A required file name, resolved against `base`: not empty, no NUL character.
  std::filesystem::path path(const std::string& key, const std::filesystem::path& base) const;
  /// Runs `load` (the reading of a file this object names at `key`) and rethrows its
  /// luxplan::Error as one at `key` too, so a bad file is found from the JSON that named it.
  template <class Load>
  auto loading(const std::string& key, Load&& load) const {
    try {
      return load();
    } catch (const Error& e) {
      fail(std::string("in the file it names: ") + e.what(), key);
    }
  }
  JsonObject object(const std::string& key) const;
  /// Calls `visit` for every element of the array at `key` (absent: nothing); elements must be
  /// objects.
  void forEachObject(const std::string& key,
                     const std::function<void(const JsonObject&)>& visit) const;
  /// The raw node at `key` (must exist).
  const nlohmann::json& raw(const std::string& key) const;

  /// Where this object is: "file: /pointer".
  const std::string& file() const { return m_file; }
  std::string pointer(const std::string& key = {}) const;
  /// Throws luxplan::Error at this object (or at its `key`).
  [[noreturn]] void fail(const std::string& message, const std::string& key = {}) const;
  /// Adds one warning per key that was never read.
  void finish(Diagnostics& diagnostics) const;

 private:
  const nlohmann::json* m_node;
  std::string m_file;
  std::string m_pointer;
  mutable std::set<std::string> m_used;
  const nlohmann::json& at(const std::string& key) const;
  double toNumber(const nlohmann::json& value, const std::string& key) const;
};

}  // namespace luxplan::io
