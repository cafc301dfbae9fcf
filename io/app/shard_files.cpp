// shard.json and level-file contents (io/app/shard_files.hpp).
#include "io/app/shard_files.hpp"

#include "fem/errors.hpp"

namespace sloshfem {

ShardRun shard_manifest(const std::string& path, const nlohmann::json& j) {
  const std::string expected = " (expected the output directory of a finished sweep or schedule run)";
  try {
    if (j.at("schema").get<std::string>() != "sloshfem.shard/1")
      throw InputError(path + ": schema: not sloshfem.shard/1");
    ShardRun run;
    run.kind = j.at("kind").get<std::string>();
    run.input_hash = j.at("input_hash").get<std::string>();
    run.shard = {j.at("shard").get<int>(), j.at("shards").get<int>()};
    run.levels = j.at("levels").get<std::size_t>();
    run.context = j.at("context");
    if (run.shard.count < 1 || run.shard.count > kMaxShards || run.shard.index < 1 || run.shard.index > run.shard.count)
      throw InputError(path + ": shard: " + std::to_string(run.shard.index) + "/" + std::to_string(run.shard.count) +
                       " is not K/N with 1 <= K <= N <= " + std::to_string(kMaxShards));
    if (run.levels < 1 || run.levels > kMaxShardLevels)
      throw InputError(path + ": levels: " + std::to_string(run.levels) + " (expected 1 to " +
                       std::to_string(kMaxShardLevels) + ")");
    if (!run.context.is_object()) throw InputError(path + ": context: not an object" + expected);
    return run;
  } catch (const nlohmann::json::exception&) {
    throw InputError(path + ": not a sloshfem.shard/1 manifest (a field is missing or of the wrong type)" + expected);
  }
}

std::optional<nlohmann::json> level_payload(const nlohmann::json& j, const std::string& hash, std::size_t index) {
  if (!j.is_object()) return std::nullopt;
  const auto string_is = [&](const char* key, const std::string& value) {
    return j.contains(key) && j.at(key).is_string() && j.at(key).get<std::string>() == value;
  };
  if (!string_is("schema", "sloshfem.level/1") || !string_is("input_hash", hash) || !j.contains("index") ||
      !j.at("index").is_number_unsigned() || j.at("index").get<std::size_t>() != index || !j.contains("payload"))
    return std::nullopt;
  return j.at("payload");
}

}  // namespace sloshfem
