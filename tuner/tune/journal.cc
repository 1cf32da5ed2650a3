#include "ringtune/tune/journal.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <utility>

#include "ringtune/config/config.h"
#include "ringtune/config/errors.h"
#include "ringtune/config/json.h"
#include "ringtune/objectives/metrics.h"

namespace ringtune {


namespace {

/// The pid holding a flock on the file with inode `ino`, from /proc/locks, or -1.
long LockHolder(ino_t ino) {
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    // "1: FLOCK  ADVISORY  WRITE 12345 08:01:1234567 0 EOF"
    std::istringstream in(line);
    std::string n, kind, mode, access, dev_ino;
    long pid = -1;
    if (!(in >> n >> kind >> mode >> access >> pid >> dev_ino) || kind != "FLOCK") continue;
    const size_t colon = dev_ino.rfind(':');
    if (colon == std::string::npos) continue;
    if (std::strtoull(dev_ino.c_str() + colon + 1, nullptr, 10) == ino) return pid;
  }
  return -1;
}

[[noreturn]] void BadRecord(const std::string& where, const std::string& what) {
  throw DamagedJournalError("cannot resume: " + where + ": " + what +
                            " (not a record ringtune writes); the journal is left as it is: "
                            "repair it, or rerun without --resume");
}

long CountOf(const nlohmann::json& rec, const char* key, const std::string& where) {
  const nlohmann::json& v = rec.at(key);
  if (!v.is_number_integer() || v.get<long long>() < 0) {
    BadRecord(where, std::string(key) + ": " + Clip(v.dump()) + " must be a count (an integer >= 0)");
  }
  return static_cast<long>(v.get<long long>());
}

std::vector<double> NumbersOf(const nlohmann::json& v, const std::string& key, size_t size,
                              const std::string& where) {
  const std::string rule = size > 0 ? "an array of " + std::to_string(size) + " finite numbers"
                                    : "an array of finite numbers";
  if (!v.is_array() || (size > 0 && v.size() != size)) {
    BadRecord(where, key + ": " + Clip(v.dump()) + " must be " + rule);
  }
  std::vector<double> out;
  out.reserve(v.size());
  for (const nlohmann::json& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) {
      BadRecord(where, key + ": " + Clip(v.dump()) + " must be " + rule);
    }
    out.push_back(x.get<double>());
  }
  return out;
}

/// One evaluation record, checked: exactly the keys the journal writes, each of its type.
Evaluation RecordOf(const nlohmann::json& rec, long index, const std::string& where) {
  if (!rec.is_object()) BadRecord(where, Clip(rec.dump()) + " must be an object");
  for (auto it = rec.begin(); it != rec.end(); ++it) {
    const std::string& k = it.key();
    if (k != "id" && k != "gains" && k != "aggregate" && k != "settled" && k != "diverged" &&
        k != "residuals") {
      BadRecord(where, Clip(k) + ": unknown key");
    }
  }
  for (const char* k : {"id", "gains", "aggregate", "settled", "diverged"}) {
    if (!rec.contains(k)) BadRecord(where, std::string(k) + ": missing");
  }
  Evaluation e;
  e.id = CountOf(rec, "id", where);
  if (e.id != index) {
    BadRecord(where, "id: " + std::to_string(e.id) + " must be " + std::to_string(index) +
                         " (the records are in evaluation order)");
  }
  const nlohmann::json& g = rec.at("gains");
  if (!g.is_object()) BadRecord(where, "gains: " + Clip(g.dump()) + " must be an object");
  for (int i = 0; i < kNumGains; ++i) {
    if (!g.contains(GainName(i))) BadRecord(where, std::string("gains.") + GainName(i) + ": missing");
  }
  try {
    e.gains = GainsFromJson(g, Gains{}, "gains");
  } catch (const ConfigError& err) {
    BadRecord(where, err.what());
  }
  e.aggregate = NumbersOf(rec.at("aggregate"), "aggregate", kNumMetrics, where);
  // Every metric is a duration, a distance, an energy or a count of the run: never negative
  // (a diverged run carries finite, positive penalties).
  for (int i = 0; i < kNumMetrics; ++i) {
    if (e.aggregate[static_cast<size_t>(i)] < 0.0) {
      BadRecord(where, "aggregate[" + std::to_string(i) + "] (" + MetricNames()[static_cast<size_t>(i)] +
                           "): " + nlohmann::json(e.aggregate[static_cast<size_t>(i)]).dump() +
                           " must be >= 0 (no metric is negative)");
    }
  }
  e.settled = CountOf(rec, "settled", where);
  e.diverged = CountOf(rec, "diverged", where);
  if (rec.contains("residuals")) {
    e.residuals = NumbersOf(rec.at("residuals"), "residuals", 0, where);
    if (e.residuals.empty()) BadRecord(where, "residuals: [] must not be empty");
  }
  return e;
}

