// The objects a scene may use, loaded from YAML (config/objects.yaml, doc/design.md section 2).
//
//   objects:
//     - name: L
//       glyph: ["#.", "#.", "##"]
//
// A user adds a letter by adding an entry: nothing is compiled in.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "active_pose_estimation/core/shape.h"

namespace YAML {
class Node;
}

namespace ape {

class ObjectLibrary {
 public:
  ObjectLibrary() = default;
  // Throws std::runtime_error naming the file and the bad field.
  static ObjectLibrary loadFile(const std::string& path);
  static ObjectLibrary loadString(const std::string& yaml, const std::string& origin = "<string>");

  void add(Shape shape);  // throws on a duplicate name
  bool contains(const std::string& name) const { return index_.count(name) > 0; }
  // Throws std::invalid_argument listing the known names when `name` is unknown.
  const Shape& get(const std::string& name) const;
  const std::vector<Shape>& shapes() const { return shapes_; }
  std::vector<std::string> names() const;

 private:
  static ObjectLibrary loadNode(const YAML::Node& root, const std::string& origin);

  std::vector<Shape> shapes_;
  std::map<std::string, size_t> index_;
};

}  // namespace ape
