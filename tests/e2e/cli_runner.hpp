#pragma once
// Runs the built `areagraph` binary (AG_CLI) in a child process and captures exit code, stdout and stderr.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace ag::test {

namespace fs = std::filesystem;

struct CliResult {
    int code = -1;
    std::string out;
    std::string err;
    [[nodiscard]] std::vector<std::string> errLines() const {
        std::vector<std::string> lines;
        std::istringstream is(err);
        for (std::string l; std::getline(is, l);) {
            lines.push_back(l);
        }
        return lines;
    }
};

inline std::string readAll(const fs::path &p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream os;
    os << f.rdbuf();
    return os.str();
}

inline void writeAll(const fs::path &p, const std::string &bytes) {
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    f << bytes;
}

/// Single-quotes `s` for /bin/sh.
inline std::string shellQuote(const std::string &s) {
    std::string q = "'";
    for (char c : s) {
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    return q + "'";
}

/// A fresh temporary folder per test, removed at the end.
class TempDir {
  public:
    TempDir() {
        const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name = "ag_test_" + std::to_string(::getpid()) + "_";
        if (info != nullptr) {
            name += std::string(info->test_suite_name()) + "_" + info->name();
        }
        for (char &c : name) {
            if (c == '/') {
                c = '_';
            }
        }
        path_ = fs::temp_directory_path() / name;
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
        fs::remove_all(path_, ec);
    }
    TempDir(const TempDir &) = delete;
    TempDir &operator=(const TempDir &) = delete;
    [[nodiscard]] const fs::path &path() const { return path_; }
    [[nodiscard]] std::string operator/(const std::string &rel) const { return (path_ / rel).string(); }

  private:
    fs::path path_;
};

/// Runs `AG_CLI args...` (each argument quoted) in `cwd` (if given), capturing both streams.
inline CliResult runCli(const std::vector<std::string> &args, const std::string &cwd = "") {
    static int counter = 0;
    std::string capName = "ag_cli_capture_"; // built by appending: GCC 12 warns falsely on "lit" + string&&
    capName += std::to_string(::getpid());
    capName += '_';
    capName += std::to_string(counter++);
    const fs::path cap = fs::temp_directory_path() / capName;
    std::string cmd;
    if (!cwd.empty()) {
        cmd.append("cd ").append(shellQuote(cwd)).append(" && ");
    }
    cmd.append(shellQuote(AG_CLI));
    for (const std::string &a : args) {
        cmd.append(" ").append(shellQuote(a));
    }
    cmd.append(" >").append(shellQuote(cap.string() + ".out"));
    cmd.append(" 2>").append(shellQuote(cap.string() + ".err")).append(" </dev/null");
    const int status = std::system(cmd.c_str());
    CliResult r;
    if (status != -1 && WIFEXITED(status)) {
        r.code = WEXITSTATUS(status);
    } else if (status != -1 && WIFSIGNALED(status)) {
        r.code = 128 + WTERMSIG(status);
    }
    r.out = readAll(cap.string() + ".out");
    r.err = readAll(cap.string() + ".err");
    std::error_code ec;
    fs::remove(cap.string() + ".out", ec);
    fs::remove(cap.string() + ".err", ec);
    return r;
}

inline std::string describe(const CliResult &r) {
    return "exit " + std::to_string(r.code) + "\n--- stdout:\n" + r.out + "\n--- stderr:\n" + r.err;
}

inline std::string mapPath(const std::string &file) {
    return std::string(AG_SOURCE_DIR) + "/maps/" + file;
}

/// PNG header fields: width, height, bit depth, colour type (0 = grey). Returns false if not a PNG.
struct PngHeader {
    uint32_t width = 0;
    uint32_t height = 0;
    int bitDepth = 0;
    int colourType = -1;
};
inline bool readPngHeader(const std::string &bytes, PngHeader &h) {
    static const std::string sig = "\x89PNG\r\n\x1a\n";
    if (bytes.size() < 33 || bytes.compare(0, 8, sig) != 0 || bytes.compare(12, 4, "IHDR") != 0) {
        return false;
    }
    auto u32 = [&](size_t o) {
        return (static_cast<uint32_t>(static_cast<uint8_t>(bytes[o])) << 24) |
               (static_cast<uint32_t>(static_cast<uint8_t>(bytes[o + 1])) << 16) |
               (static_cast<uint32_t>(static_cast<uint8_t>(bytes[o + 2])) << 8) |
               static_cast<uint32_t>(static_cast<uint8_t>(bytes[o + 3]));
    };
    h.width = u32(16);
    h.height = u32(20);
    h.bitDepth = static_cast<uint8_t>(bytes[24]);
    h.colourType = static_cast<uint8_t>(bytes[25]);
    return true;
}

/// Parses a JSON file; fails the test (and returns null) if it does not parse.
inline nlohmann::json readJson(const std::string &path) {
    const std::string text = readAll(path);
    nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << path << " does not parse as JSON";
    return j.is_discarded() ? nlohmann::json() : j;
}

} // namespace ag::test
