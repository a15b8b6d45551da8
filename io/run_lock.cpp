#include "run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace rods {

namespace {

std::string readAll(int fd) {
  std::string s;
  char buf[512];
  ssize_t n;
  if (::lseek(fd, 0, SEEK_SET) < 0) return s;
  while ((n = ::read(fd, buf, sizeof buf)) > 0 && s.size() < 4096) s.append(buf, static_cast<std::size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == '\0')) s.pop_back();
  return s;
}

std::string commandOfThisProcess() {
  std::string cmd;
  const int fd = ::open("/proc/self/cmdline", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return cmd;
  cmd = readAll(fd);
  ::close(fd);
  for (char& c : cmd)
    if (c == '\0') c = ' ';
  return cmd.size() > 300 ? cmd.substr(0, 300) + "..." : cmd;
}

}  // namespace

RunLock::RunLock(const std::string& folder, const std::string& what) : path_(folder + "/" + kFileName) {
  // O_CLOEXEC: child processes (a campaign's runs) must not inherit the parent's lock.
  const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error("cannot create the lock file " + path_ + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = readAll(fd);
    ::close(fd);
    if (err != EWOULDBLOCK)
      throw std::runtime_error("cannot lock " + path_ + ": " + std::strerror(err));
    throw FolderBusy("'" + folder + "' is in use by another rods process (" +
                     (holder.empty() ? std::string("holder unknown") : holder) + "); " + what +
                     " refused, nothing was changed. Wait for it to finish or stop it (kill -INT <pid> "
                     "checkpoints a run), then try again");
  }
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const std::string who = "pid " + std::to_string(::getpid()) + ", " + what + " since " + stamp + ": " +
                          commandOfThisProcess() + "\n";
  // Best effort: the lock itself is what excludes; the text only names the holder.
  if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, who.data(), who.size(), 0) < 0) {}
  fd_ = fd;
}

RunLock& RunLock::operator=(RunLock&& o) noexcept {
  if (this != &o) {
    release();
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    o.fd_ = -1;
  }
  return *this;
}

void RunLock::release() {
  if (fd_ < 0) return;
  // The file stays: removing it would let a third process lock a new inode while a second one
  // still waits on the old.
  ::close(fd_);
  fd_ = -1;
}

}  // namespace rods
