// Scratch directories for tests: all under one per-process root that is removed at exit.
#pragma once

#include <stdlib.h>  // mkdtemp

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace ringtune_test {

/// This test process's scratch root, /tmp/ringtune-test-XXXXXX: created on first use and
/// removed, with everything in it, when the process exits, unless RINGTUNE_KEEP_SCRATCH is set
/// (then its path is printed, to look at after a failure). A root that cannot be created stops
/// the process: a test must never write into /tmp itself.
inline const std::string& ScratchRoot() {
  // Never destroyed: the exit handler below still reads it after static destructors started.
  static const std::string* root = [] {
    std::string tmpl = "/tmp/ringtune-test-XXXXXX";
    if (mkdtemp(tmpl.data()) == nullptr) {
      std::perror("ringtune tests: mkdtemp");
      std::abort();
    }
    const std::string* r = new std::string(tmpl);
    std::atexit([] {
      if (std::getenv("RINGTUNE_KEEP_SCRATCH") != nullptr) {
        std::fprintf(stderr, "ringtune tests: scratch kept in %s\n", ScratchRoot().c_str());
        return;
      }
      std::error_code ec;
      std::filesystem::remove_all(ScratchRoot(), ec);
    });
    return r;
  }();
  return *root;
}

/// A fresh, empty scratch directory under ScratchRoot().
inline std::string ScratchDir(const std::string& tag) {
  std::string tmpl = ScratchRoot() + "/" + tag + "-XXXXXX";
  if (mkdtemp(tmpl.data()) == nullptr) {
    std::perror("ringtune tests: mkdtemp");
    std::abort();
  }
  return tmpl;
}

}  // namespace ringtune_test
