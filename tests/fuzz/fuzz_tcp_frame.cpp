// The tcp framing: frame headers and the payloads a server parses.
#include <span>
#include <string>

#include "spacs/bridge/tcp_protocol.hpp"

using namespace spacs::bridge;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto* bytes = reinterpret_cast<const std::byte*>(data);
  if (size >= tcp::kHeaderBytes) {
    std::string why;
    const auto header = tcp::decode_header(bytes, why);
    if (header && header->payload_bytes > tcp::kMaxFramePayload) __builtin_trap();
    if (!header && why.empty()) __builtin_trap();  // a refusal always says why
  }
  const std::span<const std::byte> payload(bytes, size);
  if (const auto hello = tcp::parse_hello(payload); hello && hello->name.size() > tcp::kMaxNameBytes) __builtin_trap();
  (void)tcp::parse_wait(payload);
  std::string why;
  (void)tcp::parse_endpoint(std::string_view(reinterpret_cast<const char*>(data), size), why, (size & 1) != 0);
  return 0;
}
