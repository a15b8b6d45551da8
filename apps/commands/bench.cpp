// rods bench: the step's speed on a settled bed at 1, 2, 4, ... threads.
#include <cstdio>

#include "command.hpp"
#include "durable_file.hpp"
#include "scaling_bench.hpp"

namespace rods {

namespace {

class BenchCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* cmd = app.add_subcommand("bench", "the step's speed on a settled bed at 1, 2, 4, ... threads (scaling)");
    cmd->add_option("--n", opt_.count, "rods in the bed")->capture_default_str()->check(CLI::Range(1, 10000000));
    cmd->add_option("--d", opt_.aspect_ratio, "aspect ratio")->capture_default_str()->check(CLI::Range(1.0, 50.0));
    cmd->add_option("--bo", opt_.bond_number, "Bond number")->capture_default_str()->check(CLI::NonNegativeNumber);
    cmd->add_option("--threads", opt_.threads, "thread counts, comma-separated (default: 1, 2, 4, ... up to the cores)")
        ->delimiter(',')
        ->check(CLI::Range(1, 4096));
    cmd->add_option("--seconds", opt_.seconds, "timed seconds per thread count and round")
        ->capture_default_str()
        ->check(CLI::Range(0.001, 3600.0));
    cmd->add_option("--rounds", opt_.rounds,
                    "rounds, each timing every thread count in turn; the median is reported, with the spread")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    cmd->add_option("--json", json_, "also write the results as JSON to this file");
    cmd->add_option("--cache", opt_.cache_dir, "folder of the cached beds (default: $RODS_BED_CACHE or ~/.cache/rods/beds)");
    cmd->add_option("--bed", bed_, "deposited (a settled random pile, like a real deposit) or brick (flat rods in rows)")
        ->capture_default_str()
        ->check(CLI::IsMember({"deposited", "brick"}));
    cmd->add_flag("--quiet", quiet_, "no progress lines");
    return cmd;
  }
  int run() override {
    opt_.progress = !quiet_;
    opt_.bed = parseBedKind(bed_);
    const ScalingResult r = runScalingBench(opt_);
    std::fputs(scalingTable(r).c_str(), stdout);
    if (!json_.empty()) {
      writeFileAtomically(json_, scalingJson(r));
      std::printf("wrote %s\n", json_.c_str());
    }
    return 0;
  }

 private:
  ScalingBenchOptions opt_;
  std::string json_;
  std::string bed_ = "deposited";
  bool quiet_ = false;
};

}  // namespace

std::unique_ptr<Command> benchCommand() { return std::make_unique<BenchCommand>(); }

}  // namespace rods
