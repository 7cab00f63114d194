#include "active_pose_estimation/core/object_library.h"

#include <stdexcept>

#include "active_pose_estimation/core/yaml_util.h"

namespace ape {

ObjectLibrary ObjectLibrary::loadFile(const std::string& path) {
  return loadNode(parseYamlFile(path), path);
}

ObjectLibrary ObjectLibrary::loadString(const std::string& yaml, const std::string& origin) {
  return loadNode(parseYamlString(yaml, origin), origin);
}

ObjectLibrary ObjectLibrary::loadNode(const YAML::Node& root, const std::string& origin) {
  checkKeys(root, {"objects"}, "", origin);
  const YAML::Node objects = root["objects"];
  if (!objects || !objects.IsSequence() || objects.size() == 0)
    throw ConfigError(origin, "objects", "expected a non-empty list");
  ObjectLibrary lib;
  for (size_t i = 0; i < objects.size(); ++i) {
    const std::string path = "objects[" + std::to_string(i) + "]";
    const YAML::Node o = objects[i];
    checkKeys(o, {"name", "glyph"}, path, origin);
    std::string name;
    std::vector<std::string> glyph;
    readField(o, "name", path, origin, &name);
    readField(o, "glyph", path, origin, &glyph);
    if (name.empty()) throw ConfigError(origin, path + ".name", "missing");
    try {
      lib.add(Shape(name, glyph));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(origin, path, e.what());
    }
  }
  return lib;
}

void ObjectLibrary::add(Shape shape) {
  if (contains(shape.name()))
    throw std::invalid_argument("object '" + shape.name() + "' is defined twice");
  index_[shape.name()] = shapes_.size();
  shapes_.push_back(std::move(shape));
}

const Shape& ObjectLibrary::get(const std::string& name) const {
  auto it = index_.find(name);
  if (it == index_.end()) {
    std::string known;
    for (const auto& s : shapes_) known += (known.empty() ? "" : ", ") + s.name();
    throw std::invalid_argument("unknown object '" + name + "' (known: " + known + ")");
  }
  return shapes_[it->second];
}

std::vector<std::string> ObjectLibrary::names() const {
  std::vector<std::string> out;
  for (const auto& s : shapes_) out.push_back(s.name());
  return out;
}

}  // namespace ape
