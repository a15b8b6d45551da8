#pragma once
// One writer per run folder. A RunLock is a kernel advisory lock (flock) on FOLDER/.rods.lock,
// held for the life of the object and released by the kernel however the process ends (exit,
// crash, kill -9), so a requeued or restarted job never finds a stale lock. The file also records
// who holds it (pid, command, since when) for the refusal message of a second process.
#include <string>

#include "scene_config.hpp"

namespace rods {

// Another process holds the folder: exit status 2, nothing touched.
struct FolderBusy : ConfigError {
  using ConfigError::ConfigError;
};

class RunLock {
 public:
  RunLock() = default;
  // Locks `folder` (which must exist) for `what` ("deposit", "resume", ...); throws FolderBusy
  // naming the holder when another process has it, std::runtime_error when it cannot be created.
  RunLock(const std::string& folder, const std::string& what);
  RunLock(RunLock&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)) { o.fd_ = -1; }
  RunLock& operator=(RunLock&& o) noexcept;
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  ~RunLock() { release(); }
  void release();
  bool held() const { return fd_ >= 0; }
  // The lock file's name inside a folder.
  static constexpr const char* kFileName = ".rods.lock";

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace rods
