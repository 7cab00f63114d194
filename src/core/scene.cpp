#include "active_pose_estimation/core/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "active_pose_estimation/core/yaml_util.h"

namespace ape {

namespace {

void checkPlaced(const PlacedObject& p, const ObjectLibrary& lib, const GridSpec& grid,
                 const std::string& field, std::vector<int>* owner, int id) {
  if (!lib.contains(p.object)) {
    throw std::invalid_argument(field + ".object: unknown object '" + p.object + "'");
  }
  if (p.orientation < 0 || p.orientation >= Shape::kNumOrientations)
    throw std::invalid_argument(field + ".yaw: orientation index out of range");
  if (p.off_grid) {
    if (!std::isfinite(p.off_grid->cx) || !std::isfinite(p.off_grid->cy) ||
        !std::isfinite(p.off_grid->yaw_rad))
      throw std::invalid_argument(field + ": the off-grid pose is not finite");
    if (!p.withinGrid(lib, grid))
      throw std::invalid_argument(field + ": the object leaves the grid");
  }
  for (const Cell3& v : p.voxels(lib)) {
    if (!grid.contains(v))
      throw std::invalid_argument(field + ": the object leaves the grid at cell (" +
                                  std::to_string(v.x) + ", " + std::to_string(v.y) + ", " +
                                  std::to_string(v.z) + ")");
  }
  for (const Cell2& c : p.touchedCells(lib)) {
    int& o = (*owner)[grid.index(c)];
    if (o >= 0)
      throw std::invalid_argument(field + ": overlaps another object at cell (" +
                                  std::to_string(c.x) + ", " + std::to_string(c.y) + ")");
    o = id;
  }
}

// What is wrong with a colour name; empty when nothing is.
std::string colourProblem(const std::string& colour) {
  if (colour.empty() || colour == PlacedObject::kTargetColour) return "";
  const auto& names = distractorColourNames();
  if (std::find(names.begin(), names.end(), colour) != names.end()) return "";
  std::string known;
  for (const std::string& n : names) known += n + ", ";
  return "unknown colour '" + colour + "' (known: " + known + "or target)";
}

}  // namespace

const std::vector<std::string>& distractorColourNames() {
  static const std::vector<std::string> kNames{"blue", "green", "yellow", "purple"};
  return kNames;
}

bool sameShape(const Shape& a, const Shape& b) {
  if (a.numCubes() != b.numCubes()) return false;
  const std::vector<Cell3>& cells = b.orientation(0).cells;
  for (int o = 0; o < Shape::kNumOrientations; ++o)
    if (a.orientation(o).cells == cells) return true;
  return false;
}

bool cellsApart(const std::vector<Cell2>& a, const std::vector<Cell2>& b) {
  for (const Cell2& p : a)
    for (const Cell2& q : b)
      if (std::abs(p.x - q.x) <= 1 && std::abs(p.y - q.y) <= 1) return false;
  return true;
}

void Scene::validate(const ObjectLibrary& lib) const {
  grid.validate();
  std::vector<int> owner(grid.numCells(), -1);
  if (!target.colour.empty())
    throw std::invalid_argument("target.colour: the target has the target's colour");
  checkPlaced(target, lib, grid, "target", &owner, 0);
  // The objects of the target's colour, to keep them apart.
  std::vector<std::vector<Cell2>> target_coloured{target.touchedCells(lib)};
  for (size_t i = 0; i < distractors.size(); ++i) {
    const std::string f = "distractors[" + std::to_string(i) + "]";
    const PlacedObject& d = distractors[i];
    checkPlaced(d, lib, grid, f, &owner, static_cast<int>(i) + 1);
    if (const std::string problem = colourProblem(d.colour); !problem.empty())
      throw std::invalid_argument(f + ".colour: " + problem);
    if (!d.targetColoured()) continue;
    if (sameShape(lib.get(d.object), lib.get(target.object)))
      throw std::invalid_argument(f +
                                  ".colour: a distractor of the target's colour needs another "
                                  "shape than the target's '" +
                                  target.object + "' (a twin would be a second target)");
    const std::vector<Cell2> cells = d.touchedCells(lib);
    for (const auto& other : target_coloured)
      if (!cellsApart(cells, other))
        throw std::invalid_argument(f +
                                    ": touches another object of the target's colour (keep "
                                    "a free cell between them)");
    target_coloured.push_back(cells);
  }
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const std::string f = "obstacles[" + std::to_string(i) + "]";
    if (!grid.contains(obstacles[i])) throw std::invalid_argument(f + ": off the grid");
    if (owner[grid.index(obstacles[i])] >= 0) throw std::invalid_argument(f + ": under an object");
  }
  if (!grid.contains(agent_start)) throw std::invalid_argument("agent_start: off the grid");
}

