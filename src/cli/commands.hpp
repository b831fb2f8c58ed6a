#pragma once
// Sub-command registration. Each command lives in its own cmd_*.cpp and registers its options and a
// callback on the CLI11 app; callbacks throw ag::Error subclasses, which main maps to exit codes.
#include "cli_util.hpp"

#include <CLI/CLI.hpp>

namespace ag::cli {

// cmd_run.cpp areagraph run (`start`: when the process started, for its `startup` timing)
void registerRun(CLI::App &app, const ProcessStart &start);
void registerEval(CLI::App &app);  // cmd_eval.cpp    areagraph eval
void registerPlan(CLI::App &app);  // cmd_plan.cpp    areagraph plan, areagraph bench-plan
void registerSweep(CLI::App &app); // cmd_sweep.cpp   areagraph sweep, areagraph gallery

} // namespace ag::cli
