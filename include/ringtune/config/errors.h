/// \file
/// The library's error types. Every ringtune library throws only these (and std::bad_alloc);
/// no library source throws a standard exception type (.ci/run checks it);
/// each what() is the whole message, ready to show a person. A front end maps them to its own
/// conventions (the ringtune CLI: ConfigError, OutputError and ResumeError, DamagedJournalError
/// included, exit 2; IoError exits 1).
#pragma once

#include <stdexcept>
#include <string>

namespace ringtune {

/// Base of every ringtune error: catch `const ringtune::Error&` to handle them all.
class Error : public std::runtime_error {
 public:
  /// An error whose what() is `what`, the whole message.
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// A config (or gains, or an override) the user wrote is wrong. The message names the JSON
/// path, the value and the rule it breaks, e.g. "tuner.bounds.mu1: min 5 > max 1".
class ConfigError : public Error {
 public:
  /// An error whose what() is `what`, the whole message.
  explicit ConfigError(const std::string& what) : Error(what) {}
};

/// Reading or writing a file failed (unwritable directory, full disk, ...). Names the path.
class IoError : public Error {
 public:
  /// An error whose what() is `what`, the whole message.
  explicit IoError(const std::string& what) : Error(what) {}
};

/// An output path that ringtune refuses to write: not a regular file (a directory, a device,
/// a FIFO, a socket, a symlink), an input of the same run, or a journal that is in use by
/// another run or would be clobbered. Nothing was written.
class OutputError : public Error {
 public:
  /// An error whose what() is `what`, the whole message.
  explicit OutputError(const std::string& what) : Error(what) {}
};

/// A journal cannot be resumed by this run: a different config, seed, budget or build, or a
/// journal that does not match the run's evaluations.
class ResumeError : public Error {
 public:
  /// An error whose what() is `what`, the whole message.
  explicit ResumeError(const std::string& what) : Error(what) {}
};

/// A journal that ringtune could not have written: a damaged line before its last (a blank
/// line, cut bytes, bad UTF-8), or a record whose values are out of what an evaluation gives
/// (a negative or non-finite metric, counts beyond the batch). The message names the journal,
/// the line and the field; the journal is left as it was.
class DamagedJournalError : public ResumeError {
 public:
  /// An error whose what() is `what`, the whole message.
  explicit DamagedJournalError(const std::string& what) : ResumeError(what) {}
};

/// A caller broke a function's documented precondition (e.g. vectors of different sizes, a
/// NaN where a number is required). Names the function and the argument.
class InvalidArgument : public Error {
 public:
  /// An error whose what() is `what`, the whole message.
  explicit InvalidArgument(const std::string& what) : Error(what) {}
};

/// An invariant of ringtune's own broke (a bug, or a peer process that broke the protocol):
/// the message says which; please report it.
class InternalError : public Error {
 public:
  /// An error whose what() is `what`, the whole message.
  explicit InternalError(const std::string& what) : Error(what) {}
};

}  // namespace ringtune
