// Writes that must not lose data when the disk fills: a checkpoint, the resume rebuild of a run
// file and the rewrite of its groups fail cleanly (an exception, the old file byte for byte as it
// was, no temporary left) when the file system refuses to grow a file. The refusal is real: the
// process's file size limit (RLIMIT_FSIZE, `ulimit -f`) makes write(2) fail with EFBIG, which
// HDF5 sees exactly as it sees ENOSPC. Also the run-folder lock and the room check's message.
#include "test_dir.hpp"
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <utility>

#include "checkpoint.hpp"
#include "deposition_run.hpp"
#include "durable_file.hpp"
#include "hdf5_file.hpp"
#include "run_file.hpp"
#include "run_lock.hpp"

using namespace rods;
namespace fs = std::filesystem;

namespace {

std::string freshDir(const std::string& name) {
  const fs::path p = rods::test::scratchDir("rods-test-durable-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// The file's size and a hash of its bytes: equal means unchanged (and a failed check prints two
// numbers, not the file).
std::pair<std::size_t, std::size_t> bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string s{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return {s.size(), std::hash<std::string>{}(s)};
}

// While alive, no file of this process may grow beyond `bytes` (SIGXFSZ ignored, so the write
// fails with EFBIG instead of killing the process).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    old_signal_ = signal(SIGXFSZ, SIG_IGN);
    getrlimit(RLIMIT_FSIZE, &old_);
    rlimit lim = old_;
    lim.rlim_cur = bytes;
    REQUIRE(setrlimit(RLIMIT_FSIZE, &lim) == 0);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    signal(SIGXFSZ, old_signal_);
  }

 private:
  rlimit old_{};
  void (*old_signal_)(int) = nullptr;
};

// A finished 40-rod run (the resume tests' pile) with snapshots and series, in `dir`.
void depositPile(const std::string& dir) {
  SceneConfig c = SceneConfig::fromString(
      "[particles]\ncount = 40\naspect_ratio = 3\n"
      "[model]\nbond_number = 100\ngravity = 400\n"
      "[feed]\nrate = 1000\nmode = \"fixed\"\ninsert_height = 1.6\n"
      "[stop]\nke_orders = 12\nmax_relax_time = 10\nmax_steps = 20000\n"
      "[output]\nsnapshot_interval = 0.002\nseries_interval = 0.001\npicture = false\n"
      "[checkpoint]\nevery_minutes = 0\n",
      "pile.toml");
  DepositionOptions o;
  o.out_dir = dir;
  o.quiet = true;
  o.threads = 1;
  runDeposition(c, o);
}

}  // namespace

TEST_CASE("a checkpoint that cannot be written replaces nothing and leaves no temporary file", "[durable]") {
  const std::string dir = freshDir("checkpoint");
  depositPile(dir);
  const std::vector<std::string> before = CheckpointFolder(dir).newestFirst();
  REQUIRE(before.size() == 1);
  const Checkpoint c = readCheckpoint(before.front());
  const std::string target = dir + "/checkpoints/step_000000099999.h5";
  {
    const FileSizeLimit limit(4096);  // the checkpoint takes tens of kB
    CHECK_THROWS_AS(writeCheckpoint(target, c.world, c.contacts, c.progress, c.scene_toml), CheckpointError);
  }
  CHECK_FALSE(fs::exists(target));
  CHECK_FALSE(fs::exists(target + ".tmp"));
  CHECK(CheckpointFolder(dir).newestFirst() == before);
  CHECK_NOTHROW(readCheckpoint(before.front()));
  // Without the limit the same call succeeds: the failure above was the write, nothing else.
  writeCheckpoint(target, c.world, c.contacts, c.progress, c.scene_toml);
  CHECK(readCheckpoint(target).world.step == c.world.step);
}

TEST_CASE("the resume rebuild on a full disk leaves the run file untouched", "[durable]") {
  const std::string dir = freshDir("rebuild");
  depositPile(dir);
  const std::string run = dir + "/run.h5";
  const auto original = bytesOf(run);
  REQUIRE(original.first > 20000);
  std::size_t rows = 0, snaps = 0;
  {
    const h5::File f(run, h5::File::ReadOnly);
    rows = f.length("/series/time");
    snaps = f.children("/snapshots").size();
  }
  REQUIRE(rows > 10);
  REQUIRE(snaps > 10);
  {
    const FileSizeLimit limit(original.first / 2);
    CHECK_THROWS(RunFile::rebuildForResume(run, rows, snaps));
  }
  CHECK(bytesOf(run) == original);
  CHECK_FALSE(fs::exists(run + ".rebuild"));
  CHECK_FALSE(fs::exists(run + ".damaged"));
  // With room it works, and keeps every row and snapshot.
  CHECK(RunFile::rebuildForResume(run, rows, snaps).empty());
  const h5::File f(run, h5::File::ReadOnly);
  CHECK(f.length("/series/time") == rows);
  CHECK(f.children("/snapshots").size() == snaps);
}

