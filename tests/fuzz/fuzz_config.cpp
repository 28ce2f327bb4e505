// Fuzzes io::parse_config (JSON syntax, strict typing, the cross-field rules). Any
// outcome but a config or an InputError is a finding: a crash, a sanitizer report, an
// exception of another type (uncaught, so libFuzzer reports it). A config that was
// accepted must survive config_to_json and parse_config again unchanged.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "gcm/core/error.hpp"
#include "gcm/io/config_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  gcm::SimulationConfig config;
  try {
    config = gcm::io::parse_config(text, "/fuzz", "fuzz.json");
  } catch (const gcm::InputError&) {
    return 0;
  }
  // Accepted: the resolved config must read back to the same config.
  const std::string resolved = gcm::io::config_to_json(config);
  const gcm::SimulationConfig again = gcm::io::parse_config(resolved, "/fuzz", "resolved.json");
  if (gcm::io::config_to_json(again) != resolved) __builtin_trap();
  return 0;
}
