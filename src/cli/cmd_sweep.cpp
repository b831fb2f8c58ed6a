// areagraph sweep / gallery (issue 5). Not yet implemented.
#include "commands.hpp"
namespace ag::cli {
void registerSweep(CLI::App &) {}
} // namespace ag::cli
