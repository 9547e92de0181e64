// What telemetry costs each side. The RT side: fill a TelemetryRecord and push it into the
// ring (the only telemetry work the RT thread does). The telemetry thread: publish one
// record as its six per-cycle DDS samples, with no subscriber matched (serialisation and the
// writer path; on loopback with a monitor, add the UDP send).

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>
#include <thread>

#include "ipc/telemetry/telemetry_publisher.hpp"
#include "ipc/telemetry/telemetry_record.hpp"
#include "rt/spsc_ring.hpp"

namespace {

void BM_TelemetryRecordPushPop(benchmark::State& state) {
  poise::rt::SpscRing<poise::TelemetryRecord> ring(4096);
  poise::TelemetryRecord r;
  poise::TelemetryRecord out;
  uint64_t cycle = 0;
  for (auto _ : state) {
    r.cycle = cycle++;
    r.sagittal_Nm = static_cast<double>(cycle);
    benchmark::DoNotOptimize(ring.try_push(r));
    benchmark::DoNotOptimize(ring.try_pop(out));
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * sizeof(r)));
}
BENCHMARK(BM_TelemetryRecordPushPop);

void BM_TelemetryPublishRecord(benchmark::State& state) {
  poise::TelemetryConfig cfg;
  cfg.domain_id = 200;
  cfg.dds_config = POISE_DDS_LOOPBACK_XML;
  poise::rt::SpscRing<poise::TelemetryRecord> records(8192);
  poise::rt::SpscRing<poise::TelemetryEvent> events(16);
  poise::TelemetryPublisher pub(cfg, poise::TelemetryNames{}, records, events);
  pub.start();
  poise::TelemetryRecord r;
  uint64_t cycle = 0;
  uint64_t refused = 0;
  // Push as fast as the publisher drains; the time per iteration is the publish rate.
  for (auto _ : state) {
    r.cycle = cycle++;
    while (!records.try_push(r)) {
      ++refused;
      std::this_thread::yield();
    }
  }
  pub.stop();
  state.counters["samples_published"] = static_cast<double>(pub.stats().samples_published);
  state.counters["full_ring_retries"] = static_cast<double>(refused);
}
BENCHMARK(BM_TelemetryPublishRecord)->UseRealTime();

}  // namespace
