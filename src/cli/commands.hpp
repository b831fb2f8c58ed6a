#pragma once
// Sub-command registration. Each command lives in its own cmd_*.cpp and registers its options and a
// callback on the CLI11 app; callbacks throw ag::Error subclasses, which main maps to exit codes.
#include <CLI/CLI.hpp>

namespace ag::cli {

void registerRun(CLI::App &app);   // cmd_run.cpp     areagraph run
void registerEval(CLI::App &app);  // cmd_eval.cpp    areagraph eval
void registerPlan(CLI::App &app);  // cmd_plan.cpp    areagraph plan, areagraph bench-plan
void registerSweep(CLI::App &app); // cmd_sweep.cpp   areagraph sweep, areagraph gallery

} // namespace ag::cli
