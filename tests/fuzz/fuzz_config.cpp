// Fuzz target: a run config as --config reads it (JSON text, then every
// key's checks). Bad input must be an InputError, nothing else: no crash,
// no other exception, no hang.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/input_error.h"
#include "common/json_input.h"
#include "simulator/experiment/run_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json json = rendezvous::ParseJsonChecked(text, "fuzz.json");
    if (!json.is_discarded()) rendezvous::ParseRunConfig(json, "fuzz.json");
  } catch (const rendezvous::InputError&) {
  }
  return 0;
}
