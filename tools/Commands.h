#pragma once
// Subcommands of the quadcage program. Each adds itself to the CLI11 app and sets
// `run` to the function that executes it after parsing.
#include <CLI/CLI.hpp>
#include <functional>

namespace quadcage::cli {

// Exit codes (documented in README).
enum ExitCode { kOk = 0, kBadInput = 1, kUsage = 2, kInternal = 3 };

using RunFunction = std::function<int()>;

void addInfoCommand(CLI::App& app, RunFunction& run);
void addSubdivCommand(CLI::App& app, RunFunction& run);
void addFieldCommand(CLI::App& app, RunFunction& run);
void addParamCommand(CLI::App& app, RunFunction& run);
void addStatsCommand(CLI::App& app, RunFunction& run);
void addRemeshCommand(CLI::App& app, RunFunction& run);
void addBakeCommand(CLI::App& app, RunFunction& run);
void addReportCommand(CLI::App& app, RunFunction& run);
void addCombCommand(CLI::App& app, RunFunction& run);
void addEditCommand(CLI::App& app, RunFunction& run);

}  // namespace quadcage::cli
