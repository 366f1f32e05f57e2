#pragma once
// The osteomesh-cli subcommands. Each returns the process exit status: 0 success, 2 bad input
// (one line on stderr), 1 internal error, 130 cancelled.
#include <string>
#include <vector>

namespace osteo::cli {

using Argv = std::vector<std::string>;

int infoCommand(const Argv& args);
int seriesCommand(const Argv& args);
int convertCommand(const Argv& args);
int phantomCommand(const Argv& args);
int segmentCommand(const Argv& args);
int runCommand(const Argv& args);
int meshCommand(const Argv& args);
int diceCommand(const Argv& args);
int presetsCommand(const Argv& args);
int stagesCommand(const Argv& args);  // every recipe stage and parameter, with defaults, ranges and help
int replayCommand(const Argv& args);
int batchCommand(const Argv& args);  // one recipe over a manifest of scans; SLURM arrays

}  // namespace osteo::cli
