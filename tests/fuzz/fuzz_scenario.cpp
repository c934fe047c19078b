// Scenario files, as the plant and the controller each read them: every
// problem is a std::runtime_error naming what was wrong, never a crash.
#include <stdexcept>
#include <string_view>

#include "fuzz_support.hpp"
#include "spacs/control/scenario.hpp"
#include "spacs/plant/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)spacs::plant::parse_plant_scenario(text, "fuzz.json");
  } catch (const std::runtime_error& e) {
    if (std::string_view(e.what()).empty()) __builtin_trap();
  }
  spacs::fuzz::MemoryFile file(data, size);
  try {
    (void)spacs::control::load_scenario(std::filesystem::path(file.path()));
  } catch (const std::runtime_error& e) {
    if (std::string_view(e.what()).empty()) __builtin_trap();
  }
  return 0;
}
