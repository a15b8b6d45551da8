#include "campaign.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "analyze_run.hpp"
#include "checkpoint.hpp"
#include "hdf5_file.hpp"
#include "run_file.hpp"
#include "run_lock.hpp"
#include "run_schema.hpp"
#include "run_status.hpp"
#include "scene_config.hpp"
#include "toml_parse.hpp"

namespace rods {

namespace rs = run_schema;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------------------------
// The campaign file
// ---------------------------------------------------------------------------------------------
namespace {

// The shortest decimal that reads back as the same double, always a TOML float ("1" would be
// an integer).
std::string tomlReal(double x) {
  char b[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, x);
    if (std::strtod(b, nullptr) == x) break;
  }
  std::string s = b;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// Short form for folder names: 2, 2.5, 0, 500, 1e3, 2.5e4.
std::string compact(double x) {
  char b[40];
  if (std::abs(x) >= 1000) {
    std::snprintf(b, sizeof b, "%.9e", x);
    std::string s = b;
    const std::size_t e = s.find('e');
    std::string mant = s.substr(0, e);
    mant.erase(mant.find_last_not_of('0') + 1);
    if (mant.back() == '.') mant.pop_back();
    return mant + "e" + std::to_string(std::stoi(s.substr(e + 1)));
  }
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}

std::string show(const toml::node& n) {
  std::ostringstream s;
  n.visit([&](const auto& v) { s << v; });
  return s.str();
}

// "--set: key = v: why" from SceneConfig::set, without its "--set: " (we name the source).
std::string reason(const ConfigError& e) {
  std::string m = e.what();
  return m.rfind("--set: ", 0) == 0 ? m.substr(7) : m;
}

// A scene value as the TOML text `--set` takes.
std::string tomlValue(const toml::node& n, const std::string& where) {
  if (auto v = n.value_exact<std::int64_t>()) return std::to_string(*v);
  if (auto v = n.value_exact<double>()) return tomlReal(*v);
  if (auto v = n.value_exact<bool>()) return *v ? "true" : "false";
  if (auto v = n.value_exact<std::string>()) {
    std::string q = "\"";
    for (char c : *v) {
      if (c == '"' || c == '\\') q += '\\';
      q += c;
    }
    return q + "\"";
  }
  throw ConfigError(where + " = " + show(n) + ": expected a number, boolean or string");
}

// [scene] keys, either quoted ("particles.count" = 300) or as subtables (particles.count = 300).
void flattenScene(const toml::table& t, const std::string& prefix, const std::string& src,
                  std::vector<std::pair<std::string, std::string>>& out) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix + std::string(k.str());
    if (const toml::table* sub = node.as_table()) {
      flattenScene(*sub, key + ".", src, out);
      continue;
    }
    out.emplace_back(key, tomlValue(node, src + ": [scene] " + key));
  }
}

std::vector<double> realList(const toml::table& c, const std::string& key, const std::string& src) {
  const std::string where = src + ": campaign." + key;
  const toml::node* n = c.get(key);
  if (!n) throw ConfigError(where + " is missing: give a list of numbers, e.g. " + key + " = [2.0, 5.0]");
  const toml::array* a = n->as_array();
  if (!a) throw ConfigError(where + " = " + show(*n) + ": expected a list of numbers, e.g. [2.0, 5.0]");
  if (a->empty()) throw ConfigError(where + " = []: the grid needs at least one value");
  std::vector<double> out;
  for (const toml::node& e : *a) {
    if (auto v = e.value_exact<double>()) out.push_back(*v);
    else if (auto i = e.value_exact<std::int64_t>()) out.push_back(static_cast<double>(*i));
    else throw ConfigError(where + ": element " + show(e) + " is not a number");
  }
  return out;
}

std::vector<std::int64_t> seedList(const toml::table& c, const std::string& src) {
  const std::string where = src + ": campaign.seeds";
  const toml::node* n = c.get("seeds");
  if (!n) throw ConfigError(where + " is missing: give a list of integers, e.g. seeds = [1, 2]");
  const toml::array* a = n->as_array();
  if (!a) throw ConfigError(where + " = " + show(*n) + ": expected a list of integers, e.g. [1, 2]");
  if (a->empty()) throw ConfigError(where + " = []: the grid needs at least one seed");
  std::vector<std::int64_t> out;
  for (const toml::node& e : *a) {
    auto v = e.value_exact<std::int64_t>();
    if (!v || *v < 0) throw ConfigError(where + ": element " + show(e) + " is not an integer >= 0");
    out.push_back(*v);
  }
  return out;
}

template <class T>
void rejectDuplicates(const std::vector<T>& v, const std::string& where) {
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (v[i] == v[j]) {
        std::ostringstream m;
        m << where << ": " << v[i] << " appears twice (each grid value names a run folder)";
        throw ConfigError(m.str());
      }
}

int intKey(const toml::table& c, const std::string& key, int def, int lo, int hi, const std::string& src,
           const std::string& meaning) {
  const toml::node* n = c.get(key);
  if (!n) return def;
  auto v = n->value_exact<std::int64_t>();
  if (!v || *v < lo || *v > hi)
    throw ConfigError(src + ": campaign." + key + " = " + show(*n) + ": must be an integer from " +
                      std::to_string(lo) + " to " + std::to_string(hi) + " (" + meaning + ")");
  return static_cast<int>(*v);
}

