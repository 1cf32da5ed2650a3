#include "ringtune/report/io.h"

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

}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& content) {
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
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = Errno();
    ::unlink(tmp.c_str());
    throw IoError("cannot write '" + path + "': " + why);
  }
}

void CheckWritable(const std::string& path) {
  std::string tmpl = DirOf(path) + "/.ringtune-probe-XXXXXX";
  int fd = mkstemp(tmpl.data());
  if (fd < 0) throw IoError("cannot write '" + path + "': " + Errno());
  ::close(fd);
  ::unlink(tmpl.c_str());
}

}  // namespace ringtune
