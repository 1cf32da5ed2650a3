#include "ringtune/config/io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace ringtune {

namespace {

std::string DirOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string Errno() { return std::strerror(errno); }

constexpr size_t kBufferBytes = 64 << 10;

/// A path for a message: at most 200 bytes.
std::string Quoted(const std::string& path) {
  return "'" + (path.size() > 200 ? path.substr(0, 200) + "..." : path) + "'";
}

/// Empty if `path` may be written (absent or a regular file), else why not.
std::string KindProblem(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0) return "";  // absent (or unreachable: the write says)
  if (S_ISREG(st.st_mode)) return "";
  if (S_ISLNK(st.st_mode)) return "is a symlink (ringtune does not write through links)";
  if (S_ISDIR(st.st_mode)) return "is a directory";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "is a device";
  if (S_ISFIFO(st.st_mode)) return "is a FIFO";
  if (S_ISSOCK(st.st_mode)) return "is a socket";
  return "is not a regular file";
}

}  // namespace

std::string SafeStem(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    out += keep ? c : '_';
  }
  const size_t first = out.find_first_not_of('.');
  out = first == std::string::npos ? "" : out.substr(first);
  if (out.size() > 64) out.resize(64);
  return out.empty() ? "config" : out;
}

namespace {

/// The pid holding a flock on the file (dev, ino), from /proc/locks ("1: FLOCK ADVISORY WRITE
/// 12345 08:01:1234567 0 EOF"); 0 if it is not listed there.
long FlockHolder(ino_t ino) {
  const int fd = ::open("/proc/locks", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  std::string text;
  char buf[65536];
  for (ssize_t n; text.size() < (size_t{16} << 20) && (n = ::read(fd, buf, sizeof buf)) > 0;) {
    text.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  size_t start = 0;
  while (start < text.size()) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    const std::string line = text.substr(start, nl - start);
    start = nl + 1;
    char kind[32] = {}, mode[32] = {}, access[32] = {}, dev_ino[96] = {};
    long pid = -1;
    if (std::sscanf(line.c_str(), "%*[^:]: %31s %31s %31s %ld %95s", kind, mode, access, &pid,
                    dev_ino) != 5 ||
        std::strcmp(kind, "FLOCK") != 0) {
      continue;
    }
    const char* colon = std::strrchr(dev_ino, ':');
    if (colon != nullptr && std::strtoull(colon + 1, nullptr, 10) == ino) return pid > 0 ? pid : 0;
  }
  return 0;
}

/// Whether another open file holds a flock on the regular file `path` (a running tune's
/// journal): a non-blocking shared lock is tried and released at once. -1 if not locked, else
/// the holder's pid (0 if unknown).
long LockedBy(const std::string& path, ino_t ino) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return -1;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  if (!held) ::flock(fd, LOCK_UN);
  ::close(fd);
  return held ? FlockHolder(ino) : -1;
}

}  // namespace

bool IsJournalName(const std::string& path) {
  static const std::string kSuffix = ".journal";
  return path.size() >= kSuffix.size() &&
         path.compare(path.size() - kSuffix.size(), kSuffix.size(), kSuffix) == 0;
}

