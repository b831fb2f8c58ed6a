#pragma once
// Shared helpers of the libFuzzer targets: the only acceptable failure for any input is an ag::Error
// (which `main` turns into one stderr line and an exit code). Anything else escaping is a finding.
#include "ag/errors.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <unistd.h>

namespace ag::fuzz {

/// Runs `f`, accepting ag::Error; aborts (a libFuzzer crash) on any other exception.
template <class F> void expectOnlyAgErrors(F &&f) {
    try {
        f();
    } catch (const ag::Error &) {
        // expected for bad input
    } catch (const std::exception &e) {
        std::fprintf(stderr, "fuzz: escaped non-ag exception: %s\n", e.what());
        std::abort();
    } catch (...) {
        std::fprintf(stderr, "fuzz: escaped unknown exception\n");
        std::abort();
    }
}

/// A per-process scratch folder for targets whose API takes a path.
inline const std::string &scratchDir() {
    static const std::string dir = [] {
        const char *tmp = std::getenv("TMPDIR");
        std::string d = std::string(tmp != nullptr ? tmp : "/tmp") + "/ag-fuzz-" + std::to_string(::getpid());
        std::string cmd = "mkdir -p '" + d + "'";
        if (std::system(cmd.c_str()) != 0) {
            std::abort();
        }
        return d;
    }();
    return dir;
}

inline void writeBytes(const std::string &path, const uint8_t *data, size_t size) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char *>(data), static_cast<std::streamsize>(size));
    if (!f) {
        std::abort();
    }
}

} // namespace ag::fuzz
