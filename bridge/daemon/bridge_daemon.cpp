#include "bridge_daemon.hpp"

#include <signal.h>

#include <cerrno>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "spacs/bridge/handoff.hpp"

namespace spacs::bridge {
namespace {

using shm::ClientSlot;
using shm::RequestState;

template <typename T>
std::atomic_ref<T> atomic(T& field) {
  return std::atomic_ref<T>(field);
}

bool process_gone(std::uint32_t pid) { return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

}  // namespace

BridgeDaemon::BridgeDaemon(const DaemonOptions& options) : options_(options) {
  shm::CreateResult created = shm::create_segment(options_.instance, 0);
  if (!created.mapping) throw std::runtime_error(created.error);
  mapping_ = std::move(created.mapping);
  creation_note_ = std::move(created.note);
  if (!options_.record_path.empty()) {
    shm::Segment& seg = mapping_->segment();
    try {
      recorder_ = std::make_unique<Recorder>(
          seg.ring, true, options_.record_path, options_.record_metadata,
          [&seg] {
            if (shm::lock_space(seg) == Status::kOk) shm::unlock_space(seg);
          });
    } catch (...) {
      shm::retire_segment(*mapping_);
      throw;
    }
  }
  service_thread_ = std::thread([this] { serve_requests(); });
}

BridgeDaemon::~BridgeDaemon() { stop(); }

void BridgeDaemon::stop() {
  if (stopping_.exchange(true)) return;
  shm::Segment& seg = mapping_->segment();
  // Wake the service thread so that it sees stopping_.
  atomic(seg.header.service_doorbell).fetch_add(1, std::memory_order_seq_cst);
  wake_waiters({&seg.header.service_doorbell, &seg.header.service_waiters, true});
  if (service_thread_.joinable()) service_thread_.join();
  if (recorder_) {
    final_recording_ = recorder_->stop();
    recorder_.reset();
  }
  shm::retire_segment(*mapping_);
}

void BridgeDaemon::tick() {
  shm::Segment& seg = mapping_->segment();
  atomic(seg.header.heartbeat_ns).store(monotonic_ns(), std::memory_order_release);
  if (shm::lock_space(seg) == Status::kOk) {
    tick_host_heartbeat(seg.space);
    shm::unlock_space(seg);
  }
  reap_departed_clients();
}

void BridgeDaemon::reap_departed_clients() {
  shm::Segment& seg = mapping_->segment();
  for (ClientSlot& slot : seg.clients) {
    const std::uint32_t pid = atomic(slot.pid).load(std::memory_order_acquire);
    if (pid == 0 || !process_gone(pid)) continue;
    atomic(seg.header.departed_batches).fetch_add(slot.batches, std::memory_order_relaxed);
    atomic(seg.header.departed_bytes).fetch_add(slot.bytes, std::memory_order_relaxed);
    atomic(seg.header.departed_rejected).fetch_add(slot.rejected, std::memory_order_relaxed);
    spdlog::info("client pid {} ({}) has gone without closing; slot freed", pid, slot.name.data());
    atomic(slot.request_state).store(static_cast<std::uint32_t>(RequestState::kIdle));
    atomic(slot.pid).store(0, std::memory_order_release);
  }
}

void BridgeDaemon::serve_requests() {
  shm::Segment& seg = mapping_->segment();
  HandoffPolicy policy;  // spin briefly, then sleep: an idle daemon costs no CPU
  while (!stopping_.load(std::memory_order_acquire)) {
    const std::uint32_t seen = atomic(seg.header.service_doorbell).load(std::memory_order_seq_cst);
    for (std::size_t i = 0; i < seg.clients.size(); ++i) {
      ClientSlot& slot = seg.clients[i];
      if (atomic(slot.request_state).load(std::memory_order_acquire) !=
          static_cast<std::uint32_t>(RequestState::kSubmitted)) {
        continue;
      }
      const std::uint32_t bytes = std::min<std::uint32_t>(slot.request_bytes, kMappingBytes);
      std::span<std::byte> batch(seg.service[i].bytes.data(), bytes);
      // Serviced batches: the daemon applies and announces on the slot's behalf.
      if (announced_pid_[i] != slot.pid) {
        announced_pid_[i] = slot.pid;
        announced_epoch_[i] = 0;
      }
      const BatchOrigin origin{static_cast<std::uint16_t>(i), slot.pid, static_cast<ClientRole>(slot.role),
                               std::string_view(slot.name.data()), &announced_epoch_[i]};
      const Status status = shm::apply_locked(seg, batch, origin);
      slot.reply_status = static_cast<std::uint32_t>(status);
      atomic(slot.request_state).store(static_cast<std::uint32_t>(RequestState::kAnswered),
                                       std::memory_order_seq_cst);
      wake_waiters({&slot.request_state, &slot.request_waiters, true});
      serviced_.fetch_add(1, std::memory_order_relaxed);
    }
    std::uint32_t now = 0;
    wait_for_change({&seg.header.service_doorbell, &seg.header.service_waiters, true}, seen,
                    std::chrono::milliseconds(100), policy, now);
  }
}

DaemonStatistics BridgeDaemon::statistics() {
  shm::Segment& seg = mapping_->segment();
  DaemonStatistics stats;
  stats.batches = atomic(seg.header.departed_batches).load();
  stats.bytes = atomic(seg.header.departed_bytes).load();
  stats.rejected = atomic(seg.header.departed_rejected).load();
  for (ClientSlot& slot : seg.clients) {
    if (atomic(slot.pid).load(std::memory_order_acquire) == 0) continue;
    ++stats.clients_attached;
    stats.batches += atomic(slot.batches).load(std::memory_order_relaxed);
    stats.bytes += atomic(slot.bytes).load(std::memory_order_relaxed);
    stats.rejected += atomic(slot.rejected).load(std::memory_order_relaxed);
  }
  stats.clients_seen = atomic(seg.header.clients_seen).load();
  stats.lock_recoveries = atomic(seg.header.lock_recoveries).load();
  stats.serviced = serviced_.load();
  stats.recording = recorder_ ? recorder_->statistics() : final_recording_;
  return stats;
}

}  // namespace spacs::bridge
