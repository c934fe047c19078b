// What the Python and MATLAB/Octave bindings share: naming an offset (catalog
// name or raw address), a client whose queued reads own their results (a
// scripting language has no pointers to hand to FsuipcClient), and the errors
// both translate into their own exceptions.
//
//   auto s = Session::open("shm://default", "my-script", ClientRole::kClient, 1.5);
//   s->queue_read(resolve("pitch"));
//   s->queue_write(resolve("elevator_input"), -0.1);
//   std::vector<Value> replies = s->process();   // one round trip; replies[0] is the pitch in rad
//
// Unlike the cyclic C++ API this layer allocates and throws: a script's step
// costs tens of microseconds of interpreter anyway, and an exception is the
// only error a script user reads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "spacs/bridge/client.hpp"
#include "spacs/bridge/status.hpp"
#include "spacs/offsets/catalog.hpp"

namespace spacs::bindings {

// An FSUIPC call failed; what() is "FSUIPC_ERR_NOFS: <what happened>".
class FsuipcFailure : public std::runtime_error {
 public:
  FsuipcFailure(bridge::Status status, const std::string& detail);
  bridge::Status status() const { return status_; }

 private:
  bridge::Status status_;
};

// A name that is not in the catalog (Python: KeyError).
class UnknownName : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};
// Other bad arguments (address out of range, wrong size, non-finite value) are
// std::invalid_argument (Python: ValueError).

// Where a request goes: a whole catalog entry (SI values) or raw bytes.
struct Target {
  const offsets::OffsetEntry* entry = nullptr;  // null: raw bytes
  std::uint32_t address = 0;
  std::uint32_t size = 0;
};

// A catalog entry by its snake_case name; UnknownName otherwise.
Target resolve(std::string_view name);
// Raw bytes at `address` (0x0000-0xFFFF). Without `size`, the size of the
// catalog entry that starts there (std::invalid_argument when none does).
Target resolve(std::int64_t address, std::optional<std::int64_t> size);

// A read's result: SI value (numeric entry), text (ASCIIZ entry) or raw bytes.
using Value = std::variant<double, std::string, std::vector<std::byte>>;

// "client" or "simulator"; std::invalid_argument otherwise.
bridge::ClientRole parse_role(std::string_view role);

class Session {
 public:
  // Opens `uri` ("" = SPACS_FSUIPC or shm://default) and runs the FSUIPC Open
  // handshake; FsuipcFailure (NOFS, VERSION, ...) with the transport's message.
  static std::unique_ptr<Session> open(std::string_view uri, const std::string& application_name,
                                       bridge::ClientRole role, double open_timeout_s);

  void queue_read(const Target& target);
  // SI value into a numeric catalog entry (rounded and saturated by its codec).
  void queue_write(const Target& target, double si);
  // Raw bytes; their count must be target.size.
  void queue_write(const Target& target, const std::vector<std::byte>& bytes);
  std::size_t queued() const { return requests_; }
  std::size_t queued_reads() const { return reads_.size(); }

  // Sends the queue as one batch; the replies of the queued reads in order.
  // The queue is empty afterwards whatever the outcome, as FSUIPC_Process.
  std::vector<Value> process();

  // Blocks until the doorbell word (spacs_lockstep_frame / _ack) differs from
  // `last_seen`, at most timeout_s; returns the word. FsuipcFailure on timeout
  // (TIMEOUT) or a lost host (SENDMSG).
  std::uint32_t wait_doorbell(std::uint16_t address, std::uint32_t last_seen, double timeout_s);

  void close();
  bool is_open() const { return client_ != nullptr; }
  const std::string& uri() const { return uri_; }
  std::uint32_t fsuipc_version() const;
  std::uint32_t fs_version() const;

 private:
  struct PendingRead {
    Target target;
    std::vector<std::byte> reply;
  };
  bridge::FsuipcClient& live();
  void check(bridge::Status status, const char* what);

  std::unique_ptr<bridge::FsuipcClient> client_;
  std::string uri_;
  std::vector<PendingRead> reads_;
  std::size_t requests_ = 0;
};

}  // namespace spacs::bindings
