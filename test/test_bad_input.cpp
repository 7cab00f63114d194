// What the loaders and the validators refuse, each naming the file and the field: files that
// are not regular, too large or empty, and numbers that are NaN, infinite, zero or negative
// where they mean nothing.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/core/yaml_util.h"
#include "temp_dir.h"

namespace ape {
namespace {

const std::string kConfig = std::string(APE_SOURCE_DIR) + "/config";
const double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The message of what `f` throws; "no error" when it throws nothing.
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The three loaders of YAML files.
struct Loader {
  const char* name;
  std::function<void(const std::string&)> load;
};
std::vector<Loader> loaders() {
  static const ObjectLibrary lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  return {{"objects", [](const std::string& p) { ObjectLibrary::loadFile(p); }},
          {"scene", [](const std::string& p) { loadSceneFile(p, lib); }},
          {"configuration", [](const std::string& p) { loadConfigurationFile(p); }}};
}

TEST(BadInput, LoadersRefuseWhatIsNotARegularFile) {
  testing::TempDir dir;
  const std::string fifo = dir.file("pipe.yaml");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // Read as a file, the FIFO would wait for a writer for ever and /dev/zero never end.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {fifo, "a FIFO"}, {"/dev/zero", "a character device"}, {dir.root(), "a directory"}};
  for (const Loader& l : loaders()) {
    for (const auto& c : cases) {
      // Not a structured binding: clang 14 (the sanitizer build) cannot capture one.
      const std::string &path = c.first, &kind = c.second;
      const std::string e = errorOf([&] { l.load(path); });
      EXPECT_TRUE(contains(e, path + ": <file>: not a regular file (" + kind + ")"))
          << l.name << ": " << e;
    }
  }
}

TEST(BadInput, LoadersRefuseFilesAboveTheSizeLimit) {
  testing::TempDir dir;
  // A valid object library padded with a comment to `bytes`: only the size can refuse it.
  auto padded = [](int64_t bytes) {
    std::string s = "objects:\n  - {name: I, glyph: ['#']}\n#";
    s.append(static_cast<size_t>(bytes) - s.size() - 1, 'x');
    return s + "\n";
  };
  const std::string at_limit = dir.file("at_limit.yaml");
  const std::string above = dir.file("above.yaml");
  writeFile(at_limit, padded(kMaxYamlFileBytes));
  writeFile(above, padded(kMaxYamlFileBytes + 1));
  EXPECT_EQ(errorOf([&] { ObjectLibrary::loadFile(at_limit); }), "no error");
  for (const Loader& l : loaders()) {
    const std::string e = errorOf([&] { l.load(above); });
    EXPECT_TRUE(contains(e, above + ": <file>: too large: 1048577 bytes (at most 1048576)"))
        << l.name << ": " << e;
  }
}

TEST(BadInput, LoadersRefuseAFileWithoutYaml) {
  testing::TempDir dir;
  const std::string empty = dir.file("empty.yaml");
  const std::string comments = dir.file("comments.yaml");
  writeFile(empty, "");
  writeFile(comments, "# nothing but a comment\n\n");
  for (const Loader& l : loaders()) {
    for (const std::string& path : {empty, comments}) {
      const std::string e = errorOf([&] { l.load(path); });
      EXPECT_TRUE(contains(e, path + ": <file>: empty")) << l.name << ": " << e;
    }
  }
}

TEST(BadInput, TheConfigurationRefusesMeaninglessNumbersNamingTheField) {
  // {file text, the field its error must name}
  const std::vector<std::pair<std::string, std::string>> cases = {
      // Today's hang: an infinite time budget, with nothing else to stop the planner.
      {"search: {planner: {time_budget_ms: .inf, num_simulations: 0}}",
       "search.planner.time_budget_ms"},
      {"search: {planner: {time_budget_ms: .nan}}", "search.planner.time_budget_ms"},
      {"pose: {planner: {time_budget_ms: -5}}", "pose.planner.time_budget_ms"},
      {"search: {planner: {num_simulations: 0, time_budget_ms: 10}}",
       "search.planner.num_simulations"},
      {"search: {planner: {num_simulations: -3}}", "search.planner.num_simulations"},
      {"pose: {planner: {num_particles: 0}}", "pose.planner.num_particles"},
      {"search: {planner: {max_depth: 0}}", "search.planner.max_depth"},
      {"search: {planner: {exploration_constant: .inf}}", "search.planner.exploration_constant"},
      {"search: {planner: {exploration_constant: -1}}", "search.planner.exploration_constant"},
      {"pose: {planner: {discount: .nan}}", "pose.planner.discount"},
      {"pose: {planner: {discount: 0}}", "pose.planner.discount"},
      {"search: {planner: {reinvigoration_fraction: .nan}}",
       "search.planner.reinvigoration_fraction"},
      {"search: {planner: {reinvigoration_log_ratio: -.inf}}",
       "search.planner.reinvigoration_log_ratio"},
      {"grid: {cell_size_m: .inf}", "grid.cell_size_m"},
      {"grid: {cell_size_m: 0}", "grid.cell_size_m"},
      {"grid: {cell_size_m: -0.02}", "grid.cell_size_m"},
      {"grid: {width: 0}", "grid.width"},
      {"grid: {levels: -1}", "grid.levels"},
      {"camera: {height_m: .nan}", "camera.height_m"},
      {"camera: {height_m: 0}", "camera.height_m"},
      {"camera: {fov_x_deg: .inf}", "camera.fov_x_deg"},
      {"camera: {fov_x_deg: 0}", "camera.fov_x_deg"},
      {"camera: {width_px: 0}", "camera.width_px"},
      {"search: {share_margin: -0.1}", "search.share_margin"},
      {"search: {share_margin: .nan}", "search.share_margin"},
      {"search: {share_margin: 0.5}", "search.share_margin"},
      {"camera: {tilt_deg: .nan}", "camera.tilt_deg"},
      {"camera: {tilt_deg: -1}", "camera.tilt_deg"},
      {"camera: {tilt_deg: 46}", "camera.tilt_deg"},
      {"camera: {yaw_deg: .inf}", "camera.yaw_deg"},
      {"camera: {yaw_deg: 360}", "camera.yaw_deg"},
      {"camera: {tilt_deg: 45, fov_x_deg: 120}", "camera"},
      {"error: {cell_flip_probability: .nan}", "error.cell_flip_probability"},
      {"error: {cell_flip_probability: -0.1}", "error.cell_flip_probability"},
      {"error: {num_classes: 0}", "error.num_classes"},
      {"search: {rewards: {frontier: .inf}}", "search.rewards.frontier"},
      {"pose: {rewards: {terminal: -.inf}}", "pose.rewards.terminal"},
      {"search: {rollout_greedy_probability: .nan}", "search.rollout_greedy_probability"},
      {"search: {terminal_belief_share: 0}", "search.terminal_belief_share"},
      {"pose: {settle_views: -1}", "pose.settle_views"},
      {"search: {settle_views: 2.5}", "search.settle_views"},
      {"pose: {terminal_confirmations: 0}", "pose.terminal_confirmations"},
      {"search: {max_steps: 0}", "search.max_steps"},
      {"pose: {max_steps: -1}", "pose.max_steps"},
      {"perception: {colours: {target_hue_deg: .nan}}", "perception.colours.target_hue_deg"},
      {"perception: {colours: {min_saturation: 0}}", "perception.colours.min_saturation"},
      {"perception: {grid: {min_pixels_per_cell: 0}}", "perception.grid.min_pixels_per_cell"},
      {"perception: {voxels: {edge_margin_m: .inf}}", "perception.voxels.edge_margin_m"},
      {"perception: {voxels: {min_points_per_voxel: 0}}",
       "perception.voxels.min_points_per_voxel"},
      {"perception: {voxels: {min_face_area_px: -1}}", "perception.voxels.min_face_area_px"},
      {"perception: {voxels: {min_depth_m: .nan}}", "perception.voxels.min_depth_m"},
      {"perception: {voxels: {max_depth_m: -0.1}}", "perception.voxels.max_depth_m"},
      {"perception: {voxels: {min_depth_m: 0.3, max_depth_m: 0.2}}",
       "perception.voxels.max_depth_m"},
      {"perception: {voxels: {stereo_baseline_m: .inf}}", "perception.voxels.stereo_baseline_m"},
      {"perception: {icp: {max_correspondence_m: .inf}}", "perception.icp.max_correspondence_m"},
      {"perception: {icp: {downsample_leaf_m: -0.001}}", "perception.icp.downsample_leaf_m"},
      {"perception: {icp: {max_iterations: 0}}", "perception.icp.max_iterations"},
      {"perception: {icp: {max_correction_deg: .nan}}", "perception.icp.max_correction_deg"},
      {"perception: {icp: {basin_deg: 200}}", "perception.icp.basin_deg"},
      {"perception: {icp: {basin_m: -1}}", "perception.icp.basin_m"},
      {"perception: {icp: {start_step_deg: 0}}", "perception.icp.start_step_deg"},
      {"perception: {icp: {planar: maybe}}", "perception.icp.planar"},
      {"perception: {icp: {min_point_height_m: -0.001}}", "perception.icp.min_point_height_m"},
  };
  for (const auto& c : cases) {
    const std::string &yaml = c.first, &field = c.second;  // clang 14 captures no bindings
    const std::string e = errorOf([&] { loadConfigurationString(yaml, "test.yaml"); });
    EXPECT_TRUE(contains(e, "test.yaml: " + field + ": ")) << yaml << "\n  -> " << e;
  }
}

TEST(BadInput, AScenesNumbersAreCheckedToo) {
  const ObjectLibrary lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  const std::string target = "target: {object: L, placement: flat, x: 3, y: 4, yaw_deg: 0}\n";
  const std::string e =
      errorOf([&] { loadSceneString("grid: {cell_size_m: .nan}\n" + target, lib, "s.yaml"); });
  EXPECT_TRUE(contains(e, "s.yaml: grid.cell_size_m: must be a finite number")) << e;
  const std::string neg = errorOf([&] { loadSceneString("seed: -5\n" + target, lib, "s.yaml"); });
  EXPECT_TRUE(contains(neg, "s.yaml: seed: ")) << neg;
}

// Values that do not come through YAML (programs, node parameters) meet the same checks.
TEST(BadInput, ValidateRefusesInfinitiesWhereverTheyComeFrom) {
  auto planner = [](const std::function<void(pomcp::PlannerOptions*)>& set) {
    pomcp::PlannerOptions o;
    set(&o);
    return errorOf([&] { o.validate(); });
  };
  EXPECT_TRUE(contains(planner([](auto* o) { o->time_budget_ms = kInf; }),
                       "planner.time_budget_ms: "));
  EXPECT_TRUE(contains(planner([](auto* o) { o->time_budget_ms = kNaN; }),
                       "planner.time_budget_ms: "));
  EXPECT_TRUE(contains(planner([](auto* o) { o->exploration_constant = kInf; }),
                       "planner.exploration_constant: "));
  EXPECT_TRUE(contains(planner([](auto* o) { o->reinvigoration_log_ratio = -kInf; }),
                       "planner.reinvigoration_log_ratio: "));
  EXPECT_EQ(planner([](auto* o) { o->time_budget_ms = 5.0; }), "no error");

  auto configuration = [](const std::function<void(Configuration*)>& set) {
    Configuration c;
    set(&c);
    return errorOf([&] { c.validate(); });
  };
  EXPECT_TRUE(contains(configuration([](Configuration* c) { c->search.rewards.frontier = kInf; }),
                       "search.rewards.frontier: "));
  EXPECT_TRUE(contains(
      configuration([](Configuration* c) { c->shared.grid.cell_size_m = kInf; }),
      "grid.cell_size_m: "));
  EXPECT_TRUE(contains(configuration([](Configuration* c) {
                         // 50000^2 * 5 voxels overflow an int
                         c->shared.grid.width = c->shared.grid.height = 50000;
                       }),
                       "grid: width * height * levels"));
  EXPECT_TRUE(contains(
      configuration([](Configuration* c) { c->shared.visibility.min_border_px = kNaN; }),
      "perception.voxels.min_border_px: "));
  EXPECT_TRUE(contains(
      configuration([](Configuration* c) { c->perception.icp.downsample_leaf_m = kInf; }),
      "perception.icp.downsample_leaf_m: "));
  EXPECT_EQ(configuration([](Configuration*) {}), "no error");
}

TEST(BadInput, OverridesNameTheOptionAsTheCommandLineSpellsIt) {
  auto applied = [](const std::function<void(ConfigOverrides*)>& set, const std::string& prefix) {
    ConfigOverrides o;
    set(&o);
    Configuration c;
    return errorOf([&] { o.applyTo(&c, prefix); });
  };
  auto nan_budget = [](ConfigOverrides* o) { o->time_budget_ms = kNaN; };
  EXPECT_TRUE(contains(applied(nan_budget, "--"), "--time-budget-ms: "));
  EXPECT_TRUE(contains(applied(nan_budget, "~"), "~time_budget_ms: "));
  EXPECT_TRUE(contains(applied([](ConfigOverrides* o) { o->time_budget_ms = kInf; }, "--"),
                       "--time-budget-ms: "));
  EXPECT_TRUE(
      contains(applied([](ConfigOverrides* o) { o->num_simulations = -3; }, "--"), "--n-sim: "));
  EXPECT_TRUE(
      contains(applied([](ConfigOverrides* o) { o->num_particles = 0; }, "--"), "--particles: "));
  EXPECT_TRUE(contains(applied([](ConfigOverrides* o) { o->pose_placement = "sideways"; }, "--"),
                       "--pose-placement: "));
}

// Found by fuzz_objects (test/fuzz/): a key that is a list, a map or null made checkKeys()
// throw yaml-cpp's TypedBadConversion, which names no file and no field.
TEST(BadInput, AKeyThatIsNoNameIsRefusedNamingTheSection) {
  const ObjectLibrary lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  const std::vector<std::pair<const char*, std::function<void(const std::string&)>>> load = {
      {"objects", [](const std::string& t) { ObjectLibrary::loadString(t, "t.yaml"); }},
      {"scene", [&](const std::string& t) { loadSceneString(t, lib, "t.yaml"); }},
      {"configuration", [](const std::string& t) { loadConfigurationString(t, "t.yaml"); }}};
  for (const auto& loader : load) {
    const char* name = loader.first;
    const auto& f = loader.second;
    for (const char* text : {"{[a, b]: 1}\n", "{{a: 1}: 2}\n", "? \n: 1\n"}) {
      const std::string e = errorOf([&] { f(text); });
      EXPECT_TRUE(contains(e, "t.yaml: <root>: a key must be a name")) << name << ": " << e;
    }
  }
  const std::string nested =
      errorOf([] { loadConfigurationString("search:\n  {[x]: 1}\n", "t.yaml"); });
  EXPECT_TRUE(contains(nested, "t.yaml: search: a key must be a name")) << nested;
  const std::string object =
      errorOf([] { ObjectLibrary::loadString("objects:\n  - {[name]: X}\n", "t.yaml"); });
  EXPECT_TRUE(contains(object, "t.yaml: objects[0]: a key must be a name")) << object;
}

}  // namespace
}  // namespace ape
