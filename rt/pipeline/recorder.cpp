#include "rt/pipeline/recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "rt/config_error.hpp"

namespace poise::rt {
namespace {

constexpr std::size_t kBatchRecords = 256;  // about 0.5 MB a write

// Writes all of it unless the file refuses: returns the bytes written, sets err on failure.
std::size_t write_all(int fd, const char* p, std::size_t n, int& err) {
  std::size_t done = 0;
  err = 0;
  while (done < n) {
    const ssize_t w = ::write(fd, p + done, n - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    if (w == 0) {
      err = ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(w);
  }
  return done;
}

}  // namespace

Recorder::Recorder(const std::string& path, const RecordingHeader& header,
                   std::size_t ring_capacity, std::chrono::milliseconds flush_period)
    : path_(path), ring_(ring_capacity), flush_period_(flush_period), batch_(kBatchRecords),
      header_(header) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw ConfigError(path, "--record", std::string("cannot open: ") + std::strerror(errno));
  }
  write_out();  // the header now: a run cut in its first period still leaves a readable file
}

Recorder::~Recorder() { stop(); }

void Recorder::start() {
  if (!thread_.joinable() && fd_ >= 0) thread_ = std::thread([this] { run(); });
}

void Recorder::write_out() {
  int err = 0;
  if (!header_done_) {
    const std::size_t w =
        write_all(fd_, reinterpret_cast<const char*>(&header_), sizeof header_, err);
    if (w == sizeof header_) {
      header_done_ = true;
      good_bytes_ = sizeof header_;
    } else {
      ++stats_.write_errors;
      if (stats_.first_errno == 0) stats_.first_errno = err;
      // Cut back to nothing: a half header would make the file unreadable.
      if (::ftruncate(fd_, 0) == 0) (void)::lseek(fd_, 0, SEEK_SET);
      stats_.records_lost += batch_n_;
      batch_n_ = 0;
      return;
    }
  }
  if (batch_n_ == 0) return;
  const std::size_t bytes = batch_n_ * sizeof(CycleRecord);
  const std::size_t w =
      write_all(fd_, reinterpret_cast<const char*>(batch_.data()), bytes, err);
  const std::size_t whole = w / sizeof(CycleRecord);
  if (w != bytes) {
    // A full disk (or any failure): count it, and cut the file back to its last whole record
    // so that what follows, once there is room again, stays aligned.
    ++stats_.write_errors;
    if (stats_.first_errno == 0) stats_.first_errno = err;
    stats_.records_lost += batch_n_ - whole;
    const uint64_t keep = good_bytes_ + whole * sizeof(CycleRecord);
    if (::ftruncate(fd_, static_cast<off_t>(keep)) == 0) {
      (void)::lseek(fd_, static_cast<off_t>(keep), SEEK_SET);
    }
  }
  good_bytes_ += whole * sizeof(CycleRecord);
  written_.fetch_add(whole, std::memory_order_relaxed);
  batch_n_ = 0;
}

void Recorder::sync() {
  // To the disk, not only the page cache: a power cut loses at most one flush period.
  if (::fdatasync(fd_) != 0 && errno != EINVAL && errno != EROFS) {
    ++stats_.write_errors;
    if (stats_.first_errno == 0) stats_.first_errno = errno;
  }
}

void Recorder::run() {
  using clock = std::chrono::steady_clock;
  auto last_flush = clock::now();
  for (;;) {
    bool any = false;
    while (batch_n_ < batch_.size() && ring_.try_pop(batch_[batch_n_])) {
      ++batch_n_;
      any = true;
    }
    if (batch_n_ == batch_.size()) write_out();
    // The period runs from one flush's start to the next: an fdatasync that takes long (a
    // busy disk) must not stretch what a cut can lose beyond the period.
    const auto now = clock::now();
    if (now - last_flush >= flush_period_) {
      last_flush = now;
      write_out();
      sync();
    }
    if (!any) {
      if (stop_.load(std::memory_order_acquire)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
}

bool Recorder::stop() {
  if (thread_.joinable()) {
    stop_.store(true, std::memory_order_release);
    thread_.join();
  }
  if (fd_ >= 0) {
    CycleRecord r;
    while (ring_.try_pop(r)) {  // never started: what was pushed still goes out
      if (batch_n_ == batch_.size()) write_out();
      batch_[batch_n_++] = r;
    }
    write_out();
    sync();
    if (::close(fd_) != 0) {
      ++stats_.write_errors;
      if (stats_.first_errno == 0) stats_.first_errno = errno;
    }
    fd_ = -1;
    stats_.written = written();
  }
  return stats_.write_errors == 0;
}

RecorderStats Recorder::stats() const {
  RecorderStats s = stats_;
  s.written = written();
  return s;
}

Recording read_recording(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw ConfigError(path, "--input", std::string("cannot open: ") + std::strerror(errno));
  Recording rec;
  const RecordingHeader expected;
  if (std::fread(&rec.header, sizeof rec.header, 1, f) != 1) {
    std::fclose(f);
    throw ConfigError(path, "header", "file is shorter than a recording header");
  }
  if (std::memcmp(rec.header.magic, expected.magic, sizeof expected.magic) != 0) {
    std::fclose(f);
    throw ConfigError(path, "header.magic", "not a poise recording");
  }
  if (rec.header.version != expected.version) {
    std::fclose(f);
    throw ConfigError(path, "header.version",
                      "version " + std::to_string(rec.header.version) + ", this build reads " +
                          std::to_string(expected.version));
  }
  if (rec.header.record_size != sizeof(CycleRecord)) {
    std::fclose(f);
    throw ConfigError(path, "header.record_size",
                      std::to_string(rec.header.record_size) + " bytes a cycle, this build's is " +
                          std::to_string(sizeof(CycleRecord)) + " (made by another version)");
  }
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  std::fseek(f, static_cast<long>(sizeof rec.header), SEEK_SET);
  const auto body = static_cast<std::size_t>(size) - sizeof rec.header;
  const std::size_t whole = body / sizeof(CycleRecord);
  rec.partial_bytes = body % sizeof(CycleRecord);
  rec.cycles.resize(whole);
  const std::size_t got = std::fread(rec.cycles.data(), sizeof(CycleRecord), rec.cycles.size(), f);
  std::fclose(f);
  if (got != rec.cycles.size()) throw ConfigError(path, "records", "read failed");
  if (rec.cycles.empty()) {
    throw ConfigError(path, "records",
                      rec.partial_bytes ? "cut short inside its first record: holds no whole cycle"
                                        : "holds no cycles");
  }
  if (rec.partial_bytes != 0) {
    char w[320];
    std::snprintf(w, sizeof w,
                  "%s: cut short %llu bytes into a record after cycle %llu (%.3f s recorded): "
                  "using its %zu whole records (a power loss, kill or full disk ends a "
                  "recording so)",
                  path.c_str(), static_cast<unsigned long long>(rec.partial_bytes),
                  static_cast<unsigned long long>(rec.cycles.back().cycle),
                  static_cast<double>(rec.cycles.back().t_ns - rec.cycles.front().t_ns) * 1e-9 +
                      1.0 / (rec.header.rate_hz > 0 ? rec.header.rate_hz : 1.0),
                  rec.cycles.size());
    rec.warning = w;
  }
  return rec;
}

}  // namespace poise::rt
