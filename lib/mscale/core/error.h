// Typed errors of whole operations; the CLI maps them to exit codes (DESIGN §2, §5).
#pragma once
#include <stdexcept>
#include <string>

namespace mscale {

/// Base of every error mscale throws. `exitCode()` is what the CLI returns:
/// 2 for bad usage or bad input, 1 for failures while running (I/O, numerics).
class Error : public std::runtime_error {
 public:
  Error(const std::string& what, int exitCode) : std::runtime_error(what), exitCode_(exitCode) {}
  int exitCode() const { return exitCode_; }

 private:
  int exitCode_;
};

/// The input is malformed or unsupported. The message names the file, the record or line
/// (when known) and the problem, e.g. "scan.ply: vertex 12: expected 3 values, got 2".
class InputError : public Error {
 public:
  InputError(const std::string& file, const std::string& problem)
      : Error(file.empty() ? problem : file + ": " + problem, 2) {}
};

/// A command line or option combination that cannot work; refused before any work starts.
class UsageError : public Error {
 public:
  explicit UsageError(const std::string& problem) : Error(problem, 2) {}
};

/// Reading or writing failed for a reason outside the input's content (disk, permissions).
class IoError : public Error {
 public:
  IoError(const std::string& file, const std::string& problem)
      : Error(file.empty() ? problem : file + ": " + problem, 1) {}
};

/// A numerical breakdown of a whole operation (per-point kernels return a status instead).
class NumericalError : public Error {
 public:
  explicit NumericalError(const std::string& problem) : Error(problem, 1) {}
};

/// Thrown by an Interrupter when a long operation is cancelled (e.g. SIGINT).
class Interrupted : public Error {
 public:
  Interrupted() : Error("interrupted", 1) {}
};

}  // namespace mscale
