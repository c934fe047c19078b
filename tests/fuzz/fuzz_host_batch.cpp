// The FSUIPC batch decoder and host processing on arbitrary bytes. Beyond
// "no crash" it checks the host's promises: a rejected batch changes nothing;
// an accepted batch leaves the journal closed, and its undo log restores the
// space exactly (the robust-lock recovery path).
#include <cstring>
#include <memory>

#include "spacs/bridge/batch.hpp"
#include "spacs/bridge/host.hpp"
#include "spacs/bridge/offset_log.hpp"

using namespace spacs::bridge;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auto space = std::make_unique<OffsetSpace>();
  static auto before = std::make_unique<OffsetSpace>();
  static auto journal = std::make_unique<WriteJournal>();
  static std::array<std::byte, kMappingBytes> buffer;
  if (size < 1) return 0;
  const ClientRole role = (data[0] & 1) != 0 ? ClientRole::kSimulator : ClientRole::kClient;
  const std::size_t n = std::min(size - 1, buffer.size());
  std::memcpy(buffer.data(), data + 1, n);
  std::span<std::byte> batch(buffer.data(), n);

  initialize_offset_space(*space);
  *before = *space;
  const HostOutcome outcome = apply_batch(batch, *space, role, journal.get());
  if (!outcome.accepted()) {
    if (std::memcmp(space.get(), before.get(), sizeof(OffsetSpace)) != 0) __builtin_trap();
  } else {
    if (journal->active != 0) __builtin_trap();
    journal->active = 1;
    roll_back(*journal, *space);
    if (std::memcmp(space.get(), before.get(), sizeof(OffsetSpace)) != 0) __builtin_trap();
  }
  (void)list_records(batch);
  log::clear_client_pointers(batch);
  (void)describe(check_batch(batch));
  return 0;
}
