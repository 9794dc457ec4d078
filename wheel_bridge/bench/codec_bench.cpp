// wheel_codec_bench: encode/decode cost per frame [ns] and the CAN bus load of the protocol.
// Run: wheel_codec_bench [--benchmark_repetitions=5 ...]; the load table is printed first.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "adcs/wheel/core/bridge_core.h"
#include "adcs/wheel/protocol/bus_load.h"
#include "adcs/wheel/protocol/codec.h"

namespace adcs::wheel {
namespace {

void BM_EncodeTorqueCommand(benchmark::State& state) {
  std::uint8_t counter = 0;
  double t = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(EncodeTorqueCommand(TorqueCommand{1, t, false}, counter++));
    t = -t;
  }
}
BENCHMARK(BM_EncodeTorqueCommand);

void BM_DecodeTelemetryMotion(benchmark::State& state) {
  const can_frame f = EncodeWheelMotion(WheelMotion{2, 1234.5, -0.25}, 7);
  for (auto _ : state) benchmark::DoNotOptimize(DecodeTelemetry(f));
}
BENCHMARK(BM_DecodeTelemetryMotion);

void BM_DecodeTelemetryHealth(benchmark::State& state) {
  const can_frame f = EncodeWheelHealth(WheelHealth{}, 7);
  for (auto _ : state) benchmark::DoNotOptimize(DecodeTelemetry(f));
}
BENCHMARK(BM_DecodeTelemetryHealth);

void BM_DecodeBadCrc(benchmark::State& state) {
  can_frame f = EncodeWheelMotion(WheelMotion{2, 1234.5, -0.25}, 7);
  f.data[7] ^= 1;
  for (auto _ : state) benchmark::DoNotOptimize(DecodeTelemetry(f));
}
BENCHMARK(BM_DecodeBadCrc);

void BM_TelemetryReceiverOnFrame(benchmark::State& state) {
  TelemetryReceiver r(0.7259e-4, 50'000'000);
  std::uint8_t counter = 0;
  for (auto _ : state) {
    const ReceivedFrame rx{EncodeWheelMotion(WheelMotion{0, 10.0, 0.1}, counter++), 0};
    benchmark::DoNotOptimize(r.OnFrame(rx, 0));
  }
}
BENCHMARK(BM_TelemetryReceiverOnFrame);

void BM_BridgeCoreCycle(benchmark::State& state) {
  // One 1 kHz cycle without the bus: watchdog, 3 command frames, heartbeat bookkeeping.
  BridgeCore core(BridgeCoreConfig{}, WheelProfile{}, 0);
  std::int64_t now = 0;
  std::uint64_t seq = 1;
  for (auto _ : state) {
    core.OnCommand(ReceivedTorqueCommand{{0.1, -0.2, 0.3}, {0, now, 0}, seq++}, now);
    benchmark::DoNotOptimize(core.Cycle(now));
    now += 1'000'000;
  }
}
BENCHMARK(BM_BridgeCoreCycle);

void PrintBusLoad() {
  fmt::print("# CAN bus load, 3 wheels: commands + motion at the rate, health + heartbeat at 10 Hz\n");
  fmt::print("# rate_hz bitrate_bps frames_per_s nominal_% worst_stuffed_%\n");
  for (const double rate : {100.0, 500.0, 1000.0}) {
    for (const double bitrate : {500e3, 1e6}) {
      const BusLoad l = WheelBusLoad(rate, bitrate);
      fmt::print("{:>9.0f} {:>11.0f} {:>12.0f} {:>9.1f} {:>15.1f}\n", rate, bitrate,
                 l.frames_per_s, 100 * l.nominal_fraction, 100 * l.worst_fraction);
    }
  }
}

}  // namespace
}  // namespace adcs::wheel

int main(int argc, char** argv) {
  adcs::wheel::PrintBusLoad();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
