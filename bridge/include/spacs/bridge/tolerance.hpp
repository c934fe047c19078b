// Tolerances for comparing recorded and replayed offset values (spacs log
// replay, spacs log diff): per catalog entry, in SI units, absolute or
// relative. Bit-exact comparison holds within one build; a log recorded by
// another build (another compiler, another libm, an FMA-contracting CPU) is
// compared within stated tolerances (README "Recording and replay").
//
// Spec syntax, one per --tolerance:
//   NAME=ABS     |recorded - replayed| <= ABS (SI units of the entry)
//   NAME=REL%    |recorded - replayed| <= REL/100 * max(|recorded|, |replayed|)
//   NAME=Nlsb    N units in the last place of the entry's FSUIPC encoding:
//                N * |SI per raw count| for integer encodings, N ulps for
//                FLOAT32/FLOAT64 ones (a last-bit difference upstream flips
//                at most one count of a coarse encoding like knots * 128)
// NAME is a catalog entry name, or * for every numeric entry without its own
// spec. Several kinds may be given for one name: any one admits a value.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "spacs/offsets/catalog.hpp"

namespace spacs::bridge {

struct Tolerance {
  double absolute_si = 0.0;
  double relative = 0.0;    // a fraction (1e-6), not percent
  double raw_counts = 0.0;  // units in the last place of the encoding
  // `entry` gives the encoding that raw_counts refers to.
  bool admits(const offsets::OffsetEntry& entry, double recorded, double replayed) const noexcept;
  bool any() const noexcept { return absolute_si > 0.0 || relative > 0.0 || raw_counts > 0.0; }
  std::string describe() const;  // "0", "1e-06", "1e-08 rel", "2 lsb", "1e-06 or 2 lsb"
};

class ToleranceSet {
 public:
  // Throws std::invalid_argument naming the bad spec.
  static ToleranceSet parse(const std::vector<std::string>& specs);
  // `name` is a catalog entry name or "*"; throws std::invalid_argument otherwise.
  void set(std::string_view name, const Tolerance& tolerance);
  // The entry's own tolerance, else the "*" default, else none (bit for bit).
  const Tolerance& for_entry(const offsets::OffsetEntry& entry) const noexcept;
  bool empty() const noexcept { return by_address_.empty() && !fallback_.any(); }

 private:
  std::map<std::uint16_t, Tolerance> by_address_;
  Tolerance fallback_;
};

}  // namespace spacs::bridge
