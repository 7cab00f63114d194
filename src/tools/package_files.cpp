#include "package_files.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace ape {

namespace {

namespace fs = std::filesystem;

const char kPackage[] = "active_pose_estimation";

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string part; std::getline(in, part, separator);)
    if (!part.empty()) out.push_back(part);
  return out;
}

bool isPackage(const fs::path& dir) {
  std::ifstream in(dir / "package.xml");
  if (!in) return false;
  std::stringstream xml;
  xml << in.rdbuf();
  return xml.str().find(std::string("<name>") + kPackage + "</name>") != std::string::npos;
}

// The directory itself, then the package inside it.
void addWithChild(const fs::path& dir, std::vector<fs::path>* out) {
  out->push_back(dir);
  out->push_back(dir / kPackage);
}

}  // namespace

std::string packageDirectory() {
  if (const char* given = std::getenv("APE_PACKAGE_DIR"); given && *given) return given;
  std::vector<fs::path> candidates;
  const char* ros = std::getenv("ROS_PACKAGE_PATH");
  for (const std::string& entry : split(ros ? ros : "", ':')) addWithChild(entry, &candidates);
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  fs::path prefix;
  if (!ec) {
    prefix = program.parent_path().parent_path().parent_path();  // <prefix>/lib/<package>/
    candidates.push_back(prefix / "share" / kPackage);
    std::ifstream spaces(prefix / ".catkin");
    std::string listed;
    std::getline(spaces, listed);
    for (const std::string& source : split(listed, ';')) addWithChild(source, &candidates);
  }
  for (const fs::path& c : candidates)
    if (isPackage(c)) return c.string();
  throw std::runtime_error(std::string("the package ") + kPackage +
                           " is neither on ROS_PACKAGE_PATH ('" + (ros ? ros : "") +
                           "') nor next to this program (" +
                           (prefix.empty() ? "unknown" : prefix.string()) +
                           "): source the workspace's setup.bash or set APE_PACKAGE_DIR");
}

std::string packageFile(const std::string& relative, const std::string& option) {
  const std::string context = (option.empty() ? "" : option + ": not given, and ") +
                              "the package's " + relative + " cannot be found: ";
  std::string dir;
  try {
    dir = packageDirectory();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(context + e.what());
  }
  const std::string path = dir + "/" + relative;
  if (!fs::exists(path)) throw std::runtime_error(context + dir + " has none");
  return path;
}

}  // namespace ape
