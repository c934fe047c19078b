#include "spacs/offsets/catalog.hpp"

#include <charconv>

namespace spacs::offsets {

const OffsetEntry* find(std::string_view name) {
  for (const OffsetEntry& e : kCatalog) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

const OffsetEntry* find_by_address(std::uint16_t address) {
  // Prefer the primary entry over an alias starting at the same address.
  const OffsetEntry* alias = nullptr;
  for (const OffsetEntry& e : kCatalog) {
    if (e.address != address) continue;
    if (!e.is_alias()) return &e;
    alias = &e;
  }
  return alias;
}

std::optional<std::uint16_t> parse_address(std::string_view text) {
  if (const OffsetEntry* e = find(text)) return e->address;
  if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) text.remove_prefix(2);
  if (text.empty() || text.size() > 4) return std::nullopt;
  unsigned value = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value, 16);
  if (ec != std::errc{} || ptr != text.data() + text.size()) return std::nullopt;
  return static_cast<std::uint16_t>(value);
}

}  // namespace spacs::offsets
