// Typed reads of YAML fields that name the field in every error.
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>
#include <string>

namespace ape {

// An error in a configuration file: "<origin>: <field>: <problem>".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& origin, const std::string& field, const std::string& problem)
      : std::runtime_error(origin + ": " + field + ": " + problem) {}
};

// Reads node[key] into *out when present; throws ConfigError naming `path.key` on a wrong type.
template <class T>
void readField(const YAML::Node& node, const std::string& key, const std::string& path,
               const std::string& origin, T* out) {
  const YAML::Node v = node[key];
  if (!v) return;
  try {
    *out = v.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(origin, path.empty() ? key : path + "." + key,
                      "cannot read '" + (v.IsScalar() ? v.Scalar() : std::string("<node>")) +
                          "' as the expected type");
  }
}

// Throws ConfigError when `node` is not a map or has a key outside `allowed`.
void checkKeys(const YAML::Node& node, const std::set<std::string>& allowed,
               const std::string& path, const std::string& origin);

// Parses YAML text or a file; throws ConfigError with the parser's message and line.
YAML::Node parseYamlString(const std::string& text, const std::string& origin);
YAML::Node parseYamlFile(const std::string& path);

}  // namespace ape
