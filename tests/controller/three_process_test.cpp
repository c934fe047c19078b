// herbst-case1 through the real processes: spacs-bridge (its own instance),
// spacs-plant --mode lockstep and spacs-controller --lockstep as separate
// programs over shm://INSTANCE; the controller's metrics.json must meet the
// scenario's bounds, and a controller whose plant dies must exit 3 naming it.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/daemon_process.hpp"

namespace {

pid_t spawn(std::vector<std::string> args, const std::string& log) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid, int timeout_s) {
  for (int i = 0; i < timeout_s * 100; ++i) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  return -1;
}

std::string slurp(const std::string& f) {
  std::ifstream in(f);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(ThreeProcesses, HerbstCase1ThroughTheBridgeMeetsItsBounds) {
  const std::string instance = spacs::testing::unique_instance("ctl3p");
  spacs::testing::DaemonProcess bridge(instance);
  const std::string uri = "shm://" + instance;
  const std::string dir = "/tmp/spacs-3p-" + instance;
  std::filesystem::create_directories(dir);
  const pid_t plant = spawn({SPACS_PLANT_EXE, "--scenario", "herbst-case1", "--fsuipc", uri, "--mode", "lockstep"},
                            dir + "/plant.log");
  const pid_t ctl = spawn({SPACS_CONTROLLER_EXE, "--scenario", "herbst-case1", "--fsuipc", uri, "--lockstep",
                           "--metrics", dir + "/metrics.json", "--telemetry", dir + "/telemetry.csv",
                           "--telemetry-every", "10"},
                          dir + "/controller.log");
  const int ctl_rc = wait_exit(ctl, 120);
  const int plant_rc = wait_exit(plant, 20);
  ASSERT_EQ(ctl_rc, 0) << slurp(dir + "/controller.log");
  EXPECT_EQ(plant_rc, 0) << slurp(dir + "/plant.log");
  const auto m = nlohmann::json::parse(std::ifstream(dir + "/metrics.json"));
  EXPECT_EQ(m["scenario"], "herbst-case1");
  EXPECT_EQ(m["strategy"], "symmetric-adaptive");
  EXPECT_FALSE(m["diverged"].get<bool>());
  EXPECT_TRUE(m["passed"].get<bool>()) << m.dump(2);
  EXPECT_GE(m["duration_s"].get<double>(), 19.99);
  std::filesystem::remove_all(dir);
}

TEST(ThreeProcesses, ControllerExitsThreeWhenThePlantDies) {
  const std::string instance = spacs::testing::unique_instance("ctldead");
  spacs::testing::DaemonProcess bridge(instance);
  const std::string uri = "shm://" + instance;
  const std::string dir = "/tmp/spacs-dead-" + instance;
  std::filesystem::create_directories(dir);
  // Both in real time (the controller on its own 1 kHz clock), so the kill
  // lands mid-run; the controller must notice the silence and stop after 1 s.
  const pid_t plant = spawn({SPACS_PLANT_EXE, "--scenario", "herbst-case1", "--fsuipc", uri, "--mode", "realtime"},
                            dir + "/plant.log");
  const pid_t ctl = spawn({SPACS_CONTROLLER_EXE, "--scenario", "herbst-case1", "--fsuipc", uri},
                          dir + "/controller.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(plant, SIGKILL);
  ::waitpid(plant, nullptr, 0);
  const int rc = wait_exit(ctl, 10);
  EXPECT_EQ(rc, 3) << slurp(dir + "/controller.log");
  EXPECT_NE(slurp(dir + "/controller.log").find("plant stopped publishing frames"), std::string::npos)
      << slurp(dir + "/controller.log");
  std::filesystem::remove_all(dir);
}

TEST(ThreeProcesses, ControllerExitsThreeWhenTheBridgeStops) {
  const std::string instance = spacs::testing::unique_instance("ctlnobridge");
  auto bridge = std::make_unique<spacs::testing::DaemonProcess>(instance);
  const std::string uri = "shm://" + instance;
  const std::string dir = "/tmp/spacs-nobridge-" + instance;
  std::filesystem::create_directories(dir);
  const pid_t plant = spawn({SPACS_PLANT_EXE, "--scenario", "herbst-case1", "--fsuipc", uri, "--mode", "realtime"},
                            dir + "/plant.log");
  const pid_t ctl = spawn({SPACS_CONTROLLER_EXE, "--scenario", "herbst-case1", "--fsuipc", uri},
                          dir + "/controller.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  bridge->signal(SIGTERM);  // an orderly stop: clients see FSUIPC_ERR_SENDMSG
  bridge->wait();
  const int rc = wait_exit(ctl, 10);
  wait_exit(plant, 10);
  const std::string log = slurp(dir + "/controller.log");
  EXPECT_EQ(rc, 3) << log;
  EXPECT_TRUE(log.find("bridge lost") != std::string::npos || log.find("plant stopped publishing") != std::string::npos)
      << log;
  std::filesystem::remove_all(dir);
}

TEST(ThreeProcesses, BadScenarioIsExitTwo) {
  const pid_t ctl = spawn({SPACS_CONTROLLER_EXE, "--scenario", "no-such-scenario", "--fsuipc", "local"},
                          "/tmp/spacs-ctl-bad.log");
  EXPECT_EQ(wait_exit(ctl, 10), 2);
}

}  // namespace