void CheckOutputPath(const std::string& path, const std::vector<std::string>& inputs,
                     const std::string& what) {
  if (path.empty()) throw OutputError(what + ": empty path");
  const std::string problem = KindProblem(path);
  if (!problem.empty()) {
    throw OutputError(what + " " + Quoted(path) + " " + problem + "; refusing to replace it");
  }
  // A run's journal is REPORT.journal: only the journal itself is written under such a name.
  if (what != kJournalOutput && IsJournalName(path)) {
    throw OutputError(what + " " + Quoted(path) + " is a journal's name (the journal of a tune "
                      "writing '" + path.substr(0, path.size() - 8) + "'); refusing to write a "
                      "report over it (choose a name not ending in .journal)");
  }
  struct stat out;
  if (::stat(path.c_str(), &out) != 0) return;  // absent: it cannot be an input
  if (out.st_nlink > 1) {
    throw OutputError(what + " " + Quoted(path) + " has " + std::to_string(out.st_nlink) +
                      " hard links (another name of this file would keep or share its old "
                      "content); refusing to replace it");
  }
  // A locked file is a running tune's journal. The journal itself is locked by Journal, in
  // the same step that opens it.
  const long holder = what == kJournalOutput ? -1 : LockedBy(path, out.st_ino);
  if (holder >= 0) {
    throw OutputError(what + " " + Quoted(path) + " is in use by another ringtune run" +
                      (holder > 0 ? " (pid " + std::to_string(holder) + ")" : std::string()) +
                      " (it holds a lock on it: a live journal); refusing to replace it");
  }
  for (const std::string& input : inputs) {
    struct stat in;
    if (::stat(input.c_str(), &in) == 0 && in.st_dev == out.st_dev && in.st_ino == out.st_ino) {
      throw OutputError(what + " " + Quoted(path) + " is an input of this run (" + Quoted(input) +
                        "); refusing to overwrite it");
    }
  }
}

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  CheckOutputPath(path);
  CreateParentDirectories(path);
  std::string tmpl = DirOf(path) + "/.ringtune-XXXXXX";
  fd_ = mkstemp(tmpl.data());
  if (fd_ < 0) throw IoError("cannot write '" + path + "': " + Errno());
  tmp_ = tmpl;
  buffer_.reserve(kBufferBytes);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::Fail(const std::string& why) {
  ::close(fd_);
  ::unlink(tmp_.c_str());
  fd_ = -1;
  throw IoError("cannot write '" + path_ + "': " + why);
}

void AtomicFile::WriteAll(const char* data, size_t size) {
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      Fail(Errno());
    }
    done += static_cast<size_t>(n);
  }
}

void AtomicFile::Flush() {
  WriteAll(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void AtomicFile::Write(const char* data, size_t size) {
  if (fd_ < 0) throw IoError("cannot write '" + path_ + "': already committed or failed");
  if (buffer_.size() + size > kBufferBytes) Flush();
  if (size > kBufferBytes) {
    WriteAll(data, size);  // a large piece goes straight to the file, without a copy
    return;
  }
  buffer_.append(data, size);
}

void AtomicFile::Commit() {
  if (fd_ < 0) throw IoError("cannot write '" + path_ + "': already committed or failed");
  Flush();
  if (::fsync(fd_) != 0) Fail(Errno());
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const std::string why = Errno();
    ::unlink(tmp_.c_str());
    throw IoError("cannot write '" + path_ + "': " + why);
  }
  ::chmod(tmp_.c_str(), 0644);
  try {
    CheckOutputPath(path_);  // the path may have changed during a long run
  } catch (const OutputError&) {
    ::unlink(tmp_.c_str());
    throw;
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string why = Errno();
    ::unlink(tmp_.c_str());
    throw IoError("cannot write '" + path_ + "': " + why);
  }
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  file.Write(content);
  file.Commit();
}

void CreateParentDirectories(const std::string& path, const std::string& what) {
  const std::string dir = DirOf(path);
  struct stat st;
  if (::stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return;
  // Each missing component in turn, from the first one: "a/b/c.json" makes "a", then "a/b".
  size_t at = dir.find_first_not_of('/');
  while (at != std::string::npos && at <= dir.size()) {
    const size_t slash = dir.find('/', at);
    const std::string part = dir.substr(0, slash);
    at = slash == std::string::npos ? std::string::npos : slash + 1;
    if (part.empty() || part.back() == '/') continue;  // "a//b"
    if (::lstat(part.c_str(), &st) == 0) {
      if (S_ISDIR(st.st_mode)) continue;
      if (S_ISLNK(st.st_mode) && ::stat(part.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) continue;
      throw IoError("cannot create the directory " + Quoted(dir) + " for " + what + " " +
                    Quoted(path) + ": " + Quoted(part) + " exists and is not a directory");
    }
    if (::mkdir(part.c_str(), 0777) != 0 && errno != EEXIST) {
      throw IoError("cannot create the directory " + Quoted(part) + " for " + what + " " +
                    Quoted(path) + ": " + Errno());
    }
  }
}

void CheckWritable(const std::string& path, const std::vector<std::string>& inputs,
                   const std::string& what) {
  CheckOutputPath(path, inputs, what);
  CreateParentDirectories(path, what);
  std::string tmpl = DirOf(path) + "/.ringtune-probe-XXXXXX";
  int fd = mkstemp(tmpl.data());
  if (fd < 0) throw IoError("cannot write '" + path + "': " + Errno());
  ::close(fd);
  ::unlink(tmpl.c_str());
}

}  // namespace ringtune
