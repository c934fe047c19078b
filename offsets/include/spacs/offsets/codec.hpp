// Conversion between an offset's raw FSUIPC bytes and its SI value, driven by the
// catalog row (si = raw * si_per_raw + si_bias). This is the only place where
// FSUIPC's scalings and signs are applied; everything above works in SI.
//
// Encoding rounds to the nearest raw value and saturates at the raw type's range
// (an IAS beyond S32's range is written as the largest S32, not wrapped), except
// for angles flagged kWrapsAngle, which are reduced modulo a full turn first so
// that 359 deg and -1 deg encode alike.
#pragma once

#include <cstddef>
#include <cstdint>

#include "spacs/offsets/catalog.hpp"

namespace spacs::offsets {

// Raw numeric value of `e` stored at `raw` (e.size bytes), as a double.
// 64-bit integers keep 53 significant bits: for latitude that is 8 raw units,
// 2e-9 m on FS's sphere, far below anything a flight model resolves.
double load_raw(const OffsetEntry& e, const std::byte* raw);

// Stores `raw_value` (already in raw units) into `raw`, rounding and saturating.
void store_raw(const OffsetEntry& e, double raw_value, std::byte* raw);

// SI value of `e` decoded from its raw bytes.
double decode(const OffsetEntry& e, const std::byte* raw);

// Encodes the SI value `si` into e.size raw bytes.
void encode(const OffsetEntry& e, double si, std::byte* raw);

// std::nearbyint (round half to even), bit for bit, without its library call:
// x86-64's baseline has no rounding instruction, and the plant encodes some
// hundred values a frame.
double round_to_integer(double x);

}  // namespace spacs::offsets
