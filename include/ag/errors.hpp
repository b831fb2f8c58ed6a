#pragma once
/// @file errors.hpp
/// Error types thrown at the boundaries; only `main` catches them and maps them to exit codes.
#include <stdexcept>
#include <string>

namespace ag {

/// Process exit codes (documented in README).
enum class ExitCode : int {
    kOk = 0,
    kInternal = 1, ///< broken invariant / unexpected failure
    kUsage = 2,    ///< bad command line or bad parameter/config/style
    kInput = 3,    ///< bad input data (map file, YAML, image, ground truth)
    kOutput = 4,   ///< output cannot be written
    kNoPath = 5,   ///< plan: goal unreachable from start
    kBadQuery = 6, ///< plan: start/goal outside the map or in an obstacle
    kTooLarge = 7, ///< map exceeds the configured size/memory limit
};

/// Base of all errors the tool reports; carries its exit code.
class Error : public std::runtime_error {
  public:
    Error(ExitCode code, const std::string &msg) : std::runtime_error(msg), code_(code) {}
    [[nodiscard]] ExitCode code() const { return code_; }

  private:
    ExitCode code_;
};

/// Bad command line, parameter, config or style value. Message names the key.
struct UsageError : Error {
    explicit UsageError(const std::string &m) : Error(ExitCode::kUsage, m) {}
};
/// Bad input data. Message names the file.
struct InputError : Error {
    explicit InputError(const std::string &m) : Error(ExitCode::kInput, m) {}
};
/// Output cannot be written. Message names the path.
struct OutputError : Error {
    explicit OutputError(const std::string &m) : Error(ExitCode::kOutput, m) {}
};
/// Broken invariant.
struct InternalError : Error {
    explicit InternalError(const std::string &m) : Error(ExitCode::kInternal, m) {}
};
/// Start/goal outside the map or in an obstacle.
struct QueryError : Error {
    explicit QueryError(const std::string &m) : Error(ExitCode::kBadQuery, m) {}
};
/// Map exceeds the configured limit.
struct TooLargeError : Error {
    explicit TooLargeError(const std::string &m) : Error(ExitCode::kTooLarge, m) {}
};

} // namespace ag
