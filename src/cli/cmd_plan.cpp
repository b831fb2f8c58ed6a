// areagraph plan / bench-plan (issue 4). Not yet implemented.
#include "commands.hpp"
namespace ag::cli {
void registerPlan(CLI::App &) {}
} // namespace ag::cli
