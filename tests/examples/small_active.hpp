// The command line that trains a small active agent on small_world() through `avln train active` from
// the small follower (knowledge 8, every object word kept, 2 iterations of batch 4 per stage, at most 8
// steps), for the CLI tests of the active agent's commands; with_option() changes any value.
// Usage: auto args = avln::test::small_active_args(dir / "run", "1,2");  run_cli(args);
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "small_follower.hpp"
#include "small_world.hpp"

namespace avln::test {

// `avln train active` over the curriculum `curriculum` (e.g. "1,2") into `out`, validated on val_unseen
// after every stage's iterations, from the follower checkpoint `from`.
inline std::vector<std::string> small_active_args(
    const std::filesystem::path& out, const std::string& curriculum,
    const std::filesystem::path& from = small_follower_checkpoint()) {
  const auto w = small_world();
  return {"train",
          "active",
          "--follower",
          from.string(),
          "--data",
          w.string(),
          "--train",
          (w / "R2R" / "R2R_train.json").string(),
          "--val",
          (w / "R2R" / "R2R_val_unseen.json").string(),
          "--out",
          out.string(),
          "--curriculum",
          curriculum,
          "--iters",
          "2",
          "--val-every",
          "2",
          "--batch",
          "4",
          "--knowledge",
          "8",
          "--object-min-count",
          "1",
          "--max-steps",
          "8"};
}

}  // namespace avln::test
