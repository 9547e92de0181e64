#include "rt/pipeline/recorder.hpp"

#include <cerrno>
#include <cstring>

#include "rt/config_error.hpp"

namespace poise::rt {

Recorder::Recorder(const std::string& path, const RecordingHeader& header,
                   std::size_t ring_capacity)
    : path_(path), ring_(ring_capacity) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw ConfigError(path, "--record", std::string("cannot open: ") +
                                                      std::strerror(errno));
  if (std::fwrite(&header, sizeof header, 1, file_) != 1) write_failed_ = true;
}

Recorder::~Recorder() { stop(); }

void Recorder::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void Recorder::run() {
  CycleRecord r;
  for (;;) {
    bool any = false;
    while (ring_.try_pop(r)) {
      any = true;
      if (std::fwrite(&r, sizeof r, 1, file_) != 1) write_failed_ = true;
      written_.fetch_add(1, std::memory_order_relaxed);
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
  if (file_) {
    if (std::fclose(file_) != 0) write_failed_ = true;
    file_ = nullptr;
  }
  return !write_failed_;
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
  if (body % sizeof(CycleRecord) != 0) {
    std::fclose(f);
    throw ConfigError(path, "records", "ends with a partial record (truncated file?)");
  }
  rec.cycles.resize(body / sizeof(CycleRecord));
  const std::size_t got = std::fread(rec.cycles.data(), sizeof(CycleRecord), rec.cycles.size(), f);
  std::fclose(f);
  if (got != rec.cycles.size()) throw ConfigError(path, "records", "read failed");
  if (rec.cycles.empty()) throw ConfigError(path, "records", "holds no cycles");
  return rec;
}

}  // namespace poise::rt
