#pragma once
/// @file fs_util.hpp
/// File helpers used by every writer: atomic writes (temporary name + rename) and checked reads.
#include <string>
#include <vector>

namespace ag {

/// Writes `bytes` to `path` via `path.tmp.<pid>` and rename, so readers never see a partial file.
/// @throws OutputError naming the path.
void writeFileAtomic(const std::string &path, const std::string &bytes);

/// Creates `dir` (and parents). @throws OutputError if it cannot be created or is not a directory.
void ensureDir(const std::string &dir);

/// A folder written as a whole (`run`'s output folder): everything goes into a staging folder beside the target
/// (`.<name>.tmp.<pid>` in the same parent, so one rename moves it), and commit() renames it onto the target. A run
/// that fails before commit() leaves no new folder, and an existing target exactly as it was: the destructor
/// removes the staging folder and any parent folder it had to create.
///
/// An existing target is swapped with the staging folder in one atomic exchange (renameat2 RENAME_EXCHANGE, or two
/// renames where the file system has no exchange); entries of the old folder the new run did not write (the user's
/// own files, figures of formats not asked for this time) are then moved into the new one, and the rest of the old
/// folder is removed. When the target cannot be renamed (it is the working folder or holds it, it is a mount point,
/// or its parent is not writable) the staging folder is made inside it and commit() renames each entry into place.
class StagedDir {
  public:
    /// Checks `target` (a folder or absent) and creates the staging folder.
    /// @throws OutputError naming `target` when it is a file or cannot be created or written into.
    explicit StagedDir(const std::string &target);
    ~StagedDir();
    StagedDir(const StagedDir &) = delete;
    StagedDir &operator=(const StagedDir &) = delete;

    /// The folder to write into until commit().
    [[nodiscard]] const std::string &path() const { return staging_; }
    /// The folder the results end up in.
    [[nodiscard]] const std::string &target() const { return target_; }
    /// Moves the staged results onto the target. @throws OutputError naming the target.
    void commit();
    /// `message` with the staging folder's path replaced by the target's (for errors raised while writing).
    [[nodiscard]] std::string inTarget(const std::string &message) const;

  private:
    std::string target_;
    std::string staging_;
    std::string abs_;     ///< the target as an absolute path
    bool inside_ = false; ///< staging folder inside the existing target
    bool committed_ = false;
    std::vector<std::string> created_; ///< parent folders created for the staging folder, innermost first
};

/// Reads a whole file. @throws InputError naming the path (missing, a directory, unreadable).
std::string readFile(const std::string &path);

} // namespace ag
