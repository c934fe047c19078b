#include "spacs/bridge/local_transport.hpp"

#include <map>

namespace spacs::bridge {
namespace {

class LocalConnection final : public Connection {
 public:
  LocalConnection(std::shared_ptr<LocalHost> host, const ConnectOptions& options, std::string uri)
      : host_(std::move(host)), role_(options.role), policy_(options.handoff), uri_(std::move(uri)) {
    host_->note_connected();
  }

  Status transact(std::span<std::byte> batch) noexcept override {
    return host_->process(batch, role_).accepted() ? Status::kOk : Status::kData;
  }

  Status wait_doorbell(std::uint16_t address, std::uint32_t last_seen,
                       std::chrono::nanoseconds timeout, std::uint32_t& now_value) noexcept override {
    return host_->wait_doorbell(address, last_seen, timeout, policy_, now_value);
  }

  const std::string& uri() const override { return uri_; }

 private:
  std::shared_ptr<LocalHost> host_;
  ClientRole role_;
  HandoffPolicy policy_;
  std::string uri_;
};

}  // namespace

LocalHost::LocalHost() : space_(std::make_unique<OffsetSpace>()) {
  initialize_offset_space(*space_);
}

std::shared_ptr<LocalHost> LocalHost::named(const std::string& name) {
  // Weak references: a named host lives while a connection uses it, so a new
  // in-process run in the same process starts from a fresh space.
  static std::mutex registry_mutex;
  static std::map<std::string, std::weak_ptr<LocalHost>> registry;
  std::lock_guard lock(registry_mutex);
  std::weak_ptr<LocalHost>& slot = registry[name];
  std::shared_ptr<LocalHost> host = slot.lock();
  if (!host) {
    host = std::make_shared<LocalHost>();
    slot = host;
  }
  return host;
}

HostOutcome LocalHost::process(std::span<std::byte> batch, ClientRole role) noexcept {
  HostOutcome outcome;
  {
    std::lock_guard lock(mutex_);
    outcome = apply_batch(batch, *space_, role, nullptr);
  }
  for (std::size_t i = 0; i < kDoorbellAddresses.size(); ++i) {
    if ((outcome.doorbells_rung & (1u << i)) == 0) continue;
    wake_waiters({reinterpret_cast<std::uint32_t*>(space_->at(kDoorbellAddresses[i])),
                  &doorbell_waiters_[i], false});
  }
  return outcome;
}

Status LocalHost::wait_doorbell(std::uint16_t address, std::uint32_t last_seen,
                                std::chrono::nanoseconds timeout, const HandoffPolicy& policy,
                                std::uint32_t& now_value) noexcept {
  const int index = doorbell_index(address);
  if (index < 0) return Status::kData;
  const auto i = static_cast<std::size_t>(index);
  const WaitResult r = wait_for_change(
      {reinterpret_cast<std::uint32_t*>(space_->at(address)), &doorbell_waiters_[i], false},
      last_seen, timeout, policy, now_value);
  return r == WaitResult::kChanged ? Status::kOk : Status::kTimeout;
}

void LocalHost::note_connected() {
  std::lock_guard lock(mutex_);
  note_application_connected(*space_);
}

OffsetSpace LocalHost::snapshot() {
  std::lock_guard lock(mutex_);
  return *space_;
}

std::unique_ptr<Connection> connect_local(std::shared_ptr<LocalHost> host,
                                          const ConnectOptions& options, std::string uri) {
  return std::make_unique<LocalConnection>(std::move(host), options, std::move(uri));
}

}  // namespace spacs::bridge
