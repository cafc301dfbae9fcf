// libFuzzer target: the shard.json checks of `merge` and resumed sweeps (io/app/shard_files.hpp)
// on arbitrary bytes parsed as JSON. Any outcome but a ShardRun within the limits or an InputError
// with a one-line message is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "fem/errors.hpp"
#include "io/app/shard_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) return 0;
  try {
    const sloshfem::ShardRun run = sloshfem::shard_manifest("shard.json", j);
    if (run.shard.index < 1 || run.shard.index > run.shard.count || run.shard.count > sloshfem::kMaxShards ||
        run.levels < 1 || run.levels > sloshfem::kMaxShardLevels || !run.context.is_object())
      std::abort();
  } catch (const sloshfem::InputError& e) {
    const std::string message = e.what();
    if (message.empty() || message.find('\n') != std::string::npos) std::abort();
  }
  return 0;
}
