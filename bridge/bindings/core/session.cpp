#include "session.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "spacs/offsets/codec.hpp"

namespace spacs::bindings {

using bridge::Status;

namespace {

std::string hex(std::uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04X", value);
  return text;
}

}  // namespace

FsuipcFailure::FsuipcFailure(Status status, const std::string& detail)
    : std::runtime_error(std::string(bridge::status_name(status)) + ": " + detail), status_(status) {}

Target resolve(std::string_view name) {
  const offsets::OffsetEntry* e = offsets::find(name);
  if (e == nullptr) {
    throw UnknownName("no offset named '" + std::string(name) +
                      "' in the catalog (spacs.offsets() / spacs offsets list name them all)");
  }
  return {e, e->address, e->size};
}

Target resolve(std::int64_t address, std::optional<std::int64_t> size) {
  if (address < 0 || address > 0xFFFF) {
    throw std::invalid_argument("offset address " + std::to_string(address) +
                                " is outside the FSUIPC offset space 0x0000-0xFFFF");
  }
  const auto a = static_cast<std::uint32_t>(address);
  if (!size) {
    const offsets::OffsetEntry* e = offsets::find_by_address(static_cast<std::uint16_t>(a));
    if (e == nullptr) {
      throw std::invalid_argument("no catalog entry starts at " + hex(a) + ": give the size in bytes");
    }
    return {nullptr, a, e->size};
  }
  if (*size < 1 || a + static_cast<std::uint64_t>(*size) > 0x10000) {
    throw std::invalid_argument("size " + std::to_string(*size) + " at " + hex(a) +
                                " must be at least 1 and end within the offset space (0x10000)");
  }
  return {nullptr, a, static_cast<std::uint32_t>(*size)};
}

bridge::ClientRole parse_role(std::string_view role) {
  if (role == "client") return bridge::ClientRole::kClient;
  if (role == "simulator") return bridge::ClientRole::kSimulator;
  throw std::invalid_argument("role '" + std::string(role) + "' is neither 'client' nor 'simulator'");
}

std::unique_ptr<Session> Session::open(std::string_view uri, const std::string& application_name,
                                       bridge::ClientRole role, double open_timeout_s) {
  if (!(open_timeout_s > 0.0 && open_timeout_s < 3600.0)) {
    throw std::invalid_argument("open timeout " + std::to_string(open_timeout_s) + " s must be in (0, 3600)");
  }
  bridge::ConnectOptions options;
  options.role = role;
  options.application_name = application_name;
  options.open_timeout = std::chrono::milliseconds(static_cast<long>(open_timeout_s * 1000.0));
  const std::string chosen = uri.empty() ? bridge::default_uri() : std::string(uri);
  auto opened = bridge::FsuipcClient::open(chosen, options);
  if (!opened.client) {
    throw FsuipcFailure(opened.status, opened.message.empty() ? "cannot open " + chosen : opened.message);
  }
  auto session = std::unique_ptr<Session>(new Session());
  session->client_ = std::move(opened.client);
  session->uri_ = chosen;
  return session;
}

bridge::FsuipcClient& Session::live() {
  if (!client_) throw FsuipcFailure(Status::kNotOpen, "the connection to " + uri_ + " is closed");
  return *client_;
}

void Session::check(Status status, const char* what) {
  if (status == Status::kOk) return;
  const std::string detail = std::string(what) + " (" + std::string(bridge::status_message(status)) + ")";
  if (status == Status::kSize) {
    throw FsuipcFailure(status, detail + ": the batch is full (0x7F00 bytes); call process() first");
  }
  throw FsuipcFailure(status, detail);
}

void Session::queue_read(const Target& target) {
  bridge::FsuipcClient& fs = live();
  PendingRead pending{target, std::vector<std::byte>(target.size)};
  // The reply buffer is heap storage owned by `pending`; moving it into
  // reads_ keeps its address, which the batch holds until process().
  check(fs.read(target.address, target.size, pending.reply.data()), "queueing a read");
  reads_.push_back(std::move(pending));
  ++requests_;
}

void Session::queue_write(const Target& target, double si) {
  bridge::FsuipcClient& fs = live();
  if (target.entry == nullptr || !target.entry->is_numeric()) {
    throw std::invalid_argument("a number can only be written to a numeric catalog entry by name; write " +
                                hex(target.address) + " as raw bytes");
  }
  if (!std::isfinite(si)) {
    throw std::invalid_argument("value for '" + std::string(target.entry->name) + "' must be finite, not " +
                                std::to_string(si));
  }
  std::array<std::byte, 8> raw{};
  offsets::encode(*target.entry, si, raw.data());
  check(fs.write(target.address, target.size, raw.data()), "queueing a write");
  ++requests_;
}

void Session::queue_write(const Target& target, const std::vector<std::byte>& bytes) {
  bridge::FsuipcClient& fs = live();
  if (bytes.size() != target.size) {
    throw std::invalid_argument(std::to_string(bytes.size()) + " bytes given for " + std::to_string(target.size) +
                                " bytes at " + hex(target.address));
  }
  check(fs.write(target.address, target.size, bytes.data()), "queueing a write");
  ++requests_;
}

std::vector<Value> Session::process() {
  bridge::FsuipcClient& fs = live();
  std::vector<PendingRead> reads = std::move(reads_);
  reads_.clear();
  requests_ = 0;
  check(fs.process(), ("process() on " + uri_).c_str());
  std::vector<Value> values;
  values.reserve(reads.size());
  for (PendingRead& r : reads) {
    const offsets::OffsetEntry* e = r.target.entry;
    if (e != nullptr && e->is_numeric()) {
      values.emplace_back(offsets::decode(*e, r.reply.data()));
    } else if (e != nullptr) {
      std::string text;
      for (std::byte b : r.reply) {
        if (b == std::byte{0}) break;
        text += static_cast<char>(b);
      }
      values.emplace_back(std::move(text));
    } else {
      values.emplace_back(std::move(r.reply));
    }
  }
  return values;
}

std::uint32_t Session::wait_doorbell(std::uint16_t address, std::uint32_t last_seen, double timeout_s) {
  bridge::FsuipcClient& fs = live();
  if (!(timeout_s >= 0.0 && timeout_s < 3600.0)) {
    throw std::invalid_argument("doorbell timeout " + std::to_string(timeout_s) + " s must be in [0, 3600)");
  }
  std::uint32_t now = 0;
  const auto timeout = std::chrono::nanoseconds(static_cast<std::int64_t>(timeout_s * 1e9));
  const Status s = fs.wait_doorbell(address, last_seen, timeout, now);
  if (s == Status::kTimeout) {
    throw FsuipcFailure(s, "doorbell " + hex(address) + " still " + std::to_string(last_seen) + " after " +
                               std::to_string(timeout_s) + " s (is the simulator running in lockstep?)");
  }
  check(s, ("waiting for doorbell " + hex(address)).c_str());
  return now;
}

void Session::close() {
  client_.reset();
  reads_.clear();
  requests_ = 0;
}

std::uint32_t Session::fsuipc_version() const { return client_ ? client_->fsuipc_version() : 0; }
std::uint32_t Session::fs_version() const { return client_ ? client_->fs_version() : 0; }

}  // namespace spacs::bindings
