// `pushview compare A B --out DIR`: two bench output directories side by
// side in one self-contained compare.html: the contract metrics with
// deltas (B − A) and their paired bootstrap intervals, the same per
// visible-fraction bin, fruit and lighting, the completion estimators, the
// config keys that differ, and the scenes that changed most.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "metrics/gate.hpp"
#include "metrics/scores.hpp"

namespace pushview {

struct BenchOutput {
  std::string dir;
  nlohmann::json meta;  // metrics.json without per_scene
  SummaryValues summary;
  std::vector<SceneScore> scenes;
};

// Reads DIR/metrics.json. Throws InputError naming the file.
BenchOutput read_bench_output(const std::string& dir);

// "key.sub = value" lines of the config keys whose values differ.
std::vector<std::string> config_differences(const nlohmann::json& a, const nlohmann::json& b);

// The page; `plots` true renders the VTK bar charts (calling thread only).
std::string compare_html(const BenchOutput& a, const BenchOutput& b, bool plots = true);

// The paired differences B − A with their bootstrap intervals
// (metrics/bootstrap.hpp), one line per metric, for the console.
std::string compare_text(const BenchOutput& a, const BenchOutput& b);

// Writes out_dir/compare.html atomically and returns its path.
std::string write_compare(const BenchOutput& a, const BenchOutput& b, const std::string& out_dir, bool plots = true);
std::string write_compare(const std::string& a_dir, const std::string& b_dir, const std::string& out_dir,
                          bool plots = true);

}  // namespace pushview
