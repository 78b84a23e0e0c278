// Implements merge_shards (bench_merge.hpp): read every shard's
// metrics.json, check that together they are the dataset once, sort the
// scores by id and write the three files with write_bench_files.
#include "bench/bench_merge.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/bench_files.hpp"
#include "bench/bench_scenes.hpp"
#include "bench/orphaned_temp_files.hpp"
#include "core/input_error.hpp"

namespace pushview {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Shard {
  std::string dir, file;
  ShardInfo info;
  json head;  // metrics.json without per_scene
  std::vector<SceneScore> scenes;
};

// The header fields the merge copies into its own metrics.json and report
// (docs/format.md, "metrics.json"): each absent or of its documented type,
// so a hand-edited shard is named rather than a json::type_error later.
void check_head_types(const json& j, const std::string& file) {
  const std::pair<const char*, json::value_t> fields[] = {{"config", json::value_t::object},
                                                          {"time_split_s", json::value_t::object},
                                                          {"scenes_dir", json::value_t::string},
                                                          {"target", json::value_t::string}};
  for (const auto& [key, type] : fields)
    if (j.contains(key) && j[key].type() != type)
      throw InputError(file, std::string("\"") + key + "\" is not " + (type == json::value_t::object ? "an object" : "a string"));
  if (j.contains("jobs") && !j["jobs"].is_number_integer())
    throw InputError(file, "\"jobs\" is not an integer");
  if (j.contains("config") && j["config"].contains("completion") && !j["config"]["completion"].is_string())
    throw InputError(file, "\"config.completion\" is not a string");
}

Shard read_shard(const std::string& dir) {
  Shard s;
  s.dir = dir;
  s.file = (fs::path(dir) / "metrics.json").string();
  std::ifstream in(s.file, std::ios::binary);
  if (!in) throw InputError(s.file, "cannot be read (is " + dir + " the output directory of `bench --shard I/N`?)");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(s.file, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("per_scene") || !j["per_scene"].is_array())
    throw InputError(s.file, "not a bench's metrics.json (no \"per_scene\" list)");
  if (!j.contains("shard"))
    throw InputError(s.file, "not a shard's metrics.json (no \"shard\"; run `pushview bench --shard I/N`)");
  s.info = shard_from_json(j["shard"], s.file);
  check_head_types(j, s.file);
  for (const auto& e : j["per_scene"]) {
    if (!e.is_object() || !e.contains("id") || !e["id"].is_string())
      throw InputError(s.file, "a \"per_scene\" entry has no string \"id\"");
    s.scenes.push_back(scene_from_json(e));
  }
  j.erase("per_scene");
  s.head = std::move(j);
  return s;
}

std::string shard_name(const ShardInfo& i) { return std::to_string(i.index) + "/" + std::to_string(i.count); }

// Every shard of one dataset and one config, each once, each complete.
void check_cover(const std::vector<Shard>& shards) {
  const Shard& first = shards.front();
  std::map<int, const Shard*> by_index;
  for (const auto& s : shards) {
    if (s.info.count != first.info.count || s.info.dataset_scenes != first.info.dataset_scenes ||
        s.info.dataset_fingerprint != first.info.dataset_fingerprint)
      throw InputError(s.file, "shard " + shard_name(s.info) + " is of another sharding or dataset than " +
                                   first.file + " (shard " + shard_name(first.info) + ")");
    if (s.head.value("config", json()) != first.head.value("config", json()))
      throw InputError(s.file, "ran with another config than " + first.file);
    if (auto it = by_index.find(s.info.index); it != by_index.end())
      throw InputError(s.file, "shard " + shard_name(s.info) + " given twice (also " + it->second->file + ")");
    by_index[s.info.index] = &s;
    const int expected = shard_size(s.info.dataset_scenes, s.info.index, s.info.count);
    if (int(s.scenes.size()) != expected)
      throw InputError(s.file, "shard " + shard_name(s.info) + " lists " + std::to_string(s.scenes.size()) +
                                   " scenes, expected " + std::to_string(expected) + " (an incomplete shard?)");
  }
  for (int i = 1; i <= first.info.count; ++i)
    if (!by_index.count(i))
      throw InputError(first.file, "shard " + std::to_string(i) + "/" + std::to_string(first.info.count) +
                                       " is missing (give every shard directory)");
  std::map<std::string, const Shard*> owner;
  for (const auto& s : shards)
    for (const auto& sc : s.scenes) {
      auto [it, fresh] = owner.emplace(sc.id, &s);
      if (!fresh)
        throw InputError(s.file, "scene `" + sc.id + "` is also in " + it->second->file + " (duplicated scene)");
    }
}

// The time split summed part by part over the shards, in the first's order.
TimeSplit summed_time_split(const std::vector<Shard>& shards) {
  TimeSplit out;
  for (const auto& s : shards) {
    const json t = s.head.value("time_split_s", json::object());
    for (auto it = t.begin(); it != t.end(); ++it) {
      if (!it->is_number()) continue;
      auto pos = std::find_if(out.begin(), out.end(), [&](const auto& kv) { return kv.first == it.key(); });
      if (pos == out.end()) out.emplace_back(it.key(), it->get<double>());
      else pos->second += it->get<double>();
    }
  }
  return out;
}

}  // namespace

BenchRun merge_shards(const MergeOptions& opt) {
  if (opt.shard_dirs.empty()) throw InputError("merge", "no shard directory given");
  std::vector<Shard> shards;
  for (const auto& d : opt.shard_dirs) shards.push_back(read_shard(d));
  check_cover(shards);

  std::vector<std::pair<SceneScore, std::string>> all;  // score, its shard's directory
  for (auto& s : shards)
    for (auto& sc : s.scenes) all.emplace_back(std::move(sc), s.dir);
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first.id < b.first.id; });

  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  if (ec) throw InputError(opt.out_dir, "cannot create the output directory: " + ec.message());
  remove_orphaned_temp_files(opt.out_dir);

  BenchRun run;
  BenchFiles files;
  for (auto& [score, dir] : all) {
    files.image_dirs.push_back(dir);
    run.scenes.push_back(std::move(score));
  }
  run.summary = summarize(run.scenes);
  const Shard& first = shards.front();
  files.out_dir = opt.out_dir;
  files.scenes = &run.scenes;
  files.summary = run.summary;
  files.meta.scenes_dir = first.head.value("scenes_dir", "");
  files.meta.jobs = first.head.value("jobs", 0);
  files.meta.target = first.head.value("target", "auto");
  files.meta.config = first.head.value("config", json::object());
  run.scenes_dir = files.meta.scenes_dir;
  run.completion = files.meta.config.value("completion", "");
  files.dataset_scenes = first.info.dataset_scenes;
  files.report_sample = opt.report_sample;
  files.report_failure_cards = opt.report_failure_cards;
  files.report = opt.report;
  const TimeSplit times = summed_time_split(shards);
  for (const auto& [k, v] : times)
    if (k == "wall_total") run.times.wall_total = v;
  run.report_path = write_bench_files(files, [&](const OutputTimes&) { return times; });
  return run;
}

}  // namespace pushview
