// Reads 0x4000 and the version through spacs::bridge's typed client; prints
// "0x4000=<hex> fs=<id>" so that the install test can check it.
#include <cstdio>

#include "spacs/bridge/client.hpp"

int main() {
  auto opened = spacs::bridge::FsuipcClient::open(spacs::bridge::default_uri(), {});
  if (!opened.client) {
    std::fprintf(stderr, "%s\n", opened.message.c_str());
    return 1;
  }
  std::uint32_t value = 0;
  opened.client->read(0x4000, 4, &value);
  if (opened.client->process() != spacs::bridge::Status::kOk) return 1;
  std::printf("0x4000=%08X fs=%u\n", value, opened.client->fs_version());
  return 0;
}
