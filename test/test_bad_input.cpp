// What the loaders refuse, each naming the file: files that are not regular, too large or
// empty.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>
#include <functional>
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
    for (const auto& [path, kind] : cases) {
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

}  // namespace
}  // namespace ape
