// spacs demo: until the plant emulator and the controller land, the demo
// starts a bridge and shows the FSUIPC protocol working end to end: a
// simulator-role client writes a synthetic climb through the catalog's
// encodings and an FSUIPC client reads the paper's offsets back.
#include <signal.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "child_process.hpp"
#include "commands.hpp"
#include "spacs/bridge/client.hpp"
#include "spacs/bridge/shm_segment.hpp"
#include "spacs/offsets/catalog.hpp"

namespace spacs::tools {
namespace {

using bridge::ClientRole;
using bridge::FsuipcClient;
using bridge::Status;
using offsets::OffsetId;

int run_demo() {
  const std::string instance = "demo-" + std::to_string(::getpid());
  const std::string log = "/tmp/spacs-" + instance + "-bridge.log";
  ChildProcess bridge_process("spacs-bridge", executable_dir() + "/spacs-bridge",
                              {"--instance", instance}, log);
  const std::string uri = "shm://" + instance;
  bridge::ConnectOptions sim_options;
  sim_options.role = ClientRole::kSimulator;
  sim_options.application_name = "spacs-demo-sim";
  auto sim = FsuipcClient::open(uri, sim_options);
  auto client = FsuipcClient::open(uri, {});
  if (!sim.client || !client.client) {
    std::fprintf(stderr, "demo: %s%s\n", sim.message.c_str(), client.message.c_str());
    return 3;
  }
  std::printf("spacs demo: bridge pid %d serving %s; FSUIPC %08X, sim id %u (FS2004)\n",
              bridge_process.pid(), uri.c_str(), client.client->fsuipc_version(),
              client.client->fs_version());
  std::printf("%6s %10s %12s %10s %14s\n", "t [s]", "0x02BC raw", "IAS [m/s]", "0x0574 [m]",
              "pitch [deg]");
  for (int k = 0; k <= 10; ++k) {
    const double t_s = 0.5 * k;
    sim.client->write(OffsetId::kIndicatedAirspeed, 100.0 + 2.0 * t_s);
    sim.client->write(OffsetId::kAltitude, 50.0 * t_s * t_s);
    sim.client->write(OffsetId::kPitch, 0.2 * std::sin(t_s));
    if (sim.client->process() != Status::kOk) return 3;
    std::int32_t raw_ias = 0, whole_m = 0;
    double ias_mps = 0, pitch_rad = 0;
    client.client->read(0x02BC, 4, &raw_ias);
    client.client->read(0x0574, 4, &whole_m);
    client.client->read(OffsetId::kIndicatedAirspeed, ias_mps);
    client.client->read(OffsetId::kPitch, pitch_rad);
    if (client.client->process() != Status::kOk) return 3;
    std::printf("%6.1f %10d %12.3f %10d %14.3f\n", t_s, raw_ias, ias_mps, whole_m,
                pitch_rad * 180.0 / 3.141592653589793);
  }
  std::printf("\nThe closed SIL loop (spacs-plant + spacs-controller, herbst-case1) replaces this\n"
              "demo once they are built; see README.md \"What works\".\n");
  bridge_process.stop(SIGTERM, std::chrono::seconds(2));
  std::filesystem::remove(log);
  return 0;
}

}  // namespace

void add_demo_command(CLI::App& app, Action& action) {
  CLI::App* demo = app.add_subcommand("demo", "the main job (see README.md)");
  demo->allow_extras();
  demo->callback([&action] { action = run_demo; });
}

}  // namespace spacs::tools
