// spacs-bridge: the FSUIPC host daemon (what FSUIPC.dll is inside FS2004).
//
// It creates and owns the instance's shared segment, keeps its heartbeat
// (every 50 ms; INTERFACES.md allows 100), answers batches in serviced mode,
// reaps the slots of clients that died, and on stop retires the segment so
// that clients fail at once instead of after the stale limit. The hot path of
// a local client does not involve it at all.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "spacs/bridge/recorder.hpp"
#include "spacs/bridge/shm_segment.hpp"

namespace spacs::bridge {

struct DaemonOptions {
  std::string instance = "default";
  std::string record_path;              // empty: no recording
  std::string record_metadata = "{}";   // JSON object for the log header (what replay needs)
};

struct DaemonStatistics {
  std::size_t clients_attached = 0;
  std::uint64_t clients_seen = 0;
  std::uint64_t batches = 0;
  std::uint64_t bytes = 0;
  std::uint64_t rejected = 0;
  std::uint64_t serviced = 0;
  std::uint64_t lock_recoveries = 0;
  RecordingStatistics recording;
};

class BridgeDaemon {
 public:
  // Creates the segment; throws std::runtime_error with the reason (a live
  // instance, another user's object, a bad name) so that it reaches the shell
  // before anything is served.
  explicit BridgeDaemon(const DaemonOptions& options);
  ~BridgeDaemon();
  BridgeDaemon(const BridgeDaemon&) = delete;
  BridgeDaemon& operator=(const BridgeDaemon&) = delete;

  // One heartbeat: stamps the segment, ticks 0x66E8 and 0x337E, reaps dead clients.
  void tick();
  DaemonStatistics statistics();
  // Stops serving and retires the segment (idempotent).
  void stop();

  const std::string& creation_note() const { return creation_note_; }

 private:
  void serve_requests();
  void reap_departed_clients();

  DaemonOptions options_;
  std::unique_ptr<shm::MappedSegment> mapping_;
  std::string creation_note_;
  std::unique_ptr<Recorder> recorder_;
  RecordingStatistics final_recording_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> serviced_{0};
  std::thread service_thread_;
  // Per slot, for serviced batches: whose name was announced to which recording.
  std::array<std::uint32_t, shm::kMaxClients> announced_pid_{};
  std::array<std::uint32_t, shm::kMaxClients> announced_epoch_{};
};

}  // namespace spacs::bridge