Grid3D Scene::groundTruth3D(const ObjectLibrary& lib) const {
  Grid3D g(grid.width, grid.height, grid.levels, CellValue::kEmpty);
  for (const Cell3& v : target.voxels(lib)) g.at(v) = CellValue::kObject;
  for (const auto& d : distractors)
    for (const Cell3& v : d.voxels(lib))
      g.at(v) = d.targetColoured() ? CellValue::kObject : CellValue::kOtherObject;
  for (const Cell2& c : obstacles)
    for (int z = 0; z < grid.levels; ++z) g.at(Cell3{c.x, c.y, z}) = CellValue::kBlocked;
  return g;
}

Grid2D Scene::groundTruth2D(const ObjectLibrary& lib) const {
  const Grid3D g3 = groundTruth3D(lib);
  Grid2D g(grid.width, grid.height, CellValue::kEmpty);
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x)
      for (int z = 0; z < grid.levels; ++z) {
        const CellValue v = g3.at(Cell3{x, y, z});
        if (v != CellValue::kEmpty) g.at(Cell2{x, y}) = v;
      }
  return g;
}

std::vector<PlacedObject> enumeratePlacements(const Shape& shape, PlacementSet placement,
                                              const GridSpec& grid,
                                              const std::vector<bool>& occupied) {
  std::vector<PlacedObject> out;
  for (int o : shape.distinctOrientations(placement)) {
    const Orientation& ori = shape.orientation(o);
    if (ori.extent.z > grid.levels) continue;
    for (int y = 0; y + ori.extent.y <= grid.height; ++y)
      for (int x = 0; x + ori.extent.x <= grid.width; ++x) {
        bool free = true;
        for (const Cell3& c : ori.cells)
          if (occupied[grid.index(Cell2{x + c.x, y + c.y})]) {
            free = false;
            break;
          }
        if (free) out.push_back(PlacedObject{shape.name(), o, Cell2{x, y}});
      }
  }
  return out;
}

std::vector<PlacedObject> enumeratePlacements(const Shape& shape, PlacementSet placement,
                                              const GridSpec& grid,
                                              const std::vector<Cell2>& occupied_cells) {
  std::vector<bool> occupied(grid.numCells(), false);
  for (const Cell2& c : occupied_cells)
    if (grid.contains(c)) occupied[grid.index(c)] = true;
  return enumeratePlacements(shape, placement, grid, occupied);
}

bool randomPlacement(const Shape& shape, PlacementSet placement, const GridSpec& grid,
                     const std::vector<bool>& occupied, Rng& rng, PlacedObject* out,
                     const std::function<bool(const PlacedObject&)>& accept) {
  std::vector<PlacedObject> options = enumeratePlacements(shape, placement, grid, occupied);
  if (accept)
    options.erase(std::remove_if(options.begin(), options.end(),
                                 [&](const PlacedObject& p) { return !accept(p); }),
                  options.end());
  if (options.empty()) return false;
  const std::string colour = out->colour;  // the draw gives the pose only
  *out = options[rng.uniformInt(static_cast<uint32_t>(options.size()))];
  out->colour = colour;
  return true;
}

