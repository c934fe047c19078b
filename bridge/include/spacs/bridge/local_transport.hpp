// The `local` transport: an FSUIPC host inside the calling process, with the
// same semantics as the shared-memory one (batch rules, roles, doorbells). Used
// by unit tests, in-process runs (tools/spacs run --in-process) and Monte-Carlo
// campaigns, where it is the upper bound of lockstep speed.
//
// `local` and `local://NAME` name process-wide hosts: every connection opened
// with the same name shares one offset space while any of them is open.
#pragma once

#include <array>
#include <memory>
#include <mutex>
#include <string>

#include "spacs/bridge/connection.hpp"
#include "spacs/bridge/offset_space.hpp"

namespace spacs::bridge {

class LocalHost {
 public:
  LocalHost();

  // The process-wide host called `name`, created on first use.
  static std::shared_ptr<LocalHost> named(const std::string& name);

  HostOutcome process(std::span<std::byte> batch, ClientRole role) noexcept;
  Status wait_doorbell(std::uint16_t address, std::uint32_t last_seen,
                       std::chrono::nanoseconds timeout, const HandoffPolicy& policy,
                       std::uint32_t& now_value) noexcept;
  void note_connected();

  // A copy of the offset space, taken under the lock (tests, diagnostics).
  OffsetSpace snapshot();

 private:
  std::mutex mutex_;
  std::unique_ptr<OffsetSpace> space_;
  std::array<std::uint32_t, kDoorbellAddresses.size()> doorbell_waiters_{};
};

// A connection to a given in-process host (tests build hosts directly).
std::unique_ptr<Connection> connect_local(std::shared_ptr<LocalHost> host,
                                          const ConnectOptions& options, std::string uri = "local");

}  // namespace spacs::bridge
