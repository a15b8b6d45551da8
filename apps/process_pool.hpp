#pragma once
// The campaign's child processes: started with their output in a log, their signals under the
// campaign's control, and how each ended.
#include <signal.h>
#include <sys/types.h>

#include <cmath>
#include <ctime>
#include <string>
#include <vector>

namespace rods {

// argv as a shell would take it back (arguments with spaces or quotes single-quoted).
std::string commandLine(const std::vector<std::string>& argv);

// While a campaign runs, SIGINT and SIGTERM are blocked and taken with sigtimedwait (so none is
// lost between checks) and SIGCHLD wakes the wait; the children get the old mask back.
class SignalScope {
 public:
  SignalScope() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    sigaddset(&set_, SIGCHLD);
    sigprocmask(SIG_BLOCK, &set_, &old_mask_);
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigaction(SIGCHLD, &dfl, &old_chld_);  // SIG_IGN would reap the children before us
  }
  ~SignalScope() {
    sigaction(SIGCHLD, &old_chld_, nullptr);
    sigprocmask(SIG_SETMASK, &old_mask_, nullptr);
  }
  // Waits up to `seconds` for a signal; returns SIGINT or SIGTERM if one came, else 0.
  int wait(double seconds) const {
    timespec ts{static_cast<time_t>(seconds), static_cast<long>((seconds - std::floor(seconds)) * 1e9)};
    const int sig = sigtimedwait(&set_, nullptr, &ts);
    return sig == SIGINT || sig == SIGTERM ? sig : 0;
  }
  const sigset_t& oldMask() const { return old_mask_; }

 private:
  sigset_t set_, old_mask_;
  struct sigaction old_chld_ {};
};

// Starts argv[0] with stdout and stderr appended to `log`, stdin from /dev/null, and with SIGTERM
// should the campaign die. With `own_group` the child gets its own process group (a terminal's
// Ctrl-C reaches only the campaign, which forwards it once: a second signal would kill a run
// instead of letting it checkpoint); without, it shares the campaign's, for a signal to the group
// (a Slurm task's) to reach both once. Returns the pid, or -1 with the reason in `error`.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log, const sigset_t& child_mask,
            std::string& error, bool own_group = true);

// How a child ended.
struct Exit {
  int code = 0;    // exit status, or 128 + signal
  int signal = 0;  // killed by this signal
  bool interrupted() const { return code == 128 + SIGINT || code == 128 + SIGTERM; }
};

// The Exit of a waitpid status.
Exit exitOf(int status);

}  // namespace rods
