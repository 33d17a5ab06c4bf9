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

/// Thrown by checkInterrupt() when a long operation is cancelled. After a signal the exit code
/// is the shell's 128 + signal (130 for SIGINT, 143 for SIGTERM), so scripts can tell a stop
/// from a failure.
class Interrupted : public Error {
 public:
  explicit Interrupted(int signal = 0)
      : Error(signal == 2 ? "interrupted by SIGINT" : signal == 15 ? "interrupted by SIGTERM" : "interrupted",
              signal > 0 ? 128 + signal : 1),
        signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// This process of a distributed run stops because a step failed on some rank. On rank 0 it
/// carries the failed rank's message ("rank 2: ..."), which the CLI prints; on the other ranks
/// it carries none and the CLI prints nothing: a bad input gives one message, not one per rank.
class StoppedByPeer : public Error {
 public:
  StoppedByPeer(int exitCode, const std::string& message)
      : Error(message.empty() ? "stopped: another rank failed" : message, exitCode), silent_(message.empty()) {}
  bool silent() const { return silent_; }

 private:
  bool silent_;
};

}  // namespace mscale