TEST_CASE("a group rewrite that fails keeps the old file; one that passes keeps everything else", "[durable]") {
  const std::string dir = freshDir("rewrite");
  depositPile(dir);
  const std::string run = dir + "/run.h5";
  const auto original = bytesOf(run);
  const auto write = [](h5::File& f) {
    f.createGroup("/analysis");
    f.setAttribute("/analysis", "rods", std::int64_t{40});
    f.write("/analysis/data", std::vector<double>(200000, 1.0), 1, h5::Layout::Contiguous);  // 1.6 MB
  };
  const auto verify = [](const h5::File& f) {
    if (f.length("/analysis/data") != 200000) throw std::runtime_error("short");
  };
  {
    const FileSizeLimit limit(original.first + 100000);
    CHECK_THROWS(RunFile::rewriteGroups(run, {"/analysis"}, write, verify));
  }
  CHECK(bytesOf(run) == original);
  CHECK_FALSE(fs::exists(run + ".rewrite"));

  // A verification that rejects the copy also leaves the old file.
  CHECK_THROWS(RunFile::rewriteGroups(run, {"/analysis"}, write,
                                      [](const h5::File&) { throw std::runtime_error("rejected"); }));
  CHECK(bytesOf(run) == original);

  RunFile::rewriteGroups(run, {"/analysis"}, write, verify);
  const h5::File f(run, h5::File::ReadOnly);
  CHECK(f.attributeInt("/analysis", "rods") == 40);
  CHECK(f.attributeText("/", "program") == "rods");  // root attributes copied
  CHECK(f.exists("/final/contacts/force"));          // and every other group
  CHECK(f.exists("/series/time"));
}

// Run alone, in a process of its own (the case below starts it): the failure flag is process-wide
// and sticky, and the other cases set it.
TEST_CASE("(child) an HDF5 write that fails", "[.][h5-child]") {
  REQUIRE_FALSE(h5::writeFailed());  // a fresh process has had no failure yet
  const std::string dir = freshDir("h5");
  h5::File f(dir + "/x.h5", h5::File::Create);
  {
    const FileSizeLimit limit(8192);
    CHECK_THROWS_AS(([&] {
                      f.write("/big", std::vector<double>(100000, 2.0), 1, h5::Layout::Contiguous);  // 800 kB
                      f.close();
                    }()),
                    h5::WriteError);
  }
  CHECK(h5::writeFailed());
}

TEST_CASE("an HDF5 write that fails is a WriteError, and is remembered; the process exits cleanly", "[durable]") {
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    execl("/proc/self/exe", "test_durable_writes", "[h5-child]", static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));        // no crash at exit after the failed write (HDF5's shutdown)
  CHECK(WEXITSTATUS(status) == 0);   // and the child's checks passed
}

TEST_CASE("one process per run folder: a second lock is refused with the holder named", "[durable]") {
  const std::string dir = freshDir("lock");
  RunLock first(dir, "deposit");
  CHECK(first.held());
  try {
    RunLock second(dir, "resume");
    FAIL("a second lock on the same folder was granted");
  } catch (const FolderBusy& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Catch::Contains("pid " + std::to_string(getpid())));
    CHECK_THAT(m, Catch::Contains("deposit since"));
    CHECK_THAT(m, Catch::Contains("resume refused, nothing was changed"));
  }
  first.release();
  RunLock third(dir, "analyze");  // released: free again
  CHECK(third.held());
}

TEST_CASE("the room check names what needs how much", "[durable]") {
  const std::string dir = freshDir("room");
  CHECK_NOTHROW(requireRoom(dir, 1000, "a small file"));
  try {
    requireRoom(dir, std::uint64_t(1) << 62, "a huge file");
    FAIL("4.6 EB fitted");
  } catch (const NoSpace& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("no space left on device for a huge file: needs about"));
  }
  const FileSizeLimit limit(1 << 20);
  try {
    requireRoom(dir, 2 << 20, "a 2 MB file");
    FAIL("2 MB fitted under a 1 MB file size limit");
  } catch (const NoSpace& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("file size limit (ulimit -f) of 1.0 MB"));
  }
}
