// FaultyLink: each injected fault as FSUIPC would show it, and the seeded
// schedule's reproducibility. Expectations come from the host's documented
// behaviour (0x66C2 counts writes to 0x310A; doorbells ring on write), not
// from the wrapper's own counters alone.
#include "spacs/bridge/fault_link.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "spacs/bridge/client.hpp"
#include "spacs/bridge/local_transport.hpp"
#include "spacs/offsets/catalog.hpp"
#include "spacs/offsets/well_known.hpp"

namespace spacs::bridge {
namespace {

using offsets::OffsetId;

struct Rig {
  explicit Rig(LinkFaultSchedule schedule) : host(std::make_shared<LocalHost>()) {
    ConnectOptions sim_options;
    sim_options.role = ClientRole::kSimulator;
    sim = std::make_unique<FsuipcClient>(connect_local(host, sim_options));
    EXPECT_EQ(sim->handshake(), Status::kOk);
    auto wrapped = std::make_unique<FaultyLink>(connect_local(host, ConnectOptions{}), std::move(schedule));
    link = wrapped.get();
    client = std::make_unique<FsuipcClient>(std::move(wrapped));
    EXPECT_EQ(client->handshake(), Status::kOk);  // unarmed: the handshake is clean
    link->arm();
  }
  double sim_read(OffsetId id) {
    double v = 0;
    sim->read(id, v);
    EXPECT_EQ(sim->process(), Status::kOk);
    return v;
  }
  std::shared_ptr<LocalHost> host;
  std::unique_ptr<FsuipcClient> sim, client;
  FaultyLink* link = nullptr;
};

TEST(FaultLinkTest, ADroppedBatchTimesOutAndNeverReachesTheHost) {
  LinkFaultSchedule s;
  s.drop_probability = 1.0;
  Rig rig(s);
  rig.client->write(OffsetId::kElevatorInput, 0.5);
  EXPECT_EQ(rig.client->process(), Status::kTimeout);
  EXPECT_EQ(rig.sim_read(OffsetId::kElevatorInput), 0.0);
  EXPECT_EQ(rig.link->counts().dropped, 1u);
}

TEST(FaultLinkTest, ADuplicatedBatchIsAppliedTwice) {
  LinkFaultSchedule s;
  s.duplicate_probability = 1.0;
  Rig rig(s);
  rig.client->write(OffsetId::kAxisDisconnect, static_cast<double>(offsets::kDisconnectElevator));
  ASSERT_EQ(rig.client->process(), Status::kOk);
  // The host counts every write to 0x310A at 0x66C2: two deliveries, two counts.
  EXPECT_EQ(rig.sim_read(OffsetId::kSpacsAxisDisconnectWrites), 2.0);
  EXPECT_EQ(rig.link->counts().duplicated, 1u);
}

TEST(FaultLinkTest, ADelayedBatchArrivesLate) {
  LinkFaultSchedule s;
  s.delay_probability = 1.0;
  s.delay_s = 0.02;
  Rig rig(s);
  rig.client->write(OffsetId::kElevatorInput, 0.25);
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(rig.client->process(), Status::kOk);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(20));  // a lower bound only
  EXPECT_NEAR(rig.sim_read(OffsetId::kElevatorInput), 0.25, 1.0 / 16383);
}

TEST(FaultLinkTest, AFrozenHostAnswersWithWhatTheClientLastSawAndRingsNothing) {
  LinkFaultSchedule s;
  s.freezes.push_back({0.05, 1.0});
  Rig rig(s);
  rig.sim->write(OffsetId::kSpacsSimTime, 1.5);
  ASSERT_EQ(rig.sim->process(), Status::kOk);
  double t = 0;
  rig.client->read(OffsetId::kSpacsSimTime, t);
  ASSERT_EQ(rig.client->process(), Status::kOk);
  EXPECT_EQ(t, 1.5);
  while (rig.link->counts().frozen == 0) {  // wait into the window
    rig.client->read(OffsetId::kSpacsSimTime, t);
    ASSERT_EQ(rig.client->process(), Status::kOk);
  }
  rig.sim->write(OffsetId::kSpacsSimTime, 2.5);
  rig.sim->write(OffsetId::kSpacsLockstepFrame, 7.0);  // rings 0x66D8
  ASSERT_EQ(rig.sim->process(), Status::kOk);
  rig.client->read(OffsetId::kSpacsSimTime, t);
  rig.client->write(OffsetId::kElevatorInput, 0.75);  // not delivered while frozen
  ASSERT_EQ(rig.client->process(), Status::kOk);
  EXPECT_EQ(t, 1.5);
  EXPECT_EQ(rig.sim_read(OffsetId::kElevatorInput), 0.0);
  std::uint32_t now = 0;
  EXPECT_EQ(rig.client->wait_doorbell(0x66D8, 0, std::chrono::milliseconds(10), now), Status::kTimeout);
  EXPECT_EQ(now, 0u);
  // After the window: the host's present state, and the doorbell that rang.
  EXPECT_EQ(rig.client->wait_doorbell(0x66D8, 0, std::chrono::seconds(2), now), Status::kOk);
  EXPECT_EQ(now, 7u);
  rig.client->read(OffsetId::kSpacsSimTime, t);
  ASSERT_EQ(rig.client->process(), Status::kOk);
  EXPECT_EQ(t, 2.5);
}

std::vector<bool> drops(std::uint64_t seed, int n) {
  LinkFaultSchedule s;
  s.seed = seed;
  s.drop_probability = 0.3;
  Rig rig(s);
  std::vector<bool> out;
  for (int i = 0; i < n; ++i) {
    rig.client->write(OffsetId::kElevatorInput, 0.1);
    out.push_back(rig.client->process() == Status::kTimeout);
  }
  EXPECT_EQ(rig.link->counts().batches, static_cast<std::uint64_t>(n));
  return out;
}

TEST(FaultLinkTest, TheScheduleIsSeeded) {
  const std::vector<bool> a = drops(42, 2000), b = drops(42, 2000), c = drops(43, 2000);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const auto n = static_cast<double>(std::count(a.begin(), a.end(), true));
  EXPECT_NEAR(n / 2000.0, 0.3, 0.05);  // 5 sigma of a binomial(2000, 0.3) is 0.051
}

TEST(FaultLinkTest, AnInvalidScheduleIsRefusedNamingTheField) {
  LinkFaultSchedule s;
  s.drop_probability = 0.7;
  s.duplicate_probability = 0.5;
  try {
    FaultyLink link(connect_local(std::make_shared<LocalHost>(), ConnectOptions{}), s);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("must not exceed 1"), std::string::npos) << e.what();
  }
  s = {};
  s.freezes.push_back({1.0, 0.0});
  EXPECT_THROW(FaultyLink(connect_local(std::make_shared<LocalHost>(), ConnectOptions{}), s), std::invalid_argument);
}

}  // namespace
}  // namespace spacs::bridge
