// A follower trained for two iterations on small_world() through `avln train follower` (hidden 16,
// embedding 8, every word and object kept), once per test process: the checkpoint that the CLI tests of
// `avln run` and `avln train active` start from; and the command line that trains it.
// Usage: const auto& checkpoint = avln::test::small_follower_checkpoint();
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

namespace avln::test {

// `avln train follower` for two iterations on world `w` into `out` (validation on val_unseen).
inline std::vector<std::string> small_follower_args(const std::filesystem::path& out, const std::string& seed,
                                                    const std::filesystem::path& w = small_world()) {
  return {"train",
          "follower",
          "--data",
          w.string(),
          "--train",
          (w / "R2R" / "R2R_train.json").string(),
          "--val",
          (w / "R2R" / "R2R_val_unseen.json").string(),
          "--out",
          out.string(),
          "--iters",
          "2",
          "--val-every",
          "2",
          "--batch",
          "4",
          "--hidden",
          "16",
          "--embedding",
          "8",
          "--min-count",
          "1",
          "--object-min-count",
          "1",
          "--seed",
          seed,
          "--feedback",
          "teacher"};
}

// `args` with the value after `option` replaced (a failure when the option is absent).
inline std::vector<std::string> with_option(std::vector<std::string> args, const std::string& option,
                                            const std::string& value) {
  const auto it = std::find(args.begin(), args.end(), option);
  EXPECT_NE(it, args.end()) << option;
  if (it != args.end() && it + 1 != args.end()) *(it + 1) = value;
  return args;
}

inline const std::filesystem::path& small_follower_checkpoint() {
  static const std::filesystem::path checkpoint = [] {
    const auto w = small_world();
    const auto out = temp_dir("small_follower") / "run";
    const auto r = run_cli(small_follower_args(out, "1", w));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out / "checkpoint.pt";
  }();
  return checkpoint;
}

}  // namespace avln::test
