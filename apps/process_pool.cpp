#include "process_pool.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>

namespace rods {

std::string commandLine(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) {
    const bool quote = a.empty() || a.find_first_of(" \t\"'\\$") != std::string::npos;
    s += (s.empty() ? "" : " ") + (quote ? "'" + a + "'" : a);
  }
  return s;
}

pid_t spawn(const std::vector<std::string>& argv, const std::string& log, const sigset_t& child_mask,
            std::string& error, bool own_group) {
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = "cannot open " + log;
    return -1;
  }
  {
    std::time_t now = std::time(nullptr);
    char when[32];
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
    const std::string header = std::string("\n=== rods campaign ") + when + ": " + commandLine(argv) + "\n";
    if (::write(fd, header.data(), header.size()) < 0) {}
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {  // only async-signal-safe calls from here to exec
    if (own_group) setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(143);  // the campaign died before prctl
    const int in = ::open("/dev/null", O_RDONLY);
    if (in >= 0) dup2(in, 0);
    dup2(fd, 1);
    dup2(fd, 2);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    sigprocmask(SIG_SETMASK, &child_mask, nullptr);
    execv(args[0], args.data());
    static const char msg[] = "rods campaign: cannot execute ";
    if (::write(2, msg, sizeof msg - 1) < 0 || ::write(2, args[0], std::strlen(args[0])) < 0 ||
        ::write(2, "\n", 1) < 0) {}
    _exit(127);
  }
  ::close(fd);
  if (pid < 0) error = "fork failed";
  return pid;
}

Exit exitOf(int status) {
  if (WIFSIGNALED(status)) return {128 + WTERMSIG(status), WTERMSIG(status)};
  return {WEXITSTATUS(status), 0};
}

}  // namespace rods
