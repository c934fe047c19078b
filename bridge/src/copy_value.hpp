// Copies of FSUIPC values: 1 to 8 bytes each, a hundred or more per batch on
// the hot path. Fixed-size copies compile to one move; a memcpy of a size
// known only at run time is a library call per value.
#pragma once

#include <cstddef>
#include <cstring>

namespace spacs::bridge {

inline void copy_value(std::byte* dst, const std::byte* src, std::size_t n) noexcept {
  switch (n) {
    case 0: return;
    case 1: std::memcpy(dst, src, 1); return;
    case 2: std::memcpy(dst, src, 2); return;
    case 4: std::memcpy(dst, src, 4); return;
    case 8: std::memcpy(dst, src, 8); return;
    default: std::memcpy(dst, src, n); return;
  }
}

}  // namespace spacs::bridge
