// FsuipcClient over the in-process `local` transport: the SDK's client-side
// semantics and typed SI access, with the same host rules as shm.
#include "spacs/bridge/local_transport.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "spacs/bridge/client.hpp"
#include "spacs/offsets/catalog.hpp"

namespace spacs::bridge {
namespace {

using offsets::OffsetId;

std::unique_ptr<FsuipcClient> client_of(std::shared_ptr<LocalHost> host, ClientRole role) {
  ConnectOptions options;
  options.role = role;
  auto client = std::make_unique<FsuipcClient>(connect_local(std::move(host), options));
  EXPECT_EQ(client->handshake(), Status::kOk);
  return client;
}

TEST(LocalTransportTest, HandshakeReportsFs2004AndTheEmulatedVersion) {
  auto host = std::make_shared<LocalHost>();
  auto client = client_of(host, ClientRole::kClient);
  EXPECT_EQ(client->fs_version(), 7u);
  EXPECT_EQ(client->fsuipc_version(), 0x39800001u);
  ConnectOptions options;
  FsuipcClient wrong(connect_local(host, options));
  EXPECT_EQ(wrong.handshake(8 /* SIM_FSX */), Status::kWrongFs);
}

TEST(LocalTransportTest, ProcessWithNothingQueuedIsNoData) {
  auto client = client_of(std::make_shared<LocalHost>(), ClientRole::kClient);
  EXPECT_EQ(client->process(), Status::kNoData);
}

TEST(LocalTransportTest, TypedAccessRoundTripsInSi) {
  auto host = std::make_shared<LocalHost>();
  auto sim = client_of(host, ClientRole::kSimulator);
  auto ctl = client_of(host, ClientRole::kClient);
  sim->write(OffsetId::kPitch, 0.25);
  sim->write(OffsetId::kAltitude, 5000.125);
  sim->write(OffsetId::kTrueAirspeed, 213.0);
  ASSERT_EQ(sim->process(), Status::kOk);
  double pitch_rad = 0, altitude_m = 0, tas_mps = 0;
  ctl->read(OffsetId::kPitch, pitch_rad);
  ctl->read(OffsetId::kAltitude, altitude_m);
  ctl->read(OffsetId::kTrueAirspeed, tas_mps);
  ASSERT_EQ(ctl->process(), Status::kOk);
  EXPECT_NEAR(pitch_rad, 0.25, 2 * units::kPi / 4294967296.0);
  EXPECT_DOUBLE_EQ(altitude_m, 5000.125);
  EXPECT_NEAR(tas_mps, 213.0, units::kKtToMps / 128.0);
  // The client cannot write read-only state (TAS); pitch, which FSUIPC lets
  // clients set in slew or pause, it can.
  ctl->write(OffsetId::kTrueAirspeed, 10.0);
  ctl->write(OffsetId::kPitch, -1.0);
  ASSERT_EQ(ctl->process(), Status::kOk);
  ctl->read(OffsetId::kTrueAirspeed, tas_mps);
  ctl->read(OffsetId::kPitch, pitch_rad);
  ASSERT_EQ(ctl->process(), Status::kOk);
  EXPECT_NEAR(tas_mps, 213.0, units::kKtToMps / 128.0);
  EXPECT_NEAR(pitch_rad, -1.0, 1e-8);
}

TEST(LocalTransportTest, TypedTextEntryIsRefused) {
  auto client = client_of(std::make_shared<LocalHost>(), ClientRole::kClient);
  double unused = 0;
  EXPECT_EQ(client->read(OffsetId::kAircraftTitle, unused), Status::kData);
}

TEST(LocalTransportTest, RejectedBatchDeliversNothing) {
  auto client = client_of(std::make_shared<LocalHost>(), ClientRole::kClient);
  std::uint32_t version = 0;
  client->read(0x3304, 4, &version);
  client->read(0xFFFF, 8, &version);
  EXPECT_EQ(client->process(), Status::kData);
  EXPECT_EQ(version, 0u);  // FSUIPC_ERR_DATA copies no reads (IPCuser.c)
  // The queue was reset: the next batch is independent.
  client->read(0x3304, 4, &version);
  EXPECT_EQ(client->process(), Status::kOk);
  EXPECT_EQ(version, 0x39800001u);
}

TEST(LocalTransportTest, NamedHostsAreSharedWhileInUse) {
  auto a = LocalHost::named("shared-test");
  auto b = LocalHost::named("shared-test");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, LocalHost::named("other-test"));
  auto opened = open_connection("local://shared-test", {});
  ASSERT_TRUE(opened.connection);
  EXPECT_EQ(opened.connection->uri(), "local://shared-test");
}

TEST(LocalTransportTest, DoorbellOnlyOnDoorbellWords) {
  auto host = std::make_shared<LocalHost>();
  auto ctl = client_of(host, ClientRole::kClient);
  std::uint32_t now = 0;
  EXPECT_EQ(ctl->wait_doorbell(0x4000, 0, std::chrono::milliseconds(1), now), Status::kData);
  EXPECT_EQ(ctl->wait_doorbell(0x66D8, 0, std::chrono::milliseconds(5), now), Status::kTimeout);
  std::thread sim_thread([&] {
    auto sim = client_of(host, ClientRole::kSimulator);
    sim->write(OffsetId::kSpacsLockstepFrame, 3.0);
    sim->process();
  });
  EXPECT_EQ(ctl->wait_doorbell(0x66D8, 0, std::chrono::seconds(5), now), Status::kOk);
  EXPECT_EQ(now, 3u);
  sim_thread.join();
}

TEST(LocalTransportTest, UnknownUrisExplainThemselves) {
  auto opened = open_connection("udp://somewhere", {});
  EXPECT_FALSE(opened.connection);
  EXPECT_EQ(opened.status, Status::kNoFs);
  EXPECT_NE(opened.message.find("unknown FSUIPC URI"), std::string::npos);
  EXPECT_NE(open_connection("shm://x?fast", {}).message.find("unknown option"), std::string::npos);
}

}  // namespace
}  // namespace spacs::bridge