double realKey(const toml::table& c, const std::string& key, double def, double lo, double hi,
               const std::string& src, const std::string& meaning) {
  const toml::node* n = c.get(key);
  if (!n) return def;
  const std::optional<double> v = n->value<double>();  // integers are accepted as reals
  if (!v || !(*v >= lo && *v <= hi))
    throw ConfigError(src + ": campaign." + key + " = " + show(*n) + ": must be a number from " + tomlReal(lo) +
                      " to " + tomlReal(hi) + " (" + meaning + ")");
  return *v;
}

std::string textKey(const toml::table& c, const std::string& key, const std::string& src, bool required,
                    const std::string& def) {
  const toml::node* n = c.get(key);
  if (!n) {
    if (required) throw ConfigError(src + ": campaign." + key + " is missing (the campaign folder, e.g. \"out/campaign\")");
    return def;
  }
  auto v = n->value_exact<std::string>();
  if (!v || v->empty()) throw ConfigError(src + ": campaign." + key + " = " + show(*n) + ": expected a non-empty string");
  return *v;
}

// The grid sets these; the [scene] table must not.
const std::map<std::string, std::string>& gridKeys() {
  static const std::map<std::string, std::string> k = {
      {"particles.aspect_ratio", "campaign.aspect_ratios"},
      {"model.bond_number", "campaign.bond_numbers"},
      {"run.seed", "campaign.seeds"},
      {"run.threads", "campaign.threads_per_run"}};
  return k;
}

std::vector<std::string> gridSets(double d, double bo, std::int64_t seed) {
  return {"particles.aspect_ratio=" + tomlReal(d), "model.bond_number=" + tomlReal(bo),
          "run.seed=" + std::to_string(seed)};
}

// The scene of one run, built exactly as its `rods deposit` command line builds it.
SceneConfig runScene(const Campaign& c, double d, double bo, std::int64_t seed) {
  SceneConfig s;
  for (const std::string& a : gridSets(d, bo, seed)) s.set(a);
  for (const std::string& a : c.scene_sets) s.set(a);
  return s;
}

std::string runName(double d, double bo, std::int64_t seed) {
  return "d" + compact(d) + "_bo" + compact(bo) + "_seed" + std::to_string(seed);
}

}  // namespace

Campaign parseCampaign(const std::string& text, const std::string& src) {
  const toml::table root = parseToml(text, src);
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key != "campaign" && key != "scene")
      throw ConfigError(src + ": unknown key '" + key + "': allowed are the tables [campaign] and [scene]");
    if (!node.is_table()) throw ConfigError(src + ": '" + key + "' must be a table ([" + key + "])");
  }
  const toml::table* ct = root["campaign"].as_table();
  if (!ct) throw ConfigError(src + ": the [campaign] table is missing");
  static const std::set<std::string> known = {"name", "out", "aspect_ratios", "bond_numbers",
                                              "seeds", "parallel_runs", "threads_per_run",
                                              "average_seconds"};
  for (const auto& [k, node] : *ct)
    if (!known.count(std::string(k.str())))
      throw ConfigError(src + ": unknown key 'campaign." + std::string(k.str()) +
                        "': allowed are name, out, aspect_ratios, bond_numbers, seeds, parallel_runs, threads_per_run, "
                        "average_seconds");

  Campaign c;
  c.source = src;
  c.out = textKey(*ct, "out", src, true, "");
  c.name = textKey(*ct, "name", src, false, fs::path(src).stem().string());
  c.aspect_ratios = realList(*ct, "aspect_ratios", src);
  c.bond_numbers = realList(*ct, "bond_numbers", src);
  c.seeds = seedList(*ct, src);
  rejectDuplicates(c.aspect_ratios, src + ": campaign.aspect_ratios");
  rejectDuplicates(c.bond_numbers, src + ": campaign.bond_numbers");
  rejectDuplicates(c.seeds, src + ": campaign.seeds");
  c.parallel_runs = intKey(*ct, "parallel_runs", 1, 1, 256, src, "runs at once, each a separate process");
  c.threads_per_run = intKey(*ct, "threads_per_run", 1, 0, 4096, src, "worker threads of each run; 0: all cores");
  if (const toml::node* n = ct->get("average_seconds"); n && n->is_string()) {
    if (n->value<std::string>().value() != "auto")
      throw ConfigError(src + ": campaign.average_seconds = " + show(*n) +
                        ": must be \"auto\" or a number of seconds >= 0 (time averaging of each final state "
                        "before its stress analysis; 0: none)");
    c.average = "auto";
  } else if (n) {
    c.average = tomlReal(realKey(*ct, "average_seconds", 0.0, 0.0, kMaxRequestedAveragingSeconds, src,
                                 "\"auto\" or seconds of time averaging of each final state before its "
                                 "stress analysis; 0: none"));
  }

  // Each grid value on its own first, so that the message names the list it came from.
  for (double d : c.aspect_ratios) {
    try { SceneConfig().set("particles.aspect_ratio=" + tomlReal(d)); }
    catch (const ConfigError& e) { throw ConfigError(src + ": campaign.aspect_ratios: " + reason(e)); }
  }
  for (double bo : c.bond_numbers) {
    try { SceneConfig().set("model.bond_number=" + tomlReal(bo)); }
    catch (const ConfigError& e) { throw ConfigError(src + ": campaign.bond_numbers: " + reason(e)); }
  }

  if (const toml::table* st = root["scene"].as_table()) {
    std::vector<std::pair<std::string, std::string>> keys;
    flattenScene(*st, "", src, keys);
    for (const auto& [key, value] : keys) {
      const auto g = gridKeys().find(key);
      if (g != gridKeys().end())
        throw ConfigError(src + ": [scene] " + key + ": set by " + g->second + ", not in [scene]");
      const std::string a = key + "=" + value;
      try { SceneConfig().set(a); }
      catch (const ConfigError& e) { throw ConfigError(src + ": [scene] " + reason(e)); }
      c.scene_sets.push_back(a);
    }
  }

  // Cross-key checks (a box narrower than a rod, ...) for every point of the grid.
  std::set<std::string> names;
  for (double d : c.aspect_ratios)
    for (double bo : c.bond_numbers) {
      try { runScene(c, d, bo, c.seeds.front()); }
      catch (const ConfigError& e) {
        throw ConfigError(src + ": the run with d = " + compact(d) + ", Bo = " + compact(bo) + ": " + reason(e));
      }
      for (std::int64_t s : c.seeds)
        if (!names.insert(runName(d, bo, s)).second)
          throw ConfigError(src + ": two grid points share the folder name " + runName(d, bo, s) +
                            " (values too close); make them differ in the first 10 digits");
    }
  return c;
}

