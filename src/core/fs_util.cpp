#include "ag/fs_util.hpp"

#include "ag/errors.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>
#include <vector>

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

namespace {

/// The component of `dir`'s ancestors that is a file (blocks creating `dir`), or empty.
std::string blockingFile(const fs::path &dir) {
    for (fs::path cur = dir.parent_path(); !cur.empty(); cur = cur.parent_path()) {
        std::error_code ec;
        if (fs::exists(cur, ec) && !fs::is_directory(cur, ec)) {
            return cur.string();
        }
        if (cur == cur.parent_path()) {
            break;
        }
    }
    return {};
}

/// True when `dir` is the working folder or one of its ancestors: renaming it would move the caller's shell.
bool holdsWorkingDir(const fs::path &dir) {
    std::error_code ec;
    for (fs::path cur = fs::current_path(ec); !ec && !cur.empty(); cur = cur.parent_path()) {
        std::error_code ec2;
        if (fs::equivalent(cur, dir, ec2)) {
            return true;
        }
        if (cur == cur.parent_path()) {
            break;
        }
    }
    return false;
}

/// True when `dir` is on another device than its parent (a mount point; also true for "/").
bool isMountPoint(const fs::path &dir, const fs::path &parent) {
    struct stat a {};
    struct stat b {};
    if (::stat(dir.c_str(), &a) != 0 || ::stat(parent.c_str(), &b) != 0) {
        return true;
    }
    return a.st_dev != b.st_dev || a.st_ino == b.st_ino;
}

/// Swaps two folders atomically; two renames (through `spare`) where the file system cannot exchange.
/// Afterwards `a` holds what `b` held and vice versa. @return errno, or 0.
int exchangeDirs(const std::string &a, const std::string &b, const std::string &spare) {
    if (::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0) {
        return 0;
    }
    if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) {
        return errno;
    }
    if (std::rename(b.c_str(), spare.c_str()) != 0) {
        return errno;
    }
    if (std::rename(a.c_str(), b.c_str()) != 0) {
        const int err = errno;
        std::rename(spare.c_str(), b.c_str());
        return err;
    }
    if (std::rename(spare.c_str(), a.c_str()) != 0) {
        return errno;
    }
    return 0;
}

} // namespace

StagedDir::StagedDir(const std::string &target) : target_(target) {
    while (target_.size() > 1 && target_.back() == '/') {
        target_.pop_back();
    }
    if (target_.empty()) {
        throw OutputError("cannot create directory '': empty path");
    }
    const fs::path abs = fs::absolute(target_).lexically_normal();
    fs::path dir = abs;
    if (!dir.has_filename() && dir.has_parent_path() && dir != dir.root_path()) {
        dir = dir.parent_path(); // "a/b/" normalised
    }
    const fs::path parent = dir.parent_path();
    const std::string pid = std::to_string(::getpid());
    std::error_code ec;
    if (fs::exists(dir, ec)) {
        if (!fs::is_directory(dir, ec)) {
            throw OutputError("cannot create directory " + target_ + ": a file of that name exists");
        }
        if (::access(dir.c_str(), W_OK | X_OK) != 0) {
            throw OutputError("cannot write into " + target_ + ": " + errnoText(errno));
        }
        inside_ = holdsWorkingDir(dir) || isMountPoint(dir, parent) || ::access(parent.c_str(), W_OK | X_OK) != 0;
    } else {
        if (const std::string file = blockingFile(dir); !file.empty()) {
            throw OutputError("cannot create directory " + target_ + ": " + file + " is not a directory");
        }
        std::vector<fs::path> missing;
        for (fs::path cur = parent; !cur.empty() && !fs::exists(cur, ec); cur = cur.parent_path()) {
            missing.push_back(cur);
            if (cur == cur.parent_path()) {
                break;
            }
        }
        for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
            if (::mkdir(it->c_str(), 0777) != 0 && errno != EEXIST) {
                const int err = errno;
                for (const std::string &c : created_) {
                    ::rmdir(c.c_str());
                }
                throw OutputError("cannot create directory " + target_ + ": " + errnoText(err));
            }
            created_.insert(created_.begin(), it->string());
        }
    }
    // Built by appending: gcc 12's -Wrestrict warns (falsely) on "." + std::string&& here.
    std::string stagingName = inside_ ? std::string(".areagraph") : std::string(".");
    if (!inside_) {
        stagingName += dir.filename().string();
    }
    stagingName += ".tmp.";
    stagingName += pid;
    const fs::path staging = inside_ ? dir / stagingName : parent / stagingName;
    fs::remove_all(staging, ec); // a leftover of a killed process with the same pid
    if (::mkdir(staging.c_str(), 0777) != 0) {
        const int err = errno;
        for (const std::string &c : created_) {
            ::rmdir(c.c_str());
        }
        created_.clear();
        throw OutputError("cannot create directory " + target_ + ": " + errnoText(err));
    }
    staging_ = staging.string();
    abs_ = dir.string();
}

