// Typed reads of YAML fields that name the field in every error.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace ape {

// An error in a configuration file: "<origin>: <field>: <problem>".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& origin, const std::string& field, const std::string& problem)
      : std::runtime_error(origin + ": " + field + ": " + problem) {}
};

// Reads node[key] into *out when present; throws ConfigError naming `path.key` on a wrong type
// and, for a floating-point field, on .nan and .inf: YAML reads them as numbers, but no
// parameter of the package means anything by them (an infinite time budget plans forever).
template <class T>
void readField(const YAML::Node& node, const std::string& key, const std::string& path,
               const std::string& origin, T* out) {
  const YAML::Node v = node[key];
  if (!v) return;
  const std::string field = path.empty() ? key : path + "." + key;
  T value;
  try {
    value = v.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(origin, field,
                      "cannot read '" + (v.IsScalar() ? v.Scalar() : std::string("<node>")) +
                          "' as the expected type");
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value))
      throw ConfigError(origin, field, "must be a finite number, not '" + v.Scalar() + "'");
  }
  *out = std::move(value);
}

// Throws ConfigError when `node` is not a map or has a key outside `allowed`.
void checkKeys(const YAML::Node& node, const std::set<std::string>& allowed,
               const std::string& path, const std::string& origin);

// The largest YAML file the loaders read (the object library, scenes, the configuration).
// The shipped ones are a few kB; anything near this is a wrong path (a log, a data file).
constexpr int64_t kMaxYamlFileBytes = 1 << 20;

// Parses YAML text or a file; throws ConfigError with the parser's message and line, and for
// text that holds no YAML at all (empty, or only comments). parseYamlFile reads only a regular
// file of at most kMaxYamlFileBytes and refuses anything else before reading it (a directory,
// a FIFO or a device such as /dev/zero would block or never end).
YAML::Node parseYamlString(const std::string& text, const std::string& origin);
YAML::Node parseYamlFile(const std::string& path);

// A shipped file given by path or by name (scenes, sensor profiles): an existing file as
// given, else a bare name (no '/') as <package_dir>/config/<folder>/<name>.yaml (".yaml"
// appended unless present). Throws std::invalid_argument "<what>: ..." saying what it tried;
// `kind` names one of the folder's files ("a scene in ...").
std::string resolveShippedFile(const std::string& name_or_path, const std::string& package_dir,
                               const std::string& folder, const std::string& what,
                               const std::string& kind);

}  // namespace ape
