#include "active_pose_estimation/core/yaml_util.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace ape {

void checkKeys(const YAML::Node& node, const std::set<std::string>& allowed,
               const std::string& path, const std::string& origin) {
  if (!node.IsMap()) throw ConfigError(origin, path.empty() ? "<root>" : path, "expected a map");
  for (const auto& kv : node) {
    // A key that is a list, a map or null ("{[a, b]: 1}", "? : 1") is no name: as<std::string>()
    // would throw YAML's own exception, which names no field.
    if (!kv.first.IsScalar())
      throw ConfigError(origin, path.empty() ? "<root>" : path,
                        "a key must be a name, not a list, a map or null");
    const std::string key = kv.first.Scalar();
    if (!allowed.count(key)) {
      std::string known;
      for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
      throw ConfigError(origin, path.empty() ? key : path + "." + key,
                        "unknown key (known: " + known + ")");
    }
  }
}

YAML::Node parseYamlString(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin, "line " + std::to_string(e.mark.line + 1), "invalid YAML: " + e.msg);
  }
  // Said here, not as "expected a map" by each loader: a truncated or wrong file is the likely
  // cause, and the loaders would name a field that is not the problem.
  if (root.IsNull())
    throw ConfigError(origin, "<file>", "empty: it holds no YAML (only blanks or comments)");
  return root;
}

namespace {

// Why a file of this mode is not read, or empty for a regular file.
std::string notRegular(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

void checkFile(const struct stat& st, const std::string& path) {
  const std::string kind = notRegular(st.st_mode);
  if (!kind.empty()) throw ConfigError(path, "<file>", "not a regular file (" + kind + ")");
  if (st.st_size > kMaxYamlFileBytes) {
    throw ConfigError(path, "<file>",
                      "too large: " + std::to_string(st.st_size) + " bytes (at most " +
                          std::to_string(kMaxYamlFileBytes) + ")");
  }
}

}  // namespace

YAML::Node parseYamlFile(const std::string& path) {
  auto fail = [&](const std::string& what) {
    throw ConfigError(path, "<file>", what + ": " + std::strerror(errno));
  };
  // stat() before open(): opening some devices already does something. fstat() after it, as
  // the path may have been replaced in between; O_NONBLOCK so that a FIFO cannot block.
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) fail("cannot open");
  checkFile(st, path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail("cannot open");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0) fail("cannot read");
  checkFile(st, path);
  // At most one byte more than the limit: a file that grew after fstat() is refused too.
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("cannot read");
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
    if (static_cast<int64_t>(text.size()) > kMaxYamlFileBytes) {
      throw ConfigError(path, "<file>",
                        "too large: more than " + std::to_string(kMaxYamlFileBytes) + " bytes");
    }
  }
  return parseYamlString(text, path);
}

std::string resolveShippedFile(const std::string& name_or_path, const std::string& package_dir,
                               const std::string& folder, const std::string& what,
                               const std::string& kind) {
  auto readable = [](const std::string& path) { return std::ifstream(path).good(); };
  if (name_or_path.empty()) throw std::invalid_argument(what + ": empty (give a path or a name)");
  if (readable(name_or_path)) return name_or_path;
  if (name_or_path.find('/') != std::string::npos)
    throw std::invalid_argument(what + ": cannot read '" + name_or_path + "'");
  std::string file = name_or_path;
  if (file.size() < 5 || file.compare(file.size() - 5, 5, ".yaml") != 0) file += ".yaml";
  const std::string dir = package_dir + "/config/" + folder + "/";
  if (readable(dir + file)) return dir + file;
  throw std::invalid_argument(what + ": '" + name_or_path + "' is neither a readable file nor " +
                              kind + " in " + dir);
}

}  // namespace ape
