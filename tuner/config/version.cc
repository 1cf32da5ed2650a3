#include "ringtune/config/version.h"

#include <elf.h>
#include <link.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace ringtune {

const char* Version() { return RINGTUNE_VERSION; }
const char* GitHash() { return RINGTUNE_GIT_HASH; }

namespace {

/// The GNU build-id note of the main executable (the first object dl_iterate_phdr reports).
int FindBuildId(struct dl_phdr_info* info, size_t, void* data) {
  auto* out = static_cast<std::string*>(data);
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_NOTE) continue;
    const char* p = reinterpret_cast<const char*>(info->dlpi_addr + ph.p_vaddr);
    const char* end = p + ph.p_memsz;
    while (p + sizeof(ElfW(Nhdr)) <= end) {
      const auto* note = reinterpret_cast<const ElfW(Nhdr)*>(p);
      const char* name = p + sizeof(ElfW(Nhdr));
      const char* desc = name + ((note->n_namesz + 3) & ~3u);
      if (note->n_type == NT_GNU_BUILD_ID && note->n_namesz == 4 &&
          std::memcmp(name, "GNU", 4) == 0 && desc + note->n_descsz <= end) {
        static const char kHex[] = "0123456789abcdef";
        for (unsigned k = 0; k < note->n_descsz; ++k) {
          const unsigned char b = static_cast<unsigned char>(desc[k]);
          out->push_back(kHex[b >> 4]);
          out->push_back(kHex[b & 15]);
        }
        return 1;
      }
      p = desc + ((note->n_descsz + 3) & ~3u);
    }
  }
  return 1;  // only the main executable
}

std::string HashOfExecutable() {
  std::FILE* f = std::fopen("/proc/self/exe", "rb");
  if (f == nullptr) return "unknown";
  std::uint64_t h = 1469598103934665603ULL;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
    for (size_t i = 0; i < n; ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ULL;
    }
  }
  std::fclose(f);
  char out[32];
  std::snprintf(out, sizeof out, "fnv:%016llx", static_cast<unsigned long long>(h));
  return out;
}

}  // namespace

const std::string& BuildId() {
  static const std::string id = [] {
    std::string s;
    dl_iterate_phdr(FindBuildId, &s);
    return s.empty() ? HashOfExecutable() : s;
  }();
  return id;
}

nlohmann::json ToolJson() {
  return {{"name", "ringtune"}, {"version", Version()}, {"git", GitHash()}};
}

}  // namespace ringtune
