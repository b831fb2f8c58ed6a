#pragma once
/// @file fs_util.hpp
/// File helpers used by every writer: atomic writes (temporary name + rename) and checked reads.
#include <string>

namespace ag {

/// Writes `bytes` to `path` via `path.tmp.<pid>` and rename, so readers never see a partial file.
/// @throws OutputError naming the path.
void writeFileAtomic(const std::string &path, const std::string &bytes);

/// Creates `dir` (and parents). @throws OutputError if it cannot be created or is not a directory.
void ensureDir(const std::string &dir);

/// Reads a whole file. @throws InputError naming the path (missing, a directory, unreadable).
std::string readFile(const std::string &path);

} // namespace ag