namespace {

void markOccupied(const PlacedObject& p, const ObjectLibrary& lib, const GridSpec& grid,
                  std::vector<bool>* occ) {
  for (const Cell2& c : p.touchedCells(lib))
    if (grid.contains(c)) (*occ)[grid.index(c)] = true;
}

Cell2 readCell(const YAML::Node& n, const std::string& field, const std::string& origin) {
  if (!n.IsSequence() || n.size() != 2) throw ConfigError(origin, field, "expected [x, y]");
  try {
    return Cell2{n[0].as<int>(), n[1].as<int>()};
  } catch (const YAML::Exception&) {
    throw ConfigError(origin, field, "expected two integers");
  }
}

// For a random draw of `p`: when it takes the target's colour, a filter that keeps it apart
// from the objects of that colour placed so far; otherwise none.
std::function<bool(const PlacedObject&)> apartFrom(
    const PlacedObject& p, const std::vector<std::vector<Cell2>>& target_coloured,
    const ObjectLibrary& lib) {
  if (!p.targetColoured()) return {};
  return [&target_coloured, &lib](const PlacedObject& q) {
    const std::vector<Cell2> cells = q.touchedCells(lib);
    for (const auto& other : target_coloured)
      if (!cellsApart(cells, other)) return false;
    return true;
  };
}

// Reads a placed object; `random` draws are deferred to the caller via *is_random (and
// *continuous says whether off the grid).
PlacedObject readPlaced(const YAML::Node& n, const ObjectLibrary& lib, const std::string& field,
                        const std::string& origin, bool* is_random, bool* continuous,
                        PlacementSet* placement) {
  checkKeys(
      n, {"object", "placement", "x", "y", "cx", "cy", "yaw_deg", "random", "continuous", "colour"},
      field, origin);
  PlacedObject p;
  readField(n, "object", field, origin, &p.object);
  readField(n, "colour", field, origin, &p.colour);
  if (const std::string problem = colourProblem(p.colour); !problem.empty())
    throw ConfigError(origin, field + ".colour", problem);
  if (p.object.empty()) throw ConfigError(origin, field + ".object", "missing");
  if (!lib.contains(p.object))
    throw ConfigError(origin, field + ".object", "unknown object '" + p.object + "'");
  bool random = false;
  readField(n, "random", field, origin, &random);
  *is_random = random;
  *continuous = false;
  readField(n, "continuous", field, origin, continuous);
  if (*continuous && !random)
    throw ConfigError(origin, field + ".continuous", "needs random: true (or give cx, cy)");
  std::string placement_name = random ? "any" : "flat";
  readField(n, "placement", field, origin, &placement_name);
  try {
    *placement = placementSetFromString(placement_name);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(origin, field + ".placement", e.what());
  }
  if (random) {
    for (const char* k : {"x", "y", "cx", "cy", "yaw_deg"})
      if (n[k]) throw ConfigError(origin, field + "." + k, "not with random: true");
    return p;
  }
  if (*placement == PlacementSet::kAny)
    throw ConfigError(origin, field + ".placement", "'any' needs random: true");
  const Placement rest = *placement == PlacementSet::kFlat ? Placement::kFlat : Placement::kUpright;
  const bool on_grid = n["x"] || n["y"];
  const bool off_grid = n["cx"] || n["cy"];
  if (on_grid && off_grid) throw ConfigError(origin, field, "give x, y or cx, cy, not both");
  if (off_grid) {
    if (!n["cx"] || !n["cy"]) throw ConfigError(origin, field, "needs both cx and cy");
    OffGridPose pose;
    double yaw_deg = 0.0;
    readField(n, "cx", field, origin, &pose.cx);
    readField(n, "cy", field, origin, &pose.cy);
    readField(n, "yaw_deg", field, origin, &yaw_deg);
    if (!std::isfinite(yaw_deg) || std::abs(yaw_deg) > 3600.0)
      throw ConfigError(origin, field + ".yaw_deg", "must be a finite angle in degrees");
    pose.yaw_rad = yaw_deg * M_PI / 180.0;
    try {
      return placeOffGrid(p.object, rest, pose, lib);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(origin, field, e.what());
    }
  }
  double yaw_deg = 0.0;
  readField(n, "yaw_deg", field, origin, &yaw_deg);
  if (!(yaw_deg == 0.0 || yaw_deg == 90.0 || yaw_deg == 180.0 || yaw_deg == 270.0))
    throw ConfigError(origin, field + ".yaw_deg",
                      "must be 0, 90, 180 or 270 with x, y (any angle with cx, cy)");
  if (!on_grid) throw ConfigError(origin, field, "needs x and y, or cx and cy (or random: true)");
  if (!n["x"] || !n["y"]) throw ConfigError(origin, field, "needs both x and y");
  readField(n, "x", field, origin, &p.anchor.x);
  readField(n, "y", field, origin, &p.anchor.y);
  p.orientation = (rest == Placement::kFlat ? 0 : 4) + static_cast<int>(yaw_deg) / 90;
  return p;
}

}  // namespace