Campaign loadCampaign(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read campaign file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseCampaign(ss.str(), path);
}

// ---------------------------------------------------------------------------------------------
// The plan: what each run folder holds
// ---------------------------------------------------------------------------------------------
const char* toString(RunState s) {
  switch (s) {
    case RunState::New: return "new";
    case RunState::Resume: return "resume";
    case RunState::Analyze: return "analyze";
    default: return "done";
  }
}

namespace {

// Whether a run file has a group; a missing or damaged file (a killed run) has none.
bool hasGroup(const std::string& file, const std::string& group) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return false;
  try {
    return h5::File(file, h5::File::ReadOnly).exists(group);
  } catch (const std::exception&) {
    return false;
  }
}

// A folder reused for another scene would be skipped or resumed silently: refuse it.
void checkSameScene(const std::string& run_file, const SceneConfig& planned, const std::string& name) {
  std::string stored;
  try {
    stored = h5::File(run_file, h5::File::ReadOnly).attributeText(rs::kRoot, rs::kSceneToml);
  } catch (const std::exception&) {
    return;  // unreadable: resume repairs or replaces it
  }
  const std::vector<std::string> diff = fixedKeyDifferences(SceneConfig::fromString(stored, run_file), planned);
  if (diff.empty()) return;
  std::string list;
  for (const std::string& d : diff) list += "\n  " + d;
  throw ConfigError(run_file + " holds another scene than the campaign's run " + name + " (stored -> campaign):" +
                    list + "\nremove that run folder or choose another campaign.out");
}

}  // namespace

namespace {

// One grid point's run: its folder's state and the commands that carry it on.
PlannedRun planRun(const Campaign& c, double d, double bo, std::int64_t seed, const std::string& rods,
                   bool reanalyze) {
  const std::string threads = std::to_string(c.threads_per_run);
  PlannedRun r;
  r.name = runName(d, bo, seed);
  r.dir = (fs::path(c.out) / r.name).string();
  r.aspect_ratio = d;
  r.bond_number = bo;
  r.seed = seed;
  const std::string run_file = r.dir + "/run.h5";
  const SceneConfig scene = runScene(c, d, bo, seed);
  if (fs::exists(run_file)) checkSameScene(run_file, scene, r.name);
  if (hasGroup(run_file, rs::kFinal))
    r.state = hasGroup(run_file, rs::kAnalysis) ? RunState::Done : RunState::Analyze;
  else
    r.state = CheckpointFolder(r.dir).newestFirst().empty() ? RunState::New : RunState::Resume;

  if (r.state == RunState::New) {
    r.simulate = {rods, "deposit"};
    for (const std::string& a : gridSets(d, bo, seed)) r.simulate.insert(r.simulate.end(), {"--set", a});
    for (const std::string& a : c.scene_sets) r.simulate.insert(r.simulate.end(), {"--set", a});
    // Nothing usable is there (at most a run file killed before its first checkpoint).
    r.simulate.insert(r.simulate.end(), {"--out", r.dir, "--threads", threads, "--quiet", "--overwrite"});
  } else if (r.state == RunState::Resume) {
    // The campaign's output, stop and checkpoint keys apply to the rest of the run too.
    r.simulate = {rods, "resume", r.dir};
    for (const std::string& a : c.scene_sets)
      if (changeableOnResume(a.substr(0, a.find('=')))) r.simulate.insert(r.simulate.end(), {"--set", a});
    r.simulate.insert(r.simulate.end(), {"--threads", threads, "--quiet"});
  }
  std::string average = c.average;
  if (reanalyze && r.state == RunState::Done) {
    r.state = RunState::Analyze;
    if (c.average != "0" && hasGroup(run_file, rs::kAveragedPacking)) average = "stored";
  }
  if (r.state != RunState::Done) r.analyze = {rods, "analyze", run_file, "--average", average, "--threads", threads};
  return r;
}

}  // namespace

