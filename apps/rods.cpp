// rods: the command-line program. `rods deposit SCENE.toml` runs the paper's deposition protocol;
// `rods resume RUN_DIR` continues it from a checkpoint; `rods analyze RUN.h5` measures the final
// packing; `rods info RUN.h5` summarises a run file; `rods campaign` runs a grid of depositions;
// `rods bench` times the step. Each command is in apps/commands/; this file parses and maps
// failures to exit statuses.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <vector>

#include "checkpoint.hpp"
#include "commands/command.hpp"
#include "deposition_run.hpp"
#include "scene_config.hpp"
#include "stop_signals.hpp"

namespace {

// Runs a command and maps its failure to the exit status: 2 bad input or a busy folder, 3 no
// usable checkpoint, 4 a guard stopped the run, 128 + signal interrupted, 1 anything else (5, a
// run that did not settle, comes from the command).
int run(rods::Command& command) {
  const auto error = [](const std::exception& e, int status) {
    std::cerr << "rods: error: " << e.what() << "\n";
    return status;
  };
  try {
    return command.run();
  } catch (const rods::Interrupted& e) {
    std::cerr << "rods: interrupted (signal " << e.signal << "): " << e.what() << "\n";
    return 128 + e.signal;
  } catch (const rods::RunUnstable& e) {
    return error(e, 4);
  } catch (const rods::CheckpointError& e) {
    return error(e, 3);
  } catch (const rods::ConfigError& e) {
    return error(e, 2);
  } catch (const std::exception& e) {
    return error(e, 1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rods: 2D DEM of cohesive elongated grains (Hidalgo, Kadau, Kanzaki & Herrmann)"};
  app.require_subcommand(1);
  std::vector<std::unique_ptr<rods::Command>> commands;
  commands.push_back(rods::depositCommand());
  commands.push_back(rods::resumeCommand());
  commands.push_back(rods::analyzeCommand());
  commands.push_back(rods::campaignCommand());
  commands.push_back(rods::benchCommand());
  commands.push_back(rods::infoCommand());
  std::vector<CLI::App*> subcommands;
  for (const auto& c : commands) subcommands.push_back(c->add(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help or the error
    return code == 0 ? 0 : 2;      // every usage error: 2, like a bad scene
  }
  for (std::size_t k = 0; k < commands.size(); ++k)
    if (*subcommands[k]) return run(*commands[k]);
  return 0;
}
