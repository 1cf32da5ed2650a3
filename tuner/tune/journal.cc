#include "ringtune/tune/journal.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "ringtune/config/errors.h"

namespace ringtune {


Journal::Journal(const std::string& path, const nlohmann::json& header, bool resume)
    : path_(path) {
  if (resume) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      throw IoError("cannot resume: cannot read journal '" + path + "': " + std::strerror(errno));
    }
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    size_t good = 0;  // bytes of complete, valid lines
    size_t start = 0;
    bool first = true;
    while (start < text.size()) {
      const size_t nl = text.find('\n', start);
      if (nl == std::string::npos) break;  // a torn last line: dropped
      nlohmann::json rec;
      try {
        rec = nlohmann::json::parse(text.substr(start, nl - start));
      } catch (const nlohmann::json::exception&) {
        break;  // a torn line: drop it and everything after
      }
      if (first) {
        if (rec != header) {
          throw ResumeError("cannot resume: journal '" + path +
                           "' was written by a different config, seed, budget or ringtune build; rerun "
                           "without --resume");
        }
        first = false;
      } else {
        replay_.push_back(rec);
      }
      start = nl + 1;
      good = start;
    }
    if (first) {
      throw ResumeError("cannot resume: journal '" + path + "' has no header line");
    }
    if (::truncate(path.c_str(), static_cast<off_t>(good)) != 0) {
      throw IoError("cannot resume: cannot truncate journal '" + path + "': " +
                    std::strerror(errno));
    }
    file_ = std::fopen(path.c_str(), "ab");
  } else {
    file_ = std::fopen(path.c_str(), "wb");
  }
  if (file_ == nullptr) {
    throw IoError("cannot write journal '" + path + "': " + std::strerror(errno));
  }
  if (!resume) Append(header);
}

Journal::~Journal() {
  if (file_ != nullptr) std::fclose(file_);
}

void Journal::Append(const nlohmann::json& record) {
  const std::string line = record.dump() + "\n";
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0 ||
      ::fsync(fileno(file_)) != 0) {
    throw IoError("cannot append to journal '" + path_ + "': " + std::strerror(errno));
  }
}

}  // namespace ringtune
