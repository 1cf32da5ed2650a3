/// \file
/// The append-only evaluation journal behind --resume.
///
/// Line 1 is the header (the run's identity: resolved config, tool and build); every further
/// line is one finished evaluation {"id", "gains", "aggregate", "settled", "diverged"[,
/// "residuals"]}. Lines are read with ParseJsonText's rules (ringtune/config/json.h).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ringtune/eval/batch.h"

namespace ringtune {

/// The largest journal a resume reads: 4 GiB (a regular file's size is checked before reading).
constexpr size_t kMaxJournalBytes = size_t{4} << 30;

/// The records of a journal's text (what a resume replays), checked line by line: the header
/// must equal `header` (ResumeError otherwise). Only the last line can be torn by a kill: a
/// last line without its newline, or a last line that is blank or not JSON, is dropped and
/// described in *torn (empty if none). A blank or unparseable line before the last, or a
/// record ringtune could not have written (a missing or unknown key, a value of the wrong
/// type, a negative or non-finite metric, ids out of order), is a DamagedJournalError naming
/// the line and the field. *good_bytes: the length of the intact prefix. `path` names the
/// journal in messages.
std::vector<Evaluation> ParseJournalText(const std::string& text, const nlohmann::json& header,
                                         const std::string& path, size_t* good_bytes = nullptr,
                                         std::string* torn = nullptr);

/// ParseJournalText() of record lines without their header line (an in-memory journal's
/// text(), or records sent by another rank), checked as if `header` stood first.
std::vector<Evaluation> ParseJournalRecords(const std::string& records, const nlohmann::json& header,
                                            const std::string& name);

/// One JSON line per finished evaluation, written to the file as it finishes (and fsync'ed per
/// batch, Journal::Sync). A truncated last line (a kill mid-write) is dropped on replay.
/// The journal line of a finished evaluation: {"id", "gains", "aggregate", "settled",
/// "diverged"[, "residuals"]}.
nlohmann::json JournalRecordJson(const Evaluation& e);

/// The journal of a tuning run (TuneOptions::journal): every evaluation is appended as it
/// finishes, and a resumed run replays the records instead of simulating them again, so it
/// ends with the same summary. One Journal per run; not thread-safe.
class Journal {
 public:
  /// Opens `path` and holds an exclusive lock (flock) on it until destroyed: a second run on
  /// the same journal gets OutputError naming the holder's pid. With resume, loads its records
  /// (checking the header against `header`: ResumeError if it differs) and truncates a torn
  /// last line (warning()); a damaged journal is refused (DamagedJournalError) untouched.
  /// Without, starts a new file with `header`, refusing (OutputError) to clobber an existing
  /// non-empty journal unless `force`. A symlink or a file that is not regular is
  /// refused (OutputError). IoError if the file cannot be read or written.
  Journal(const std::string& path, const nlohmann::json& header, bool resume, bool force = false);
  /// An in-memory journal named `name`, replaying `replay`: Append() keeps each line in
  /// text() instead of a file. The other ranks of an MPI run hold one (rank 0 holds the file),
  /// and so does a compare family's run on a rank group (its text goes to the other ranks).
  Journal(const std::string& name, std::vector<Evaluation> replay);
  ~Journal();
  Journal(const Journal&) = delete;             ///< not copyable
  Journal& operator=(const Journal&) = delete;  ///< not copyable

  /// The journal's path (an in-memory journal: its name).
  const std::string& path() const { return path_; }
  /// The records read on resume, in order: id, gains, aggregate, settled, diverged and (for a
  /// Ceres evaluation) residuals. Each was checked when read: a record of the wrong shape is a
  /// ResumeError naming its line, never a crash or a silent value.
  const std::vector<Evaluation>& replay() const { return replay_; }
  /// On resume, what was dropped from the journal's end (a torn last line), for a warning; ""
  /// if nothing was.
  const std::string& warning() const { return warning_; }
  /// Appends `record` (JournalRecordJson()) as one line, written to the file before it
  /// returns (IoError on failure), so a killed run loses no appended line; or kept in text()
  /// for an in-memory journal. The line reaches the disk at the next Sync().
  void Append(const nlohmann::json& record);
  /// fsyncs the lines appended since the last Sync() (none: nothing to do). IoError on
  /// failure. TuningProblem syncs after each batch of evaluations and each single one, so a
  /// power loss loses at most the batch in flight.
  void Sync();
  /// The fsyncs made so far (the header's included).
  long syncs() const { return syncs_; }
  /// Whether lines were appended since the last Sync().
  bool unsynced() const { return unsynced_; }
  /// An in-memory journal's lines (every Append, in order, each ending in '\n').
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  std::string path_;
  std::FILE* file_ = nullptr;
  bool unsynced_ = false;  ///< lines appended since the last fsync
  long syncs_ = 0;
  std::vector<Evaluation> replay_;
  std::string warning_;
};

}  // namespace ringtune