std::vector<PlannedRun> planCampaign(const Campaign& c, const std::string& rods, bool reanalyze) {
  std::vector<PlannedRun> plan;
  for (double d : c.aspect_ratios)
    for (double bo : c.bond_numbers)
      for (std::int64_t seed : c.seeds) plan.push_back(planRun(c, d, bo, seed, rods, reanalyze));
  return plan;
}

std::vector<std::string> runNames(const Campaign& c) {
  std::vector<std::string> names;
  for (double d : c.aspect_ratios)
    for (double bo : c.bond_numbers)
      for (std::int64_t seed : c.seeds) names.push_back(runName(d, bo, seed));
  return names;
}

PlannedRun planOneRun(const Campaign& c, const std::string& name, const std::string& rods) {
  for (double d : c.aspect_ratios)
    for (double bo : c.bond_numbers)
      for (std::int64_t seed : c.seeds)
        if (runName(d, bo, seed) == name) return planRun(c, d, bo, seed, rods, false);
  const std::vector<std::string> names = runNames(c);
  std::string list;
  for (std::size_t i = 0; i < names.size() && i < 6; ++i) list += (i ? ", " : "") + names[i];
  if (names.size() > 6) list += ", ... (" + std::to_string(names.size()) + " in all)";
  throw ConfigError("--run " + name + ": campaign " + c.name + " (" + c.source + ") has no such run; its runs are " +
                    list);
}

// ---------------------------------------------------------------------------------------------
// Child processes
// ---------------------------------------------------------------------------------------------
namespace {

std::string commandLine(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) {
    const bool quote = a.empty() || a.find_first_of(" \t\"'\\$") != std::string::npos;
    s += (s.empty() ? "" : " ") + (quote ? "'" + a + "'" : a);
  }
  return s;
}