Scene loadSceneString(const std::string& yaml, const ObjectLibrary& lib,
                      const std::string& origin) {
  const YAML::Node root = parseYamlString(yaml, origin);
  checkKeys(root, {"grid", "seed", "target", "distractors", "obstacles", "agent_start"}, "",
            origin);
  Scene s;
  if (root["grid"]) {
    const YAML::Node g = root["grid"];
    checkKeys(g, {"width", "height", "levels", "cell_size_m"}, "grid", origin);
    readField(g, "width", "grid", origin, &s.grid.width);
    readField(g, "height", "grid", origin, &s.grid.height);
    readField(g, "levels", "grid", origin, &s.grid.levels);
    readField(g, "cell_size_m", "grid", origin, &s.grid.cell_size_m);
    try {
      s.grid.validate();
    } catch (const std::invalid_argument& e) {
      throw ConfigError(origin, "grid", e.what());
    }
  }
  readField(root, "seed", "", origin, &s.seed);
  Rng rng(s.seed);
  std::vector<bool> occupied(s.grid.numCells(), false);
  if (root["obstacles"]) {
    const YAML::Node o = root["obstacles"];
    if (!o.IsSequence()) throw ConfigError(origin, "obstacles", "expected a list of [x, y]");
    for (size_t i = 0; i < o.size(); ++i) {
      const std::string f = "obstacles[" + std::to_string(i) + "]";
      const Cell2 c = readCell(o[i], f, origin);
      if (!s.grid.contains(c)) throw ConfigError(origin, f, "off the grid");
      s.obstacles.push_back(c);
      occupied[s.grid.index(c)] = true;
    }
  }
  if (root["agent_start"]) s.agent_start = readCell(root["agent_start"], "agent_start", origin);

  std::vector<std::vector<Cell2>> target_coloured;  // the cells of each such object so far
  const YAML::Node target_node = root["target"];
  auto place = [&](const YAML::Node& n, const std::string& field) {
    bool random = false, continuous = false;
    PlacementSet placement = PlacementSet::kFlat;
    PlacedObject p = readPlaced(n, lib, field, origin, &random, &continuous, &placement);
    const Shape& shape = lib.get(p.object);
    const auto apart = apartFrom(p, target_coloured, lib);
    if (random &&
        !(continuous ? randomOffGridPlacement(shape, placement, s.grid, occupied, rng, lib, &p,
                                              2000, apart)
                     : randomPlacement(shape, placement, s.grid, occupied, rng, &p, apart)))
      throw ConfigError(origin, field, "no free pose on the grid for '" + p.object + "'");
    if (p.targetColoured()) target_coloured.push_back(p.touchedCells(lib));
    if (!random) {
      bool inside = !p.off_grid || p.withinGrid(lib, s.grid);
      if (inside)
        for (const Cell3& v : p.voxels(lib)) inside = inside && s.grid.contains(v);
      if (!inside) throw ConfigError(origin, field, "the object leaves the grid");
    }
    markOccupied(p, lib, s.grid, &occupied);
    return p;
  };
  if (!target_node) throw ConfigError(origin, "target", "missing");
  s.target = place(target_node, "target");
  target_coloured.push_back(s.target.touchedCells(lib));
  if (root["distractors"]) {
    const YAML::Node d = root["distractors"];
    if (!d.IsSequence()) throw ConfigError(origin, "distractors", "expected a list");
    for (size_t i = 0; i < d.size(); ++i)
      s.distractors.push_back(place(d[i], "distractors[" + std::to_string(i) + "]"));
  }
  try {
    s.validate(lib);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(origin, "scene", e.what());
  }
  return s;
}

Scene loadSceneFile(const std::string& path, const ObjectLibrary& lib) {
  const YAML::Node root = parseYamlFile(path);  // for the file error
  return loadSceneString(YAML::Dump(root), lib, path);
}

