// A fresh directory for a test's files, removed with them when the test ends.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace ape {
namespace testing {

class TempDir {
 public:
  TempDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/ape_test_XXXXXX";
    if (!mkdtemp(&pattern[0])) throw std::runtime_error("TempDir: mkdtemp failed");
    root_ = pattern;
  }
  ~TempDir() {
    for (const std::string& f : files_) std::remove(f.c_str());
    rmdir(root_.c_str());
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& root() const { return root_; }
  // The path of `name` in the directory (removed at the end, whatever the test put there).
  std::string file(const std::string& name) {
    files_.push_back(root_ + "/" + name);
    return files_.back();
  }

 private:
  std::string root_;
  std::vector<std::string> files_;
};

}  // namespace testing
}  // namespace ape
