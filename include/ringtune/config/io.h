/// \file
/// File output: one path policy for every file ringtune writes, and writes that never leave a
/// half-written file behind.
///
/// The policy. An output path must be absent or a regular file. ringtune refuses (OutputError,
/// before any work) a path that is a directory, a device, a FIFO, a socket or a symlink (it
/// never writes through a symlink: the link would be replaced and its target left stale), and a
/// path that is an input of the same run (the same file, however it is spelled), a path named as
/// a journal (REPORT.journal) unless it is the run's journal, a file with more than one hard link
/// (another name would keep or share its content), and a file another process holds locked (a
/// running tune's journal). Names derived
/// from config text go through SafeStem() first, so a config cannot choose where its report goes.
#pragma once

#include <string>
#include <vector>

#include "ringtune/config/errors.h"

namespace ringtune {

/// A file-name stem from text a user wrote (a config's name): letters, digits, '.', '_' and
/// '-' are kept, every other byte becomes '_', leading dots are dropped, at most 64 bytes;
/// "config" if nothing is left. So "../../victim.txt\0" gives "_.._victim.txt_".
std::string SafeStem(const std::string& text);

/// The `what` of CheckOutputPath() for a run's journal: the only output whose name may end in
/// ".journal".
inline constexpr const char* kJournalOutput = "journal";

/// Whether `path` is named as a run's journal (it ends in ".journal").
bool IsJournalName(const std::string& path);

/// Throws OutputError if `path` breaks the policy above; `inputs` are the run's input files
/// (paths that do not exist are ignored). `what` names the option in messages ("--out").
/// Besides the kind of file and the inputs, an output is refused if it is named as a journal
/// (ends in ".journal") unless `what` is kJournalOutput, if it has more than one hard link,
/// and if another process holds a flock on it (a running tune's journal).
void CheckOutputPath(const std::string& path, const std::vector<std::string>& inputs = {},
                     const std::string& what = "output");

/// Creates the missing directories of `path`'s directory, like `mkdir -p` (nothing when that
/// directory exists). IoError naming the directory, `what` and the reason when one cannot be
/// created, e.g. a component that exists and is not a directory. A symlink to a directory is
/// followed: only the output file itself is never written through a link.
void CreateParentDirectories(const std::string& path, const std::string& what = "output");

/// CheckOutputPath(), then CreateParentDirectories(), then IoError if a file cannot be created
/// in the directory of `path` (checked before a long run starts, by creating and removing a
/// probe file).
void CheckWritable(const std::string& path, const std::vector<std::string>& inputs = {},
                   const std::string& what = "output");

/// A file written atomically in pieces: the content goes to a temporary file in the target's
/// directory; Commit() flushes, fsyncs and renames it over `path` (after checking the path
/// policy again). Destroyed without Commit(), it removes the temporary file and leaves `path`
/// untouched. Writes are buffered (64 KiB) and every write(2) is checked (IoError).
/// Not thread-safe: one writer per file.
///
/// \code
/// ringtune::AtomicFile out("trace.csv");  // OutputError, IoError
/// out.Write("t,f1,f2\n");
/// out.Commit();  // trace.csv now holds the whole text, or is as it was before
/// \endcode
class AtomicFile {
 public:
  /// Checks the path policy (OutputError), creates the missing directories of `path`
  /// (CreateParentDirectories) and the temporary file next to it (IoError if it cannot).
  explicit AtomicFile(const std::string& path);
  /// Removes the temporary file unless Commit() succeeded; `path` is left as it was.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;             ///< not copyable
  AtomicFile& operator=(const AtomicFile&) = delete;  ///< not copyable

  /// Appends `size` bytes. Throws IoError on a failed write, or after Commit() or a failure.
  void Write(const char* data, size_t size);
  /// Appends `text`, as Write(text.data(), text.size()).
  void Write(const std::string& text) { Write(text.data(), text.size()); }
  /// Flushes, fsyncs and renames the temporary file over `path` (mode 0644). Throws
  /// OutputError if `path` now breaks the policy, IoError if a step fails (the temporary is
  /// removed and `path` untouched); at most once.
  void Commit();

 private:
  void Flush();
  void WriteAll(const char* data, size_t size);
  [[noreturn]] void Fail(const std::string& why);

  std::string path_, tmp_;
  int fd_ = -1;
  std::string buffer_;
};

/// Writes `content` to `path` atomically (one AtomicFile): to a temporary file in the same directory, flushed
/// and fsync'ed, then renamed over `path`. The path policy is checked again just before the
/// rename. On failure the temporary is removed, any previous `path` is untouched, and IoError
/// (or OutputError) is thrown.
void WriteFileAtomic(const std::string& path, const std::string& content);

}  // namespace ringtune
