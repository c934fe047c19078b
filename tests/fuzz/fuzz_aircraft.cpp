// Aircraft data files: validated with errors that name the file, field and
// problem, never a crash.
#include <stdexcept>
#include <string_view>

#include "fuzz_support.hpp"
#include "spacs/plant/aircraft_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  spacs::fuzz::MemoryFile file(data, size);
  try {
    (void)spacs::plant::AircraftModel::load(file.path());
  } catch (const std::runtime_error& e) {
    if (std::string_view(e.what()).empty()) __builtin_trap();
  }
  return 0;
}
