#pragma once
// One subcommand of the rods program: it adds its options to the parser and, when chosen, runs.
// rods.cpp holds the list and maps failures to exit statuses; each command lives in its own file.
#include <CLI/CLI.hpp>

#include <memory>
#include <vector>

namespace rods {

class Command {
 public:
  virtual ~Command() = default;
  // Adds the subcommand and its options to `app`; returns it (chosen when *it is true).
  virtual CLI::App* add(CLI::App& app) = 0;
  // Runs the parsed command; returns the exit status (failures throw: rods.cpp maps them).
  virtual int run() = 0;
};

std::unique_ptr<Command> depositCommand();
std::unique_ptr<Command> resumeCommand();
std::unique_ptr<Command> analyzeCommand();
std::unique_ptr<Command> campaignCommand();
std::unique_ptr<Command> benchCommand();
std::unique_ptr<Command> infoCommand();

}  // namespace rods
