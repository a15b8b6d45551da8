#include "durable_file.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace rods {

std::string parentFolder(const std::string& path) {
  std::filesystem::path p = std::filesystem::path(path).parent_path();
  if (p.empty()) p = ".";
  return p.string();
}

std::string megabytes(std::uint64_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f MB", double(bytes) / 1e6);
  return b;
}

std::uint64_t freeSpace(const std::string& folder) {
  struct statvfs fs {};
  if (::statvfs(folder.c_str(), &fs) != 0) return UINT64_MAX;
  return std::uint64_t(fs.f_bavail) * std::uint64_t(fs.f_frsize);
}

std::uint64_t fileSizeLimit() {
  struct rlimit lim {};
  if (::getrlimit(RLIMIT_FSIZE, &lim) != 0 || lim.rlim_cur == RLIM_INFINITY) return UINT64_MAX;
  return lim.rlim_cur;
}

void requireRoom(const std::string& folder, std::uint64_t bytes, const std::string& what) {
  const std::uint64_t needed = bytes + bytes / 20 + 262144;
  const std::uint64_t limit = fileSizeLimit();
  if (needed > limit)
    throw NoSpace(what + " needs about " + megabytes(needed) + ", more than this process's file size limit "
                  "(ulimit -f) of " + megabytes(limit) + "; nothing was changed");
  const std::uint64_t free = freeSpace(folder);  // UINT64_MAX: cannot tell (the writes are checked)
  if (needed > free)
    throw NoSpace("no space left on device for " + what + ": needs about " + megabytes(needed) + ", " + folder +
                  " has " + megabytes(free) + " free; nothing was changed (free some space and run the same "
                  "command again)");
}

void syncFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open '" + path + "' to sync it: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw std::runtime_error("fsync of '" + path + "' failed: " + std::strerror(err));
}

void syncFolder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open folder '" + folder + "' to sync it: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw std::runtime_error("fsync of folder '" + folder + "' failed: " + std::strerror(err));
}

void replaceWith(const std::string& fresh, const std::string& target) {
  syncFile(fresh);
  if (std::rename(fresh.c_str(), target.c_str()) != 0)
    throw std::runtime_error("cannot rename '" + fresh + "' to '" + target + "': " + std::strerror(errno));
  try {
    syncFolder(parentFolder(target));
  } catch (const std::exception& e) {
    // The new file is in place and complete; only the rename's durability across a power cut is
    // in doubt, which is no reason to call the write failed.
    std::fprintf(stderr, "rods: warning: %s is in place, but %s\n", target.c_str(), e.what());
  }
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + tmp + "': " + std::strerror(errno));
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int err = errno;
  if (std::fclose(f) != 0 || !wrote) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + std::strerror(wrote ? errno : err));
  }
  try {
    replaceWith(tmp, path);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

}  // namespace rods
