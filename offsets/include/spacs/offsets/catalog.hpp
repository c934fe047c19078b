// The offset catalog (rows in catalog.def) as compile-time data.
//
//   const OffsetEntry& e = entry(OffsetId::kIndicatedAirspeed);   // by id
//   const OffsetEntry* e = find("indicated_airspeed");             // by name
//   const OffsetEntry* e = find_by_address(0x02BC);                // by address
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "spacs/offsets/raw_type.hpp"
#include "spacs/offsets/units.hpp"

namespace spacs::offsets {

// What an FSUIPC client may do with an offset (the simulator may also write kRead).
enum class Access : std::uint8_t { kRead, kReadWrite, kHost };

constexpr std::string_view access_name(Access access) {
  switch (access) {
    case Access::kRead: return "R";
    case Access::kReadWrite: return "RW";
    case Access::kHost: return "host";
  }
  return "?";
}

enum EntryFlags : std::uint8_t {
  kNoFlags = 0,
  kWrapsAngle = 1u << 0,  // an angle stored modulo a full turn
  kAlias = 1u << 1,       // a view of part of another entry (may overlap it)
};

struct OffsetEntry {
  std::string_view name;  // snake_case, unique
  std::uint16_t address;
  std::uint16_t size;  // bytes
  RawType type;
  Access access;
  double si_per_raw;  // si = raw * si_per_raw + si_bias
  double si_bias;
  std::string_view si_unit;       // "m/s", "rad", "1" (dimensionless), "" (text)
  std::string_view raw_encoding;  // FSUIPC's own encoding, as documented
  std::string_view description;
  std::uint8_t flags;

  constexpr std::uint32_t end() const { return std::uint32_t{address} + size; }
  constexpr bool is_numeric() const { return type != RawType::kAscii; }
  constexpr bool wraps() const { return (flags & kWrapsAngle) != 0; }
  constexpr bool is_alias() const { return (flags & kAlias) != 0; }
};

enum class OffsetId : std::uint16_t {
#define SPACS_OFFSET(id, ...) k##id,
#include "spacs/offsets/catalog.def"
#undef SPACS_OFFSET
  kCount
};

inline constexpr std::size_t kCatalogSize = static_cast<std::size_t>(OffsetId::kCount);

inline constexpr std::array<OffsetEntry, kCatalogSize> kCatalog{{
#define SPACS_OFFSET(id, name, address, size, type, access, scale, bias, unit, raw, desc, flags) \
  OffsetEntry{name, address, size, RawType::type, Access::access, scale, bias, unit, raw, desc, flags},
#include "spacs/offsets/catalog.def"
#undef SPACS_OFFSET
}};

constexpr const OffsetEntry& entry(OffsetId id) { return kCatalog[static_cast<std::size_t>(id)]; }

constexpr std::span<const OffsetEntry> catalog() { return kCatalog; }

// nullptr when there is no such entry.
const OffsetEntry* find(std::string_view name);
const OffsetEntry* find_by_address(std::uint16_t address);

// True for offsets that describe the machine the host runs on rather than the
// flight (0x3C00, the AIR file's full path): a recording made in another
// checkout or on another machine differs there and nowhere else, so replay
// reports such differences without failing on them. Kept out of the row flags
// on purpose: the flags are part of catalog_identity(), and this is a replay
// policy, not a change of encoding that should invalidate recorded logs.
constexpr bool describes_host_machine(const OffsetEntry& e) { return &e == &entry(OffsetId::kAirFilePath); }

// Parses a user's offset designation: a catalog name, or an address written
// 0x02BC / 02BC (hex, as FSUIPC users write them). nullopt when it is neither.
std::optional<std::uint16_t> parse_address(std::string_view text);

namespace internal {
constexpr std::uint64_t fnv1a(std::uint64_t hash, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) {
    hash ^= (value >> (8 * i)) & 0xFFu;
    hash *= 0x100000001B3ull;
  }
  return hash;
}
constexpr std::uint64_t fnv1a(std::uint64_t hash, std::string_view text) {
  for (char c : text) hash = fnv1a(hash, static_cast<std::uint8_t>(c), 1);
  return fnv1a(hash, 0, 1);  // separator, so that "ab","c" differs from "a","bc"
}
}  // namespace internal

// Identity of the catalog: a 64-bit FNV-1a hash of every row's name, address,
// size, type, access and scaling. It goes into the header of each offset log,
// so a log is only decoded with the catalog it was recorded under.
constexpr std::uint64_t catalog_identity() {
  std::uint64_t hash = 0xCBF29CE484222325ull;
  for (const OffsetEntry& e : kCatalog) {
    hash = internal::fnv1a(hash, e.name);
    hash = internal::fnv1a(hash, e.address, 2);
    hash = internal::fnv1a(hash, e.size, 2);
    hash = internal::fnv1a(hash, static_cast<std::uint8_t>(e.type), 1);
    hash = internal::fnv1a(hash, static_cast<std::uint8_t>(e.access), 1);
    hash = internal::fnv1a(hash, std::bit_cast<std::uint64_t>(e.si_per_raw), 8);
    hash = internal::fnv1a(hash, std::bit_cast<std::uint64_t>(e.si_bias), 8);
    hash = internal::fnv1a(hash, e.flags, 1);
  }
  return hash;
}

}  // namespace spacs::offsets
