#include "active_pose_estimation/core/yaml_util.h"

#include <fstream>
#include <sstream>

namespace ape {

void checkKeys(const YAML::Node& node, const std::set<std::string>& allowed,
               const std::string& path, const std::string& origin) {
  if (!node.IsMap()) throw ConfigError(origin, path.empty() ? "<root>" : path, "expected a map");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string known;
      for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
      throw ConfigError(origin, path.empty() ? key : path + "." + key,
                        "unknown key (known: " + known + ")");
    }
  }
}

YAML::Node parseYamlString(const std::string& text, const std::string& origin) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin, "line " + std::to_string(e.mark.line + 1), "invalid YAML: " + e.msg);
  }
}

YAML::Node parseYamlFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "<file>", "cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseYamlString(ss.str(), path);
}

}  // namespace ape