/// Closes the descriptor unless released (the constructor may throw after opening it).
struct FdGuard {
  int fd;
  ~FdGuard() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::vector<Evaluation> ParseJournalText(const std::string& text, const nlohmann::json& header,
                                         const std::string& path, size_t* good_bytes,
                                         std::string* torn) {
  std::vector<Evaluation> replay;
  size_t good = 0;  // bytes of complete, valid lines
  size_t start = 0;
  bool first = true;
  long line_no = 0;
  if (torn != nullptr) torn->clear();
  while (start < text.size()) {
    const size_t nl = text.find('\n', start);
    ++line_no;
    const std::string where = "journal '" + path + "' line " + std::to_string(line_no);
    // A kill can cut only the line being appended: the last one. A line without its newline is
    // that line, whatever it holds (the next record is appended after the cut).
    if (nl == std::string::npos) {
      if (torn != nullptr) {
        *torn = where + ": a torn last line (" + std::to_string(text.size() - start) +
                " bytes without a newline: a write cut by a kill) was dropped; its evaluation "
                "runs again";
      }
      break;
    }
    const bool last = nl + 1 == text.size();
    const std::string line = text.substr(start, nl - start);
    nlohmann::json rec;
    std::string damage;
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      damage = where + ": a blank line";
    } else {
      try {
        rec = ParseJsonText(line, where);
      } catch (const JsonSyntaxError& e) {
        damage = e.what();
      } catch (const ConfigError& e) {
        damage = e.what();
      }
    }
    if (!damage.empty()) {
      if (!last) {
        throw DamagedJournalError("cannot resume: " + damage + " (journal lines follow it: " +
                                  "a damaged journal, not a torn write); the journal is left as " +
                                  "it is: repair it, or rerun without --resume");
      }
      if (torn != nullptr) {
        *torn = damage + " (the last line, as a kill leaves it) was dropped; its evaluation " +
                "runs again";
      }
      break;
    }
    if (first) {
      if (rec != header) {
        throw ResumeError("cannot resume: journal '" + path +
                          "' was written by a different config, seed, budget or ringtune "
                          "build; rerun without --resume");
      }
      first = false;
    } else {
      replay.push_back(RecordOf(rec, static_cast<long>(replay.size()), where));
    }
    start = nl + 1;
    good = start;
  }
  if (first) throw ResumeError("cannot resume: journal '" + path + "' has no header line");
  if (good_bytes != nullptr) *good_bytes = good;
  return replay;
}

