// ag_floorgen --out DIR [--seed S=1] [--count N=1] [--first K=0] [--family NAME] [--max-mp 2.0]
#include "floorgen.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <system_error>

namespace {

int usage(const std::string &msg) {
    std::fprintf(stderr, "error: %s\n", msg.c_str());
    return 2;
}

bool parseU64(const std::string &s, unsigned long long &v) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 19)
        return false;
    v = std::stoull(s);
    return true;
}

} // namespace

int main(int argc, char **argv) {
    std::string out, family;
    unsigned long long seed = 1, count = 1, first = 0;
    double maxMp = 2.0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::printf("usage: ag_floorgen --out DIR [--seed S=1] [--count N=1] [--first K=0] [--family NAME] "
                        "[--max-mp 2.0]\nfamilies:");
            for (const auto &f : floorgen::families())
                std::printf(" %s", f.c_str());
            std::printf("\n");
            return 0;
        }
        if (a != "--out" && a != "--seed" && a != "--count" && a != "--first" && a != "--family" && a != "--max-mp")
            return usage("unknown argument '" + a + "'");
        if (i + 1 >= argc)
            return usage(a + " needs a value");
        const std::string v = argv[++i];
        if (a == "--out") {
            out = v;
        } else if (a == "--family") {
            family = v;
        } else if (a == "--max-mp") {
            try {
                std::size_t used = 0;
                maxMp = std::stod(v, &used);
                if (used != v.size() || !(maxMp > 0) || maxMp > 1000)
                    return usage("--max-mp must be a number in (0, 1000], got '" + v + "'");
            } catch (const std::exception &) {
                return usage("--max-mp must be a number in (0, 1000], got '" + v + "'");
            }
        } else {
            unsigned long long x = 0;
            if (!parseU64(v, x))
                return usage(a + " must be a non-negative integer, got '" + v + "'");
            (a == "--seed" ? seed : a == "--count" ? count : first) = x;
        }
    }
    if (out.empty())
        return usage("--out DIR is required");
    if (count < 1 || count > 100000)
        return usage("--count must be in [1, 100000]");
    if (first + count > 10000)
        return usage("--first + --count must be at most 10000 (4-digit map indices)");
    if (!family.empty()) {
        bool known = false;
        for (const auto &f : floorgen::families())
            known = known || f == family;
        if (!known)
            return usage("unknown --family '" + family + "' (see --help)");
    }
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec || !std::filesystem::is_directory(out)) {
        std::fprintf(stderr, "error: cannot create output folder '%s'\n", out.c_str());
        return 4;
    }
    try {
        for (unsigned long long i = first; i < first + count; ++i) {
            const auto m = floorgen::generate(seed, static_cast<int>(i), family, maxMp);
            floorgen::write(m, out);
            std::printf("%s %dx%d res %.3g rooms %d family %s\n", m.name.c_str(), m.pgm.cols, m.pgm.rows, m.resolution,
                        m.rooms, m.family.c_str());
            std::fflush(stdout);
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return 0;
}
