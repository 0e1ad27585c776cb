// Several results files scored as one, as `avln eval` takes the shards of `avln run --shard`: the files'
// entries merged into one list in the episodes' order (entries whose id no episode has follow, in
// argument order), so that the shards of a run, given in any order, score exactly as the unsharded
// run's file. One file is read as it is (file order). An instr_id in two files is an error naming both;
// a file keeps its own rule for ids repeated inside it (the first counts, evaluation::Evaluator).
// Usage: auto merged = avln::cli::merge_results(files, avln::cli::read_results_files(files), episodes);
//        evaluator.evaluate(merged.results, merged.source);
#pragma once

#include <algorithm>
#include <avln/evaluation/error.hpp>
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <cstddef>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

namespace avln::cli {

struct MergedResults {
  std::vector<graph::EpisodeResult> results;
  std::vector<std::size_t> file_of;  // per entry of `results`, its file's index in the arguments
  std::string source;                // the name in messages: the file, or "a.json + b.json + ..."
};

// Reads each file (each with its own parse errors), in argument order.
inline std::vector<std::vector<graph::EpisodeResult>> read_results_files(
    const std::vector<std::string>& files) {
  std::vector<std::vector<graph::EpisodeResult>> read;
  for (const auto& file : files) read.push_back(evaluation::read_results(file));
  return read;
}

// The files' entries as one list (above); throws evaluation::Error(file, "instr_id X", "also in <other
// file> ...") when two files hold the same id.
inline MergedResults merge_results(const std::vector<std::string>& files,
                                   std::vector<std::vector<graph::EpisodeResult>> read,
                                   const std::vector<graph::Episode>& episodes) {
  MergedResults merged;
  for (std::size_t f = 0; f < read.size(); ++f) {
    merged.source += (f ? " + " : "") + files[f];
    merged.file_of.insert(merged.file_of.end(), read[f].size(), f);
    for (auto& r : read[f]) merged.results.push_back(std::move(r));
  }
  if (read.size() < 2) return merged;
  std::unordered_map<std::string, std::size_t> file_of_id;
  for (std::size_t i = 0; i < merged.results.size(); ++i) {
    const auto [it, fresh] = file_of_id.emplace(merged.results[i].instr_id, merged.file_of[i]);
    if (!fresh && it->second != merged.file_of[i])
      throw evaluation::Error(files[merged.file_of[i]], "instr_id " + merged.results[i].instr_id,
                              "also in " + files[it->second] + " (each episode belongs in one results file)");
  }
  std::unordered_map<std::string, std::size_t> position;
  for (std::size_t k = 0; k < episodes.size(); ++k) position.emplace(episodes[k].instr_id, k);
  std::vector<std::size_t> rank(merged.results.size()), order(merged.results.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto it = position.find(merged.results[i].instr_id);
    rank[i] = it == position.end() ? std::numeric_limits<std::size_t>::max() : it->second;
    order[i] = i;
  }
  std::ranges::stable_sort(order, {}, [&rank](std::size_t i) { return rank[i]; });
  MergedResults sorted;
  sorted.source = merged.source;
  for (const std::size_t i : order) {
    sorted.results.push_back(std::move(merged.results[i]));
    sorted.file_of.push_back(merged.file_of[i]);
  }
  return sorted;
}

}  // namespace avln::cli
