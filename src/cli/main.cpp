// areagraph command line: argument parsing and exit codes only.
#include "ag/errors.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "heap_pages.hpp"

#include <exception>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char **argv) {
    const ag::cli::ProcessStart start = ag::cli::measureProcessStart(); // for run's `startup` timing
    ag::cli::tuneHeap();                      // glibc's heap for grid-sized buffers (heap_pages.hpp)
    const ag::cli::ArenaAdvisor arenaAdvisor; // and the TBB worker threads' heaps
    CLI::App app{"areagraph: occupancy grid map -> Area Graph, Passage Graph, figures and reports"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "areagraph 0.1.0");
    ag::cli::registerRun(app, start);
    ag::cli::registerEval(app);
    ag::cli::registerPlan(app);
    ag::cli::registerSweep(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp &e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp &e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion &e) {
        return app.exit(e);
    } catch (const CLI::ExtrasError &e) {
        // CLI11 lists the unexpected arguments last one first; say them in the order they were typed.
        const std::vector<std::string> extras = app.remaining(true);
        std::string msg = e.what();
        if (!extras.empty()) {
            msg = extras.size() > 1 ? "The following arguments were not expected:"
                                    : "The following argument was not expected:";
            for (const std::string &a : extras) {
                msg += " " + a;
            }
        }
        std::cerr << "error: " << msg << " (see --help)\n";
        return static_cast<int>(ag::ExitCode::kUsage);
    } catch (const CLI::ParseError &e) {
        std::cerr << "error: " << e.what() << " (see --help)\n";
        return static_cast<int>(ag::ExitCode::kUsage);
    } catch (const ag::Error &e) {
        std::cerr << "error: " << e.what() << "\n";
        return static_cast<int>(e.code());
    } catch (const std::bad_alloc &) {
        std::cerr << "error: out of memory (raise or lower map.max_memory_gib / map.max_megapixels)\n";
        return static_cast<int>(ag::ExitCode::kTooLarge);
    } catch (const std::exception &e) {
        std::cerr << "error: internal: " << e.what() << "\n";
        return static_cast<int>(ag::ExitCode::kInternal);
    }
    return 0;
}
