#include "ringtune/config/io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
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

void CheckOutputPath(const std::string& path, const std::vector<std::string>& inputs,
                     const std::string& what) {
  if (path.empty()) throw OutputError(what + ": empty path");
  const std::string problem = KindProblem(path);
  if (!problem.empty()) {
    throw OutputError(what + " " + Quoted(path) + " " + problem + "; refusing to replace it");
  }
  struct stat out;
  if (::stat(path.c_str(), &out) != 0) return;  // absent: it cannot be an input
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

void CheckWritable(const std::string& path, const std::vector<std::string>& inputs,
                   const std::string& what) {
  CheckOutputPath(path, inputs, what);
  std::string tmpl = DirOf(path) + "/.ringtune-probe-XXXXXX";
  int fd = mkstemp(tmpl.data());
  if (fd < 0) throw IoError("cannot write '" + path + "': " + Errno());
  ::close(fd);
  ::unlink(tmpl.c_str());
}

}  // namespace ringtune
