#pragma once
// A scratch folder for one test, unique to this process: two test runs on one machine (a developer
// and CI, or two build trees) must not write into each other's folders.
#include <filesystem>
#include <string>

#include <unistd.h>

namespace rods::test {

inline std::filesystem::path scratchDir(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
}

}  // namespace rods::test
