// `--shard I/N` of `avln run` and `avln baseline`: the I-th of N parts of an episodes file, so that N
// processes share one run. The split rule (docs: README "run --shard"):
// * the unit is the file's path record, with all its instructions, so that every shard is scored under
//   either id rule (mp expects _0.._2 of each path);
// * the N parts are contiguous blocks of records in file order; with P records the first P mod N
//   blocks hold floor(P / N) + 1 records and the others floor(P / N) (numpy's array_split);
// * I counts from 1 (1/N .. N/N), as Playwright's and Jest's --shard and GNU split -n K/N do;
// * N larger than P would leave a shard empty and is refused.
// The N shards' episodes, in order I = 1..N, are then the file's episodes, each once, in file order.
// Usage: const auto shard = avln::cli::parse_shard("2/3");            // {.index = 2, .count = 3}
//        const auto part = avln::cli::shard_episodes(dataset, shard, file);  // part.episodes, part.first
#pragma once

#include <algorithm>
#include <avln/graph/blocks.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/error.hpp>
#include <charconv>
#include <cstddef>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace avln::cli {

struct Shard {
  std::size_t index = 1;  // I, from 1
  std::size_t count = 1;  // N
};

// "I/N" with whole numbers, 1 <= I <= N. Throws avln::Error("", "--shard", ...) naming the value.
inline Shard parse_shard(std::string_view text) {
  auto fail = [text](const std::string& what) {
    return avln::Error("", "--shard", "'" + std::string(text) + "': " + what);
  };
  const auto slash = text.find('/');
  auto whole = [](std::string_view s) -> std::optional<std::size_t> {
    std::size_t value = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
    return value;
  };
  const auto index = slash == std::string_view::npos ? std::nullopt : whole(text.substr(0, slash));
  const auto count = slash == std::string_view::npos ? std::nullopt : whole(text.substr(slash + 1));
  if (!index || !count) throw fail("expected I/N, shard I of N counted from 1 (e.g. 1/4 .. 4/4)");
  if (*count == 0) throw fail("N must be at least 1");
  if (*index == 0 || *index > *count)
    throw fail("I must be in 1.." + std::to_string(*count) + " (shards count from 1)");
  return {*index, *count};
}

// [first, last) of the shard's block among n items (the larger blocks first).
inline std::pair<std::size_t, std::size_t> shard_range(const Shard& s, std::size_t n) {
  return graph::block_of(s.index - 1, s.count, n);
}

struct ShardEpisodes {
  std::vector<graph::Episode> episodes;  // the shard's, in file order
  std::size_t first = 0;                 // index of its first episode in dataset.episodes()
};

// The episodes of the shard's path records; every episode without a shard. Throws avln::Error(file,
// "--shard I/N", ...) when N exceeds the number of records.
inline ShardEpisodes shard_episodes(const graph::Dataset& dataset, const std::optional<Shard>& shard,
                                    const std::string& file) {
  const auto& all = dataset.episodes();
  if (!shard) return {all, 0};
  const auto& paths = dataset.paths();
  if (shard->count > paths.size())
    throw avln::Error(file, "--shard " + std::to_string(shard->index) + "/" + std::to_string(shard->count),
                      std::to_string(shard->count) + " shards of " + std::to_string(paths.size()) +
                          " paths: a shard would be empty");
  const auto [first_path, last_path] = shard_range(*shard, paths.size());
  // A record expands into max(1, instructions) consecutive episodes (graph::Dataset).
  auto episodes_of = [&paths](std::size_t k) {
    return std::max<std::size_t>(1, paths[k].instructions.size());
  };
  std::size_t first = 0;
  for (std::size_t k = 0; k < first_path; ++k) first += episodes_of(k);
  std::size_t last = first;
  for (std::size_t k = first_path; k < last_path; ++k) last += episodes_of(k);
  return {{all.begin() + static_cast<std::ptrdiff_t>(first), all.begin() + static_cast<std::ptrdiff_t>(last)},
          first};
}

// The line a sharded command prints: "shard 2/3: paths 5-8 of 12, episodes 13-24 of 36".
inline std::string shard_line(const Shard& s, const graph::Dataset& dataset, const ShardEpisodes& part) {
  const auto [first_path, last_path] = shard_range(s, dataset.paths().size());
  char line[200];
  std::snprintf(line, sizeof line, "shard %zu/%zu: paths %zu-%zu of %zu, episodes %zu-%zu of %zu", s.index,
                s.count, first_path + 1, last_path, dataset.paths().size(), part.first + 1,
                part.first + part.episodes.size(), dataset.episodes().size());
  return line;
}

}  // namespace avln::cli
