// The files a bench writes (docs/format.md, "Benchmark output"): metrics.json
// (the contract's `summary`, per-scene entries, per-stage means, the
// estimators side by side, the time split, config, versions, machine),
// metrics.csv (one row per scene) and the summary file that `pushview gate`
// reads (`pushview-summary/1`). Built as JSON values, written once.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "metrics/scores.hpp"

namespace pushview {

// Seconds per bench part, in the fixed order of time_split() (bench.hpp).
using TimeSplit = std::vector<std::pair<std::string, double>>;

// Which slice of a dataset a sharded bench ran (bench --shard I/N): scene k
// of the sorted ids belongs to shard (k mod N) + 1.
struct ShardInfo {
  int index = 1, count = 1;        // I and N, 1 <= I <= N
  int dataset_scenes = 0;          // scenes in the whole dataset
  std::string dataset_fingerprint; // FNV-1a of the sorted ids, to refuse shards of different datasets
};

// What metrics.json records beside the scores.
struct BenchMeta {
  std::string scenes_dir;
  int jobs = 0;
  std::string target = "auto";      // how the target was chosen: auto | oracle
  nlohmann::json config;            // run_config_json of the run
  std::optional<ShardInfo> shard;   // set for one shard of a sharded bench
};

// metrics.json without `per_scene` (the report's header), and whole
// (written as it is made).
nlohmann::ordered_json bench_metrics_head(const std::vector<SceneScore>& scenes, const Summary& summary,
                                          const TimeSplit& times, const BenchMeta& meta);
void write_bench_metrics_json(std::ostream& out, const std::vector<SceneScore>& scenes, const Summary& summary,
                              const TimeSplit& times, const BenchMeta& meta);
std::string bench_metrics_csv(const std::vector<SceneScore>& scenes);

// The summary file of `bench --summary-out` (e.g. reports/baseline.json).
std::string bench_summary_file(const Summary& summary, const std::string& scenes_dir, const std::string& completion,
                               const std::string& target = "auto");

// " completion_iou 0.574 hidden_iou 0.476 ..." (3 decimals, n/a when absent)
// for the one-line report on stdout.
std::string summary_line(const Summary& summary);

// ShardInfo as written in a shard's metrics.json under "shard", and back
// (throws InputError(origin, ...) when malformed).
nlohmann::ordered_json shard_json(const ShardInfo& s);
ShardInfo shard_from_json(const nlohmann::json& j, const std::string& origin);

}  // namespace pushview
