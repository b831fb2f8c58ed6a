// areagraph command line: argument parsing and exit codes only.
#include "ag/errors.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

#include <exception>
#include <iostream>
#include <malloc.h>
#include <string>
#include <vector>

int main(int argc, char **argv) {
    const ag::cli::ProcessStart start = ag::cli::measureProcessStart(); // for run's `startup` timing
    // The stages allocate and free many grid-sized buffers (a few MB each). glibc serves those above its mmap
    // threshold (128 KiB at first) with fresh mappings and unmaps them when freed, so every buffer costs a page
    // fault per 4 KiB touched, which on this kind of virtual machine was a tenth of a run's time (perf: kernel
    // page-fault handling). Up to 32 MiB (glibc's largest threshold) they now come from the heap and freed memory
    // is kept for the next buffer: the default run on lab_d_scan 258 -> 223 ms (pipeline 130 -> 106 ms), peak
    // memory about the same (the largest buffers are alive at once anyway).
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    mallopt(M_TOP_PAD, 16 << 20);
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
