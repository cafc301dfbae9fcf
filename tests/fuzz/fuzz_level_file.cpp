// libFuzzer target: the level-file check of `merge` and resumed sweeps (io/app/shard_files.hpp)
// on arbitrary bytes parsed as JSON. It must return a payload only for level 0 of the run hashed
// "0123456789abcdef", and never throw.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "io/app/shard_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) return 0;
  const auto payload = sloshfem::level_payload(j, "0123456789abcdef", 0);
  if (payload && (j.at("index").get<std::size_t>() != 0 || j.at("input_hash") != "0123456789abcdef")) std::abort();
  return 0;
}