Journal::Journal(const std::string& path, const nlohmann::json& header, bool resume, bool force)
    : path_(path) {
  // Never through a symlink, never a new file on resume, and locked for the whole run.
  const int flags = O_RDWR | O_NOFOLLOW | O_CLOEXEC | (resume ? 0 : O_CREAT);
  FdGuard fd{::open(path.c_str(), flags, 0644)};
  if (fd.fd < 0) {
    if (errno == ELOOP) {
      throw OutputError("journal '" + path + "' is a symlink (ringtune does not write through "
                        "links); refusing to use it");
    }
    throw IoError((resume ? "cannot resume: cannot read journal '" : "cannot write journal '") +
                  path + "': " + std::strerror(errno));
  }
  struct stat st;
  if (::fstat(fd.fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    throw OutputError("journal '" + path + "' is not a regular file; refusing to use it");
  }
  // Another name of the same file would be truncated or appended to with it.
  if (st.st_nlink > 1) {
    throw OutputError("journal '" + path + "' has " + std::to_string(st.st_nlink) +
                      " hard links (another name of this file would change with it); refusing "
                      "to use it");
  }
  if (::flock(fd.fd, LOCK_EX | LOCK_NB) != 0) {
    const long holder = LockHolder(st.st_ino);
    throw OutputError("journal '" + path + "' is in use by another ringtune run" +
                      (holder > 0 ? " (pid " + std::to_string(holder) + ")" : std::string()) +
                      "; wait for it to finish or choose another --out");
  }
  if (resume) {
    // A journal larger than any run writes (a sparse file, a wrong path) is refused from its
    // size, before a byte is read.
    if (static_cast<unsigned long long>(st.st_size) > kMaxJournalBytes) {
      throw DamagedJournalError("cannot resume: journal '" + path + "' is " +
                                std::to_string(st.st_size) + " bytes, larger than the limit of " +
                                std::to_string(kMaxJournalBytes >> 20) +
                                " MiB; the journal is left as it is");
    }
    std::string text;
    try {
      text = ReadInputDescriptor(fd.fd, "cannot resume: cannot read journal '" + path + "': ",
                                 kMaxJournalBytes);
    } catch (const ConfigError& e) {
      throw IoError(e.what());
    }
    size_t good = 0;
    replay_ = ParseJournalText(text, header, path, &good, &warning_);
    if (::ftruncate(fd.fd, static_cast<off_t>(good)) != 0) {
      throw IoError("cannot resume: cannot truncate journal '" + path + "': " +
                    std::strerror(errno));
    }
  } else {
    if (st.st_size > 0 && !force) {
      throw OutputError("journal '" + path + "' already exists (" + std::to_string(st.st_size) +
                        " bytes of an earlier run); --resume continues that run, --force "
                        "starts over");
    }
    if (::ftruncate(fd.fd, 0) != 0) {
      throw IoError("cannot write journal '" + path + "': " + std::strerror(errno));
    }
  }
  file_ = ::fdopen(fd.fd, "a");
  if (file_ == nullptr) {
    throw IoError("cannot write journal '" + path + "': " + std::strerror(errno));
  }
  fd.fd = -1;  // file_ owns it now; the lock goes with it
  if (!resume) {
    Append(header);
    Sync();
  }
}

Journal::Journal(const std::string& name, std::vector<Evaluation> replay)
    : path_(name), replay_(std::move(replay)) {}

std::vector<Evaluation> ParseJournalRecords(const std::string& records, const nlohmann::json& header,
                                            const std::string& name) {
  return ParseJournalText(header.dump() + "\n" + records, header, name);
}

nlohmann::json JournalRecordJson(const Evaluation& r) {
  nlohmann::json j = {{"id", r.id},
                      {"gains", GainsJson(r.gains)},
                      {"aggregate", r.aggregate},
                      {"settled", r.settled},
                      {"diverged", r.diverged}};
  if (!r.residuals.empty()) j["residuals"] = r.residuals;
  return j;
}

Journal::~Journal() {
  if (file_ != nullptr) std::fclose(file_);
}

void Journal::Append(const nlohmann::json& record) {
  if (file_ == nullptr) {
    text_ += record.dump() + "\n";
    return;
  }
  const std::string line = record.dump() + "\n";
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0) {
    throw IoError("cannot append to journal '" + path_ + "': " + std::strerror(errno));
  }
  unsynced_ = true;
}

void Journal::Sync() {
  if (file_ == nullptr || !unsynced_) return;
  if (::fsync(fileno(file_)) != 0) {
    throw IoError("cannot append to journal '" + path_ + "': " + std::strerror(errno));
  }
  unsynced_ = false;
  ++syncs_;
}

}  // namespace ringtune
