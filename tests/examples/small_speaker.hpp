// The command line that trains a small speaker on small_world() through `avln train speaker` (hidden 16,
// embedding 8, every word and object kept), for the CLI tests of the speaker's commands.
// Usage: auto args = avln::test::small_speaker_args(dir / "run", "4", "2");  run_cli(args);
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "small_world.hpp"

namespace avln::test {

// `avln train speaker` for `iters` iterations on world `w` into `out`, validated (BLEU) on val_seen
// every `val_every`.
inline std::vector<std::string> small_speaker_args(const std::filesystem::path& out, const std::string& iters,
                                                   const std::string& val_every,
                                                   const std::filesystem::path& w = small_world()) {
  return {"train",
          "speaker",
          "--data",
          w.string(),
          "--train",
          (w / "R2R" / "R2R_train.json").string(),
          "--val",
          (w / "R2R" / "R2R_val_seen.json").string(),
          "--out",
          out.string(),
          "--iters",
          iters,
          "--val-every",
          val_every,
          "--batch",
          "4",
          "--hidden",
          "16",
          "--embedding",
          "8",
          "--min-count",
          "1",
          "--object-min-count",
          "1"};
}

}  // namespace avln::test
