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

void WriteFileAtomic(const std::string& path, const std::string& content) {
  CheckOutputPath(path);
  std::string tmpl = DirOf(path) + "/.ringtune-XXXXXX";
  int fd = mkstemp(tmpl.data());
  if (fd < 0) throw IoError("cannot write '" + path + "': " + Errno());
  const std::string tmp = tmpl;
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = Errno();
      ::close(fd);
      ::unlink(tmp.c_str());
      throw IoError("cannot write '" + path + "': " + why);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = Errno();
    ::unlink(tmp.c_str());
    throw IoError("cannot write '" + path + "': " + why);
  }
  ::chmod(tmp.c_str(), 0644);
  const std::string problem = KindProblem(path);  // it may have changed during a long run
  if (!problem.empty()) {
    ::unlink(tmp.c_str());
    throw OutputError("output " + Quoted(path) + " " + problem + "; refusing to replace it");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = Errno();
    ::unlink(tmp.c_str());
    throw IoError("cannot write '" + path + "': " + why);
  }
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
