// rods info: what a run file or a checkpoint holds.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "analysis_record.hpp"
#include "checkpoint_schema.hpp"
#include "command.hpp"
#include "hdf5_file.hpp"
#include "run_schema.hpp"
#include "scene_config.hpp"

namespace rods {

namespace {

namespace rs = run_schema;
namespace cs = checkpoint_schema;

// A checkpoint file: what it holds and how to continue from it.
int checkpointInfo(const rods::h5::File& f, const std::string& path) {
  const auto text = [&](const char* name) { return f.attributeText(cs::kRoot, name); };
  const auto count = [&](const char* name) { return static_cast<long long>(f.attributeInt(cs::kRoot, name)); };
  std::printf("%s: rods checkpoint (format %lld) written by rods %s, run id %s\n", path.c_str(),
              count(cs::kFormatVersion), text(cs::kRodsVersion).c_str(), text(cs::kRunId).c_str());
  std::printf("step %lld, t = %g s, %lld particles (walls included), %lld feature contacts, state hash %s\n",
              count(cs::kStep), f.attributeReal(cs::kRoot, cs::kTime), count(cs::kParticles), count(cs::kContacts),
              text(cs::kStateHash).c_str());
  std::printf("continue from it with: rods resume %s\nscene:\n%s", path.c_str(), text(cs::kSceneToml).c_str());
  return 0;
}

int info(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw rods::ConfigError("rods info: '" + path + "' is not a file (give a run file, RUN/run.h5, or a checkpoint)");
  std::unique_ptr<rods::h5::File> file;
  try {
    file = std::make_unique<rods::h5::File>(path, rods::h5::File::ReadOnly);
  } catch (const std::exception& e) {
    throw rods::ConfigError(std::string("rods info: ") + e.what());
  }
  const rods::h5::File& f = *file;
  const auto textOr = [&](const char* name) {
    try {
      return f.attributeText("/", name);
    } catch (const std::exception&) {
      return std::string();
    }
  };
  if (textOr(cs::kFormat) == cs::kFormatName) return checkpointInfo(f, path);
  if (textOr(rs::kProgram) != "rods")
    throw rods::ConfigError("rods info: '" + path + "' is an HDF5 file but not a rods run file or checkpoint");
  std::printf("%s: %s %s, created %s\n", path.c_str(), f.attributeText(rs::kRoot, rs::kProgram).c_str(),
              f.attributeText(rs::kRoot, rs::kVersion).c_str(), f.attributeText(rs::kRoot, rs::kCreated).c_str());
  const auto snaps = f.exists(rs::kSnapshots) ? f.children(rs::kSnapshots) : std::vector<std::string>{};
  std::printf("snapshots: %zu", snaps.size());
  if (!snaps.empty())
    std::printf(" (t = %g .. %g s)", f.attributeReal(schemaPath(rs::kSnapshots, snaps.front()), rs::kTime),
                f.attributeReal(schemaPath(rs::kSnapshots, snaps.back()), rs::kTime));
  const std::string time = schemaPath(rs::kSeries, rs::kSeriesTime);
  std::printf("\nseries rows: %zu\n", f.exists(time) ? f.length(time) : 0);
  if (f.exists(rs::kFinal)) {
    std::printf("final: %lld rods at t = %g s, %zu feature contacts, stopped: %s, wall %.1f s\n",
                static_cast<long long>(f.attributeInt(rs::kFinal, rs::kCount)), f.attributeReal(rs::kFinal, rs::kTime),
                f.length(schemaPath(rs::kFinalContacts, rs::kContactKey)),
                f.attributeText(rs::kFinal, rs::kStopReason).c_str(), f.attributeReal(rs::kFinal, rs::kWallSeconds));
    try {
      std::printf("final step %lld, state hash %s\n", static_cast<long long>(f.attributeInt(rs::kFinal, rs::kStep)),
                  f.attributeText(rs::kFinal, rs::kStateHash).c_str());
    } catch (const std::exception&) {
      // files written before 0.3.0 have no state hash
    }
  } else {
    std::printf("final: none (the run did not finish)\n");
  }
  if (f.exists(rs::kAnalysis)) std::printf("analysis: %s\n", describeAnalysis(readAnalysisRecord(f)).c_str());
  std::printf("scene:\n%s", f.attributeText(rs::kRoot, rs::kSceneToml).c_str());
  return 0;
}

class InfoCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* cmd = app.add_subcommand("info", "summarise a run file");
    cmd->add_option("file", path_, "run file (HDF5)")->required();
    return cmd;
  }
  int run() override { return info(path_); }

 private:
  std::string path_;
};

}  // namespace

std::unique_ptr<Command> infoCommand() { return std::make_unique<InfoCommand>(); }

}  // namespace rods
