// libFuzzer target for the wheel frame decoders (built and run by deploy/can/fuzz.sh).
// Input bytes: [0..3] can_id (little endian, all flag bits possible), [4] len, [5..12] data.
// Checks, beyond "no crash / no UB": a telemetry frame that decodes as valid re-encodes to
// exactly the same frame (every bit of WheelMotion and WheelHealth is a table signal), and the
// receiver never counts a frame both as accepted and rejected.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <variant>

#include "adcs/wheel/core/telemetry_receiver.h"
#include "adcs/wheel/protocol/codec.h"

namespace {

bool SameFrame(const can_frame& a, const can_frame& b) {
  return a.can_id == b.can_id && a.len == b.len && std::memcmp(a.data, b.data, 8) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace adcs::wheel;
  can_frame frame{};
  if (size >= 4) std::memcpy(&frame.can_id, data, 4);
  if (size >= 5) frame.len = data[4];
  if (size > 5) std::memcpy(frame.data, data + 5, size - 5 < 8 ? size - 5 : 8);

  const Decoded<Telemetry> t = DecodeTelemetry(frame);
  if (t.ok()) {
    const can_frame again = std::holds_alternative<WheelMotion>(t.value)
                                ? EncodeWheelMotion(std::get<WheelMotion>(t.value), t.counter)
                                : EncodeWheelHealth(std::get<WheelHealth>(t.value), t.counter);
    if (!SameFrame(again, frame)) std::abort();
  }
  const Decoded<Command> c = DecodeCommand(frame);
  if (c.ok() && t.ok()) std::abort();  // one id cannot be both

  static TelemetryReceiver receiver(0.7259e-4, 50'000'000);
  const std::uint64_t before = receiver.telemetry().rejected_total();
  const FrameStatus s = receiver.OnFrame(ReceivedFrame{frame, 0}, 0);
  const std::uint64_t after = receiver.telemetry().rejected_total();
  if ((s == FrameStatus::kOk) != (after == before)) std::abort();
  return 0;
}
