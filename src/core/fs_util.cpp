#include "ag/fs_util.hpp"

#include "ag/errors.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <unistd.h>

namespace ag {

namespace fs = std::filesystem;

namespace {

std::string errnoText(int err) {
    return std::strerror(err);
}

} // namespace

void writeFileAtomic(const std::string &path, const std::string &bytes) {
    if (path.empty()) {
        throw OutputError("cannot write '': empty output path");
    }
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        throw OutputError("cannot write " + path + ": it is a directory");
    }
    const fs::path target(path);
    const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
    if (fs::exists(parent, ec) && !fs::is_directory(parent, ec)) {
        throw OutputError("cannot write " + path + ": " + parent.string() + " is not a directory");
    }
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    std::FILE *f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) {
        throw OutputError("cannot write " + path + ": " + errnoText(errno));
    }
    const size_t written = bytes.empty() ? 0 : std::fwrite(bytes.data(), 1, bytes.size(), f);
    const int writeErr = written == bytes.size() ? 0 : errno;
    const bool flushed = std::fflush(f) == 0;
    const int flushErr = flushed ? 0 : errno;
    const bool closed = std::fclose(f) == 0;
    if (written != bytes.size() || !flushed || !closed) {
        std::remove(tmp.c_str());
        const int err = writeErr != 0 ? writeErr : (flushErr != 0 ? flushErr : EIO);
        throw OutputError("cannot write " + path + ": " + errnoText(err));
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        std::remove(tmp.c_str());
        throw OutputError("cannot write " + path + ": rename failed: " + errnoText(err));
    }
}

void ensureDir(const std::string &dir) {
    if (dir.empty()) {
        throw OutputError("cannot create directory '': empty path");
    }
    std::error_code ec;
    if (fs::is_directory(dir, ec)) {
        if (::access(dir.c_str(), W_OK | X_OK) != 0) {
            throw OutputError("cannot write into " + dir + ": " + errnoText(errno));
        }
        return;
    }
    if (fs::exists(dir, ec)) {
        throw OutputError("cannot create directory " + dir + ": a file of that name exists");
    }
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
        // Name the component that blocks creation when it is a file.
        fs::path p(dir);
        for (fs::path cur = p.parent_path(); !cur.empty(); cur = cur.parent_path()) {
            std::error_code ec2;
            if (fs::exists(cur, ec2) && !fs::is_directory(cur, ec2)) {
                throw OutputError("cannot create directory " + dir + ": " + cur.string() + " is not a directory");
            }
            if (cur == cur.parent_path()) {
                break;
            }
        }
        throw OutputError("cannot create directory " + dir + ": " + (ec ? ec.message() : std::string("failed")));
    }
}

std::string readFile(const std::string &path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
        throw InputError(path + ": file not found");
    }
    if (fs::is_directory(path, ec)) {
        throw InputError(path + ": is a directory, expected a file");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw InputError(path + ": cannot read: " + errnoText(errno));
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) {
        throw InputError(path + ": read error");
    }
    return ss.str();
}

} // namespace ag
