// The IR platform detector's packets (docs/protocol.md §5): IRSTATUS 0x70, IRPLATFORM 0x71, IRCONFIG 0x72.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "wmaze/protocol/fields.hpp"
#include "wmaze/protocol/frame.hpp"

namespace wmaze::protocol {

inline constexpr std::size_t kIrSensorCount = 4;

struct IrStatus {
  std::int64_t sequence = 0, active_mask = 0, detected = 0, raw0 = 0, raw1 = 0, raw2 = 0, raw3 = 0, time_ms = 0;
};
inline constexpr Field<IrStatus> kIrStatusFields[] = {
    number_field("sequence", WireType::kU8, "", &IrStatus::sequence),
    number_field("active_mask", WireType::kU8, "bits", &IrStatus::active_mask),
    number_field("detected", WireType::kU8, "", &IrStatus::detected),
    number_field("raw0", WireType::kU16, "raw", &IrStatus::raw0),
    number_field("raw1", WireType::kU16, "raw", &IrStatus::raw1),
    number_field("raw2", WireType::kU16, "raw", &IrStatus::raw2),
    number_field("raw3", WireType::kU16, "raw", &IrStatus::raw3),
    number_field("time", WireType::kU32, "ms", &IrStatus::time_ms),
};

struct IrPlatform {
  std::int64_t sequence = 0, time_ms = 0;
};
inline constexpr Field<IrPlatform> kIrPlatformFields[] = {
    number_field("sequence", WireType::kU8, "", &IrPlatform::sequence),
    number_field("time", WireType::kU32, "ms", &IrPlatform::time_ms),
};

struct IrConfig {
  std::int64_t threshold = 0, debounce_ms = 0, period_ms = 0, sensor_count = kIrSensorCount;
  WireString firmware_version;
};
inline constexpr Field<IrConfig> kIrConfigFields[] = {
    number_field("threshold", WireType::kU16, "raw", &IrConfig::threshold),
    number_field("debounce", WireType::kU16, "ms", &IrConfig::debounce_ms),
    number_field("period", WireType::kU16, "ms", &IrConfig::period_ms),
    number_field("sensor_count", WireType::kU8, "", &IrConfig::sensor_count),
    text_field("firmware_version", &IrConfig::firmware_version),
};

DecodeStatus decode_ir_status(FrameView frame, IrStatus& out) noexcept;
std::size_t encode_ir_status(const IrStatus& status, std::span<std::uint8_t> out) noexcept;
DecodeStatus decode_ir_platform(FrameView frame, IrPlatform& out) noexcept;
std::size_t encode_ir_platform(const IrPlatform& platform, std::span<std::uint8_t> out) noexcept;
DecodeStatus decode_ir_config(FrameView frame, IrConfig& out) noexcept;
std::size_t encode_ir_config(const IrConfig& config, std::span<std::uint8_t> out) noexcept;

}  // namespace wmaze::protocol
