// libFuzzer target: any bytes given to the scene loader must load or fail
// with messages in the documented form (`fuzz.json:` on every line), never
// crash, hang, or trip AddressSanitizer or UBSan.
//
// Mesh paths resolve against tests/scene/data, so that inputs can reach the
// OBJ reader through the files there.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "oba/scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const oba::Result<oba::World> world = oba::load_scene_text(text, OBA_FUZZ_DATA_DIR, "fuzz.json");
  if (world.ok()) return 0;
  // Every line of the message names the file: nothing escapes the format.
  const std::string& message = world.error();
  if (message.empty()) __builtin_trap();
  for (std::size_t start = 0; start < message.size();) {
    if (message.compare(start, 10, "fuzz.json:") != 0) __builtin_trap();
    const std::size_t end = message.find('\n', start);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return 0;
}
