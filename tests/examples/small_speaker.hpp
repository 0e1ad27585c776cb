// The command line that trains a small speaker on small_world() through `avln train speaker` (hidden 16,
// embedding 8, every word and object kept), for the CLI tests of the speaker's commands; and such a
// speaker trained once per test process (4 iterations).
// Usage: auto args = avln::test::small_speaker_args(dir / "run", "4", "2");  run_cli(args);
//        const auto speaker = avln::test::small_speaker_run() / "best.pt";
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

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

// The run folder of a speaker trained by small_speaker_args(.., "4", "2"), once per test process.
inline const std::filesystem::path& small_speaker_run() {
  static const std::filesystem::path run = [] {
    const auto out = temp_dir("small_speaker") / "run";
    const auto r = run_cli(small_speaker_args(out, "4", "2"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("R2R_val_seen BLEU"), std::string::npos) << r.out;
    return out;
  }();
  return run;
}

}  // namespace avln::test