std::string clockTime(double seconds) {
  const long s = std::lround(seconds);
  char b[32];
  if (s >= 3600) std::snprintf(b, sizeof b, "%ldh%02ldm%02lds", s / 3600, s / 60 % 60, s % 60);
  else if (s >= 60) std::snprintf(b, sizeof b, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(b, sizeof b, "%.1fs", seconds);
  return b;
}

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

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
            std::string& error, bool own_group = true) {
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

// How a child ended.
struct Exit {
  int code = 0;    // exit status, or 128 + signal
  int signal = 0;  // killed by this signal
  bool interrupted() const { return code == 128 + SIGINT || code == 128 + SIGTERM; }
};

Exit exitOf(int status) {
  if (WIFSIGNALED(status)) return {128 + WTERMSIG(status), WTERMSIG(status)};
  return {WEXITSTATUS(status), 0};
}

const char* stepName(const PlannedRun& r, bool analysing) {
  return analysing ? "analyze" : r.state == RunState::Resume ? "resume" : "deposit";
}

// The run's status.toml state once a step ended so. A run that ran to its stop without settling
// is finished (analysed, and marked in the summary).
const char* stateAfter(const Exit& e, bool analysing) {
  if (e.code == 0 || (!analysing && e.code == kExitNotSettled)) return analysing ? "done" : "simulated";
  return e.interrupted() ? "stopped" : "failed";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Summary
// ---------------------------------------------------------------------------------------------
namespace {

struct RunResult {
  std::string name;
  double grid_d = 0, grid_bo = 0;  // the campaign's values (the analysis' d is a measured mean)
  double d = 0, bo = 0;
  std::int64_t seed = 0, rods = 0;
  double bulk = NAN, sigma_m = NAN, sigma_m_err = NAN, h_s = NAN, h_s_err = NAN, wall = NAN;
  double average_seconds = 0, residual = NAN;  // time averaging and its force balance (m g)
  bool converged = false;
  bool settled = true;  // /final's settlement (runs before rods 0.6.0 do not say: taken as settled)
  // The Janssen fit of the vertical load across lines (absent before rods 0.5.0).
  double load_sigma_m = NAN, load_h_s = NAN, load_h_s_err = NAN;
  bool load_converged = false;
};

RunResult readResult(const PlannedRun& r) {
  const h5::File f(r.dir + "/run.h5", h5::File::ReadOnly);
  const auto a = [&](const std::string& k) { return f.attributeReal(rs::kAnalysis, k); };
  RunResult x;
  x.name = r.name;
  x.grid_d = r.aspect_ratio;
  x.grid_bo = r.bond_number;
  x.d = a(rs::kAnalysisAspectRatio);
  x.bo = a(rs::kAnalysisBondNumber);
  x.seed = f.attributeInt(rs::kAnalysis, rs::kAnalysisSeed);
  x.rods = f.attributeInt(rs::kAnalysis, rs::kAnalysisRods);
  x.bulk = a(rs::kAnalysisBulkFraction);
  x.sigma_m = a(std::string(rs::kJanssenPrefix) + rs::kFitSigmaM);
  x.sigma_m_err = a(std::string(rs::kJanssenPrefix) + rs::kFitSigmaMError);
  x.h_s = a(std::string(rs::kJanssenPrefix) + rs::kFitHS);
  x.h_s_err = a(std::string(rs::kJanssenPrefix) + rs::kFitHSError);
  x.converged = f.attributeInt(rs::kAnalysis, std::string(rs::kJanssenPrefix) + rs::kFitConverged) != 0;
  try { x.wall = f.attributeReal(rs::kFinal, rs::kWallSeconds); } catch (const std::exception&) {}
  x.settled = readSettlement(f).settled;
  try {  // absent in analyses written before rods 0.5.0
    x.load_sigma_m = a(std::string(rs::kJanssenLoadPrefix) + rs::kFitSigmaM);
    x.load_h_s = a(std::string(rs::kJanssenLoadPrefix) + rs::kFitHS);
    x.load_h_s_err = a(std::string(rs::kJanssenLoadPrefix) + rs::kFitHSError);
    x.load_converged = f.attributeInt(rs::kAnalysis, std::string(rs::kJanssenLoadPrefix) + rs::kFitConverged) != 0;
  } catch (const std::exception&) {}
  try {  // absent in analyses written before rods 0.4.0
    x.average_seconds = a(rs::kAnalysisAverageSeconds);
    if (x.average_seconds > 0) x.residual = a(rs::kAnalysisForceResidualMedian);
  } catch (const std::exception&) {}
  return x;
}

std::string num(double x, const char* fmt = "%.6g") {
  if (!std::isfinite(x)) return "";
  char b[40];
  std::snprintf(b, sizeof b, fmt, x);
  return b;
}

// "mean ± sd" over the seeds (sample sd; just the mean for one value; "n/a" for none).
std::string meanSd(const std::vector<double>& v) {
  if (v.empty()) return "n/a";
  double m = 0;
  for (double x : v) m += x;
  m /= v.size();
  if (v.size() == 1) return num(m, "%.4g");
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return num(m, "%.4g") + " ± " + num(std::sqrt(ss / (v.size() - 1)), "%.2g");
}

void writeCsv(const std::string& path, const std::vector<RunResult>& rows) {
  std::ofstream o(path);
  o << "run,aspect_ratio,bond_number,seed,rods,bulk_fraction,janssen_sigma_m,janssen_sigma_m_error,"
       "janssen_h_s,janssen_h_s_error,janssen_converged,load_sigma_m,load_h_s,load_h_s_error,load_converged,"
       "wall_seconds,average_seconds,force_residual_median,settled\n";
  for (const RunResult& r : rows)
    o << r.name << ',' << num(r.d, "%.10g") << ',' << num(r.bo, "%.10g") << ',' << r.seed << ',' << r.rods << ','
      << num(r.bulk, "%.8g") << ',' << num(r.sigma_m, "%.8g") << ',' << num(r.sigma_m_err, "%.8g") << ','
      << num(r.h_s, "%.8g") << ',' << num(r.h_s_err, "%.8g") << ',' << (r.converged ? 1 : 0) << ','
      << num(r.load_sigma_m, "%.8g") << ',' << num(r.load_h_s, "%.8g") << ',' << num(r.load_h_s_err, "%.8g") << ','
      << (r.load_converged ? 1 : 0) << ',' << num(r.wall, "%.1f") << ',' << num(r.average_seconds, "%.6g") << ',' << num(r.residual, "%.4g") << ','
      << (r.settled ? 1 : 0) << '\n';
  if (!o) throw std::runtime_error("cannot write " + path);
}

void writeMarkdown(const std::string& path, const Campaign& c, const std::vector<RunResult>& rows,
                   std::size_t planned, double campaign_wall) {
  std::ofstream o(path);
  double run_wall = 0;
  for (const RunResult& r : rows)
    if (std::isfinite(r.wall)) run_wall += r.wall;
  o << "# Campaign " << c.name << "\n\n"
    << rows.size() << " of " << planned << " runs analysed (" << c.source << "). ";
  if (std::isfinite(campaign_wall))
    o << "Wall time of this campaign command: " << clockTime(campaign_wall) << "; the runs' own wall times add up to "
      << clockTime(run_wall) << " (" << c.parallel_runs << " at once, " << c.threads_per_run << " thread(s) each).\n\n";
  else  // a Slurm job array: the tasks ran when the scheduler chose
    o << "Run as a Slurm job array; the runs' own wall times add up to " << clockTime(run_wall) << " ("
      << c.threads_per_run << " thread(s) each).\n\n";
  o
    << "Mean ± sample standard deviation over the seeds. sigma_m and h_s come from the Janssen fit of "
       "each run's `/analysis` (h_s in units of the box width W) and are averaged over the fits that "
       "converged; sigma_m is the RVE pressure's (trace / 2). The load columns fit the vertical load "
       "carried across horizontal lines (sigma_yy, docs/analysis.md), which self-stresses cannot "
       "distort. Force balance: the median over rods of |sum of contact forces + m g| / m g in the "
       "network the stresses were measured on (the final state time-averaged, campaign.average_seconds = "
    << c.average << "; 0 for a network at rest).\n\n"
    << "| d | Bo | N | seeds | bulk volume fraction | sigma_m | h_s / W | Janssen fits converged | load sigma_m | "
       "load h_s / W | load fits converged | force balance (m g) | settled |\n"
    << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (double d : c.aspect_ratios)
    for (double bo : c.bond_numbers) {
      std::vector<double> bulk, sigma, hs, residual, load_sigma, load_hs;
      std::set<std::int64_t> ns;
      int n = 0, conv = 0, load_conv = 0, settled = 0;
      for (const RunResult& r : rows) {
        if (r.grid_d != d || r.grid_bo != bo) continue;
        ++n;
        settled += r.settled;
        ns.insert(r.rods);
        bulk.push_back(r.bulk);
        if (std::isfinite(r.residual)) residual.push_back(r.residual);
        if (r.converged) {
          ++conv;
          sigma.push_back(r.sigma_m);
          hs.push_back(r.h_s);
        }
        if (r.load_converged) {
          ++load_conv;
          load_sigma.push_back(r.load_sigma_m);
          load_hs.push_back(r.load_h_s);
        }
      }
      if (n == 0) continue;
      std::string nstr;
      for (std::int64_t x : ns) nstr += (nstr.empty() ? "" : ", ") + std::to_string(x);
      o << "| " << compact(d) << " | " << compact(bo) << " | " << nstr << " | " << n << " | " << meanSd(bulk)
        << " | " << meanSd(sigma) << " | " << meanSd(hs) << " | " << conv << "/" << n << " | " << meanSd(load_sigma)
        << " | " << meanSd(load_hs) << " | " << load_conv << "/" << n << " | " << meanSd(residual)
        << " | " << settled << "/" << n << (settled < n ? " **not settled**" : "") << " |\n";
    }
  if (!o) throw std::runtime_error("cannot write " + path);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The campaign
// ---------------------------------------------------------------------------------------------
namespace {

struct Running {
  pid_t pid;
  std::size_t run;   // index into the plan
  bool analysing;    // false: deposit or resume
  Clock::time_point start;
};

void printPlan(const Campaign& c, const std::vector<PlannedRun>& plan) {
  std::printf("campaign %s: %zu runs (%zu aspect ratios x %zu Bond numbers x %zu seeds), %d at once, "
              "%d thread(s) each -> %s\n",
              c.name.c_str(), plan.size(), c.aspect_ratios.size(), c.bond_numbers.size(), c.seeds.size(),
              c.parallel_runs, c.threads_per_run, c.out.c_str());
  for (const PlannedRun& r : plan) {
    std::printf("  %-24s %-8s %s\n", r.name.c_str(), toString(r.state), r.dir.c_str());
    if (!r.simulate.empty()) std::printf("      %s\n", commandLine(r.simulate).c_str());
    if (!r.analyze.empty()) std::printf("      %s\n", commandLine(r.analyze).c_str());
  }
  std::printf("then: %s/summary.csv, %s/summary.md, figures in %s/figures\n", c.out.c_str(), c.out.c_str(),
              c.out.c_str());
}

// Runs make_all.py over the analysed runs; returns its exit code (0 also when skipped).
int makeFigures(const Campaign& c, const std::vector<std::string>& run_files, const SignalScope& signals,
                int& interrupted_by) {
#ifdef RODS_SOURCE_DIR
  const std::string script = std::string(RODS_SOURCE_DIR) + "/apps/figures/make_all.py";
  if (!fs::exists(script)) {
    std::printf("figures: skipped (%s not found)\n", script.c_str());
    return 0;
  }
  const std::string dir = (fs::path(c.out) / "figures").string();
  fs::create_directories(dir);
  std::vector<std::string> argv = {"/usr/bin/python3", script, dir};
  argv.insert(argv.end(), run_files.begin(), run_files.end());
  std::string error;
  const std::string log = dir + "/log.txt";
  const pid_t pid = spawn(argv, log, signals.oldMask(), error);
  if (pid < 0) {
    std::printf("figures: cannot start python3: %s\n", error.c_str());
    return 1;
  }
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0)
    if (const int sig = signals.wait(1.0)) {
      interrupted_by = sig;
      kill(pid, sig);
    }
  const Exit e = exitOf(status);
  if (e.code == 0) std::printf("figures: written to %s\n", dir.c_str());
  else std::printf("figures: make_all.py failed (exit %d), see %s\n", e.code, log.c_str());
  return e.code;
#else
  (void)c, (void)run_files, (void)signals, (void)interrupted_by;
  std::printf("figures: skipped (this build does not know the source folder holding apps/figures/make_all.py)\n");
  return 0;
#endif
}

// summary.csv, summary.md and the figures of every analysed run (this time's and earlier ones');
// `campaign_wall` is NAN where the runs were not this process's children (a Slurm array). Returns
// the runs summarised; an unreadable analysis is added to `failed`, make_all.py's exit code put
// in `figures`.
std::size_t writeSummary(const Campaign& c, const std::vector<PlannedRun>& plan, double campaign_wall,
                         const SignalScope& signals, int& stop_signal, std::vector<std::string>& failed,
                         int& figures) {
  std::vector<RunResult> rows;
  std::vector<std::string> run_files;
  for (const PlannedRun& r : plan) {
    if (!hasGroup(r.dir + "/run.h5", rs::kAnalysis)) continue;
    try {
      rows.push_back(readResult(r));
      run_files.push_back(r.dir + "/run.h5");
    } catch (const std::exception& e) {
      failed.push_back(r.name + ": cannot read /analysis: " + e.what());
      std::printf("failed: %s: cannot read /analysis: %s\n", r.name.c_str(), e.what());
    }
  }
  const std::string csv = (fs::path(c.out) / "summary.csv").string(), md = (fs::path(c.out) / "summary.md").string();
  writeCsv(csv, rows);
  writeMarkdown(md, c, rows, plan.size(), campaign_wall);
  std::printf("campaign %s: %zu of %zu runs finished and analysed%s; wrote %s, %s\n", c.name.c_str(), rows.size(),
              plan.size(), std::isfinite(campaign_wall) ? (" in " + clockTime(campaign_wall)).c_str() : "",
              csv.c_str(), md.c_str());
  std::fflush(stdout);
  figures = 0;
  if (!run_files.empty()) figures = makeFigures(c, run_files, signals, stop_signal);
  return rows.size();
}

}  // namespace

int runCampaign(const std::string& campaign_toml, const std::string& rods, const CampaignOptions& o) {
  const Campaign c = loadCampaign(campaign_toml);
  if (o.dry_run) {
    printPlan(c, planCampaign(c, rods, o.reanalyze));
    return 0;
  }
  const Clock::time_point t0 = Clock::now();
  fs::create_directories(c.out);
  // One campaign per folder; each run's child locks its own run folder as well.
  const RunLock lock(c.out, "campaign");
  std::vector<PlannedRun> plan = planCampaign(c, rods, o.reanalyze);  // read under the lock

  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan.size(); ++i)
    if (plan[i].state != RunState::Done) todo.push_back(i);
  std::printf("campaign %s: %zu runs, %zu to do (%zu finished already), %d at once -> %s\n", c.name.c_str(),
              plan.size(), todo.size(), plan.size() - todo.size(), c.parallel_runs, c.out.c_str());
  std::fflush(stdout);

  const SignalScope signals;
  std::vector<Running> running;
  std::vector<std::string> failed, interrupted;  // "name: why"
  std::vector<std::string> not_settled;
  std::size_t next = 0;
  int stop_signal = 0;

  const auto start = [&](std::size_t i, bool analysing) {
    const PlannedRun& r = plan[i];
    fs::create_directories(r.dir);
    const std::string log = r.dir + "/log.txt";
    std::string error;
    const pid_t pid = spawn(analysing ? r.analyze : r.simulate, log, signals.oldMask(), error);
    if (pid < 0) {
      failed.push_back(r.name + ": " + error);
      std::printf("FAILED %s: %s\n", r.name.c_str(), error.c_str());
      return;
    }
    running.push_back({pid, i, analysing, Clock::now()});
    writeRunStatus(r.dir, currentRunStatus("running", stepName(r, analysing)));
    if (!o.quiet) std::printf("start  %-24s %s\n", r.name.c_str(), stepName(r, analysing));
    std::fflush(stdout);
  };

  while ((next < todo.size() && !stop_signal) || !running.empty()) {
    while (!stop_signal && next < todo.size() && running.size() < static_cast<std::size_t>(c.parallel_runs)) {
      const std::size_t i = todo[next++];
      start(i, plan[i].simulate.empty());
    }
    if (const int sig = signals.wait(1.0)) {
      if (!stop_signal)
        std::printf("campaign: signal %d: stopping the %zu running run(s) at their next checkpoint\n", sig,
                    running.size());
      stop_signal = sig;
      for (const Running& r : running) kill(r.pid, sig);  // a second signal kills them at once
      std::fflush(stdout);
    }
    for (std::size_t k = 0; k < running.size();) {
      int status = 0;
      if (waitpid(running[k].pid, &status, WNOHANG) != running[k].pid) {
        ++k;
        continue;
      }
      const Running done = running[k];
      running.erase(running.begin() + k);
      const PlannedRun& r = plan[done.run];
      const Exit e = exitOf(status);
      const char* what = stepName(r, done.analysing);
      writeRunStatus(r.dir, currentRunStatus(stateAfter(e, done.analysing), what, e.code));
      // A run that ran to its stop without settling is finished: analysed, marked in the summary.
      const bool unsettled = !done.analysing && e.code == kExitNotSettled;
      if (unsettled) not_settled.push_back(r.name);
      if (!o.quiet || (e.code != 0 && !unsettled))
        std::printf("%s %-24s %s exit %d, %s\n",
                    e.code == 0 ? "done  " : unsettled ? "UNSETTLED" : e.interrupted() ? "stop  " : "FAILED",
                    r.name.c_str(), what, e.code, clockTime(since(done.start)).c_str());
      if (unsettled)
        std::printf("warning: %s did not settle (rods in flight or KE far from the criterion, see %s/log.txt); "
                    "analysed anyway and marked in the summary\n", r.name.c_str(), r.dir.c_str());
      if ((e.code == 0 || unsettled) && !done.analysing) {
        if (!stop_signal) start(done.run, true);
        else interrupted.push_back(r.name + " (finished; analysis not started)");
      } else if (e.code == 0) {
        // finished and analysed
      } else if (e.interrupted()) {
        interrupted.push_back(r.name);
      } else {
        const std::string why = e.signal ? "killed by signal " + std::to_string(e.signal) : "exit " + std::to_string(e.code);
        failed.push_back(r.name + " (" + what + " " + why + "): see " + r.dir + "/log.txt");
        std::printf("       log: %s/log.txt\n", r.dir.c_str());
      }
      std::fflush(stdout);
    }
  }

  for (const std::string& f : failed) std::printf("failed: %s\n", f.c_str());
  for (const std::string& n : not_settled) std::printf("not settled: %s\n", n.c_str());
  if (stop_signal || !interrupted.empty()) {
    std::printf("interrupted:");
    for (const std::string& n : interrupted) std::printf(" %s", n.c_str());
    if (next < todo.size()) std::printf("%s%zu run(s) not started", interrupted.empty() ? " " : "; ", todo.size() - next);
    std::printf("\nrun the same command again to resume them: rods campaign %s\n", campaign_toml.c_str());
  }
  if (stop_signal) return 128 + stop_signal;

  int figures = 0;
  const std::size_t rows = writeSummary(c, plan, since(t0), signals, stop_signal, failed, figures);
  if (stop_signal) return 128 + stop_signal;
  return failed.empty() && interrupted.empty() && rows == plan.size() && figures == 0 ? 0 : 1;
}

// ---------------------------------------------------------------------------------------------
// One run in the foreground (a Slurm task), and the summary alone (the job after the array)
// ---------------------------------------------------------------------------------------------
int runCampaignRun(const std::string& campaign_toml, const std::string& run_name, const std::string& rods) {
  const Campaign c = loadCampaign(campaign_toml);
  // Only this run's folder is read: the other tasks' live run files are not to be touched.
  PlannedRun r = planOneRun(c, run_name, rods);
  fs::create_directories(r.dir);
  const SignalScope signals;
  int stop_signal = 0;
  // Two steps at most: deposit or resume, then analyze.
  for (bool analysing = r.simulate.empty(); r.state != RunState::Done; analysing = true) {
    const char* what = stepName(r, analysing);
    std::string error;
    // The run shares this process group: a signal to the group (the batch script's TERM, Slurm's
    // own) reaches it once, so it is not forwarded (a second one would kill it mid-checkpoint).
    const pid_t pid = spawn(analysing ? r.analyze : r.simulate, r.dir + "/log.txt", signals.oldMask(), error,
                            /*own_group=*/false);
    if (pid < 0) {
      std::printf("FAILED %s: %s\n", r.name.c_str(), error.c_str());
      writeRunStatus(r.dir, currentRunStatus("failed", what, 127));
      return 1;
    }
    writeRunStatus(r.dir, currentRunStatus("running", what));
    std::printf("start  %s %s\n", r.name.c_str(), what);
    std::fflush(stdout);
    const Clock::time_point t0 = Clock::now();
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0)
      if (const int sig = signals.wait(1.0); sig && !stop_signal) {
        stop_signal = sig;
        std::printf("signal %d: %s stops at its next checkpoint\n", sig, r.name.c_str());
        std::fflush(stdout);
      }
    const Exit e = exitOf(status);
    const char* state = stateAfter(e, analysing);
    writeRunStatus(r.dir, currentRunStatus(state, what, e.code));
    std::printf("%-9s %s %s exit %d, %s\n", state, r.name.c_str(), what, e.code, clockTime(since(t0)).c_str());
    if (!analysing && e.code == kExitNotSettled)
      std::printf("warning: %s did not settle (see %s/log.txt); analysed anyway and marked in the summary\n",
                  r.name.c_str(), r.dir.c_str());
    std::fflush(stdout);
    if (std::string(state) == "failed") {
      std::printf("log: %s/log.txt\n", r.dir.c_str());
      return e.code == 0 ? 1 : e.code;
    }
    if (std::string(state) == "stopped") return e.code;
    if (analysing) break;
    if (stop_signal) return 128 + stop_signal;  // simulated; the analysis waits for the next start
  }
  if (r.state == RunState::Done) {
    writeRunStatus(r.dir, currentRunStatus("done", "analyze"));
    std::printf("%s: finished and analysed already\n", r.name.c_str());
  }
  return 0;
}

int summarizeCampaign(const std::string& campaign_toml, const std::string& rods) {
  const Campaign c = loadCampaign(campaign_toml);
  fs::create_directories(c.out);
  const RunLock lock(c.out, "campaign --summary");
  const std::vector<PlannedRun> plan = planCampaign(c, rods);
  const SignalScope signals;
  std::vector<std::string> failed;
  int stop_signal = 0, figures = 0;
  const std::size_t rows = writeSummary(c, plan, NAN, signals, stop_signal, failed, figures);
  std::size_t unfinished = 0;
  for (const PlannedRun& r : plan) {
    if (r.state == RunState::Done) continue;
    ++unfinished;
    const std::optional<RunStatus> st = readRunStatus(r.dir);
    std::string last = st ? st->state + " after " + st->step + " (exit " + std::to_string(st->exit_code) + ")" : "never started";
    std::printf("not finished: %s: %s, %s; see %s/log.txt\n", r.name.c_str(),
                r.state == RunState::Resume ? "has checkpoints" : r.state == RunState::Analyze ? "not analysed" : "no checkpoint",
                last.c_str(), r.dir.c_str());
  }
  if (unfinished)
    std::printf("%zu run(s) did not finish; resubmit them with: rods campaign %s --scheduler slurm --submit\n",
                unfinished, campaign_toml.c_str());
  if (stop_signal) return 128 + stop_signal;
  return failed.empty() && unfinished == 0 && rows == plan.size() && figures == 0 ? 0 : 1;
}

}  // namespace rods