Scene randomScene(const RandomSceneSpec& spec, const ObjectLibrary& lib, uint64_t seed) {
  Scene s;
  s.grid = spec.grid;
  s.seed = seed;
  s.agent_start = spec.agent_start;
  Rng rng(seed);
  std::vector<bool> occupied(s.grid.numCells(), false);
  for (int i = 0; i < spec.num_obstacles; ++i) {
    for (int tries = 0; tries < 100; ++tries) {
      const Cell2 c{static_cast<int>(rng.uniformInt(s.grid.width)),
                    static_cast<int>(rng.uniformInt(s.grid.height))};
      if (occupied[s.grid.index(c)] || c == s.agent_start) continue;
      occupied[s.grid.index(c)] = true;
      s.obstacles.push_back(c);
      break;
    }
  }
  // One draw of a pose, on or off the grid as the spec says.
  auto draw = [&](const Shape& shape, PlacementSet placement, PlacedObject* out,
                  const std::function<bool(const PlacedObject&)>& accept) {
    return spec.continuous ? randomOffGridPlacement(shape, placement, s.grid, occupied, rng, lib,
                                                    out, 2000, accept)
                           : randomPlacement(shape, placement, s.grid, occupied, rng, out, accept);
  };
  if (!draw(lib.get(spec.object), spec.placement, &s.target, {}))
    throw std::runtime_error("random scene: no free pose for '" + spec.object + "'");
  markOccupied(s.target, lib, s.grid, &occupied);
  // Occluders: within two cells (Chebyshev) of the target's footprint, never on it.
  const std::vector<Cell2> footprint = s.target.touchedCells(lib);
  auto nearTarget = [&](const Cell2& c) {
    int best = 1 << 30;
    for (const Cell2& f : footprint)
      best = std::min(best, std::max(std::abs(f.x - c.x), std::abs(f.y - c.y)));
    return best >= 1 && best <= 2;
  };
  const std::vector<std::string> names = lib.names();
  for (int k = 0; k < spec.num_occluders; ++k) {
    if (rng.bernoulli(0.5)) {
      std::vector<Cell2> free;
      for (int y = 0; y < s.grid.height; ++y)
        for (int x = 0; x < s.grid.width; ++x) {
          const Cell2 c{x, y};
          if (!occupied[s.grid.index(c)] && nearTarget(c) && c != s.agent_start) free.push_back(c);
        }
      if (free.empty()) continue;
      const Cell2 c = free[rng.uniformInt(static_cast<uint32_t>(free.size()))];
      occupied[s.grid.index(c)] = true;
      s.obstacles.push_back(c);
    } else {
      const Shape& shape = lib.get(names[rng.uniformInt(static_cast<uint32_t>(names.size()))]);
      const auto close = [&](const PlacedObject& p) {
        for (const Cell2& c : p.footprint(lib))
          if (nearTarget(c)) return true;
        return false;
      };
      PlacedObject d;
      if (!draw(shape, PlacementSet::kUpright, &d, close)) continue;
      markOccupied(d, lib, s.grid, &occupied);
      s.distractors.push_back(d);
    }
  }
  if (!spec.distractor_colours.empty() &&
      spec.distractor_colours.size() != spec.distractor_objects.size())
    throw std::invalid_argument("random scene: one colour per distractor, or none");
  std::vector<std::vector<Cell2>> target_coloured{s.target.touchedCells(lib)};
  for (const auto& d : s.distractors)
    if (d.targetColoured()) target_coloured.push_back(d.touchedCells(lib));
  for (size_t i = 0; i < spec.distractor_objects.size(); ++i) {
    const std::string& name = spec.distractor_objects[i];
    PlacedObject d;
    d.colour = spec.distractor_colours.empty() ? "" : spec.distractor_colours[i];
    if (!draw(lib.get(name), PlacementSet::kAny, &d, apartFrom(d, target_coloured, lib)))
      throw std::runtime_error("random scene: no free pose for distractor '" + name + "'");
    markOccupied(d, lib, s.grid, &occupied);
    if (d.targetColoured()) target_coloured.push_back(d.touchedCells(lib));
    s.distractors.push_back(d);
  }
  s.validate(lib);
  return s;
}

}  // namespace ape