StagedDir::~StagedDir() {
    if (committed_) {
        return;
    }
    std::error_code ec;
    fs::remove_all(staging_, ec);
    for (const std::string &c : created_) {
        ::rmdir(c.c_str()); // only if still empty
    }
}

void StagedDir::commit() {
    std::error_code ec;
    const std::string pid = std::to_string(::getpid());
    if (inside_) {
        // Each entry renamed into place, areagraph.json last, so a reader that sees the new one sees the rest.
        std::vector<fs::path> entries;
        for (const auto &e : fs::directory_iterator(staging_)) {
            entries.push_back(e.path());
        }
        std::stable_partition(entries.begin(), entries.end(),
                              [](const fs::path &p) { return p.filename() != "areagraph.json"; });
        for (const fs::path &e : entries) {
            const fs::path dest = fs::path(abs_) / e.filename();
            int err = 0;
            if (fs::is_directory(e, ec) && fs::is_directory(dest, ec)) {
                err = exchangeDirs(e.string(), dest.string(), dest.string() + ".old." + pid);
                if (err == 0) {
                    fs::remove_all(e, ec);
                }
            } else if (std::rename(e.c_str(), dest.c_str()) != 0) {
                err = errno;
            }
            if (err != 0) {
                throw OutputError("cannot write " + target_ + "/" + e.filename().string() + ": " + errnoText(err));
            }
        }
        fs::remove_all(staging_, ec);
        committed_ = true;
        return;
    }
    if (!fs::exists(abs_, ec)) {
        if (std::rename(staging_.c_str(), abs_.c_str()) != 0) {
            throw OutputError("cannot write " + target_ + ": rename failed: " + errnoText(errno));
        }
        committed_ = true;
        return;
    }
    const fs::path old = fs::path(staging_);
    const int err = exchangeDirs(staging_, abs_, abs_ + ".old." + pid);
    if (err != 0) {
        throw OutputError("cannot write " + target_ + ": rename failed: " + errnoText(err));
    }
    committed_ = true;
    // The old folder is now at the staging path: keep what the new run did not write, drop the rest.
    std::vector<fs::path> kept;
    for (const auto &e : fs::directory_iterator(old, ec)) {
        if (!fs::exists(fs::symlink_status(fs::path(abs_) / e.path().filename(), ec))) {
            kept.push_back(e.path());
        }
    }
    for (const fs::path &e : kept) {
        const fs::path dest = fs::path(abs_) / e.filename();
        if (std::rename(e.c_str(), dest.c_str()) != 0) {
            throw OutputError("cannot move " + e.string() + " into " + target_ + ": " + errnoText(errno) +
                              " (the previous results are kept in " + old.string() + ")");
        }
    }
    fs::remove_all(old, ec);
}

std::string StagedDir::inTarget(const std::string &message) const {
    std::string out = message;
    for (size_t at = out.find(staging_); !staging_.empty() && at != std::string::npos; at = out.find(staging_, at)) {
        out.replace(at, staging_.size(), target_);
        at += target_.size();
    }
    return out;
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
