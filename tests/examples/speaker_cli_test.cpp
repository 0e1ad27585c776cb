// `avln train speaker`, `avln speaker bleu`, `avln speak` and `avln train follower --augment
// [--augment-speaker]` on the small synthetic world: a run, its BLEU, spoken routes that load and train,
// on-the-fly back-translation with its resume, and the refusals (checkpoints of the other kind, speakers
// of another vocabulary, unknown viewpoints, routes that are not shortest paths, existing outputs).
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/r2r_json.hpp>
#include <avln/graph/io.hpp>
#include <filesystem>

#include "cli_runner.hpp"
#include "small_follower.hpp"
#include "small_speaker.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

#ifdef AVLN_TEST_POLICY_COMMANDS
namespace avln::test {
namespace {

std::vector<std::string> speak_args(const std::filesystem::path& routes, const std::filesystem::path& out) {
  return {"speak",
          "--checkpoint",
          (small_speaker_run() / "best.pt").string(),
          "--data",
          small_world().string(),
          "--routes",
          routes.string(),
          "--out",
          out.string(),
          "--quiet"};
}

TEST(SpeakerCli, TrainsAndScoresBleu) {
  const auto& run = small_speaker_run();
  for (const char* file : {"run.json", "log.jsonl", "checkpoint.pt", "best.pt", "best.json"})
    EXPECT_TRUE(std::filesystem::exists(run / file)) << file;
  EXPECT_NE(graph::read_text_file(run / "best.json").find("\"metric\": \"bleu\""), std::string::npos);
  EXPECT_NE(graph::read_text_file(run / "log.jsonl").find("\"R2R_val_seen\": {\"bleu\": "),
            std::string::npos);
  const auto w = small_world();
  const auto b = run_cli({"speaker", "bleu", "--checkpoint", (run / "best.pt").string(), "--data", w.string(),
                          "--episodes", (w / "R2R" / "R2R_val_seen.json").string(), "--json"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(b.out.rfind("{\"bleu\": ", 0), 0u) << b.out;
  EXPECT_NE(b.out.find("\"brevity_penalty\""), std::string::npos) << b.out;
}

TEST(SpeakerCli, SpeaksRoutesThatLoadAndTrainAFollower) {
  const auto w = small_world();
  const auto out = temp_dir("speaker_cli_speak");
  const auto routes = w / "R2R" / "R2R_val_unseen.json";  // shortest paths of the held-out house
  const auto r = run_cli(speak_args(routes, out / "spoken.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto spoken = graph::Dataset::load(out / "spoken.json");
  const auto original = graph::Dataset::load(routes);
  ASSERT_EQ(spoken.paths().size(), original.paths().size());
  for (std::size_t i = 0; i < spoken.paths().size(); ++i) {
    EXPECT_EQ(spoken.paths()[i].path, original.paths()[i].path);
    EXPECT_EQ(spoken.paths()[i].instructions.size(), 1u);
  }
  // Same arguments, same bytes; sampling gives --count instructions per route, per seed.
  ASSERT_EQ(run_cli(speak_args(routes, out / "again.json")).exit_code, 0);
  EXPECT_EQ(graph::read_text_file(out / "spoken.json"), graph::read_text_file(out / "again.json"));
  auto sample = speak_args(routes, out / "sampled.json");
  sample.insert(sample.end(), {"--sample", "--count", "2", "--seed", "3", "--max-length", "6"});
  ASSERT_EQ(run_cli(sample).exit_code, 0);
  const auto sampled = graph::Dataset::load(out / "sampled.json");
  for (const auto& p : sampled.paths()) EXPECT_EQ(p.instructions.size(), 2u);
  // The spoken routes augment a follower's training (alternate batches).
  auto train = with_option(small_follower_args(out / "augmented", "1"), "--iters", "3");
  train.insert(train.end(), {"--augment", (out / "spoken.json").string()});
  const auto t = run_cli(train);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("(+ " + std::to_string(original.paths().size()) + " augmented)"), std::string::npos)
      << t.out;
  EXPECT_NE(graph::read_text_file(out / "augmented" / "run.json").find("\"augment\""), std::string::npos);
  // Instructions in words the follower does not know (a speaker of another vocabulary) are refused.
  auto foreign = spoken.paths();
  for (auto& p : foreign) p.instructions = {"zorp blick quux the door"};
  graph::write_text_file_atomic(out / "foreign.json", graph::r2r_json(foreign));
  auto mismatch = small_follower_args(out / "foreign", "1");
  mismatch.insert(mismatch.end(), {"--augment", (out / "foreign.json").string()});
  const auto m = run_cli(mismatch);
  EXPECT_EQ(m.exit_code, 1);
  EXPECT_NE(m.err.find("foreign.json: --augment: "), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("not in the follower's vocabulary (e.g. 'zorp')"), std::string::npos) << m.err;
  EXPECT_FALSE(std::filesystem::exists(out / "foreign" / "checkpoint.pt"));
  // Resuming without the augmentation is refused.
  auto resume = with_option(small_follower_args(out / "augmented", "1"), "--iters", "4");
  resume.push_back("--resume");
  EXPECT_EQ(run_cli(resume).exit_code, 1);
}

TEST(SpeakerCli, TrainsAFollowerWithOnTheFlyBackTranslation) {
  const auto w = small_world();
  const auto out = temp_dir("speaker_cli_on_the_fly");
  const auto speaker = (small_speaker_run() / "best.pt").string();
  const auto routes = (w / "R2R" / "R2R_val_seen.json").string();  // its instructions are ignored
  const auto train = [&](const std::string& run, const std::string& iters, std::vector<std::string> extra) {
    auto args = with_option(small_follower_args(out / run, "1"), "--iters", iters);
    args.insert(args.end(), extra.begin(), extra.end());
    return run_cli(args);
  };
  const auto t = train("run", "3", {"--augment", routes, "--augment-speaker", speaker});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("instructions written on the fly by " + speaker), std::string::npos) << t.out;
  EXPECT_NE(graph::read_text_file(out / "run" / "run.json").find("\"augment_speaker\": \"" + speaker + "\""),
            std::string::npos);
  const auto resumed = train("run", "4", {"--augment", routes, "--augment-speaker", speaker, "--resume"});
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  // Resuming offline, or with another speaker file, is refused.
  const auto fewer = out / "fewer_words";  // a speaker of another vocabulary
  ASSERT_EQ(run_cli(with_option(small_speaker_args(fewer, "1", "1"), "--min-count", "3")).exit_code, 0);
  const auto other = (fewer / "best.pt").string();
  EXPECT_EQ(train("run", "5", {"--augment", routes, "--resume"}).exit_code, 1);
  EXPECT_EQ(train("run", "5", {"--augment", routes, "--augment-speaker", other, "--resume"}).exit_code, 1);
  // One-line errors naming the file and the item; nothing written.
  const auto refused = [&](std::vector<std::string> extra, const std::string& message) {
    const auto r = train("refused", "2", extra);
    EXPECT_EQ(r.exit_code, 1) << message;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out / "refused")) << message;
  };
  refused({"--augment-speaker", speaker}, "--augment-speaker: needs --augment");
  refused({"--augment", routes, "--augment-speaker", small_follower_checkpoint().string()},
          small_follower_checkpoint().string() + ": avln/kind: ");
  refused({"--augment", routes, "--augment-speaker", other},
          other + ": vocabulary: the speaker's vocabulary");
}

TEST(SpeakerCli, RefusesBadRoutesAndCheckpointsOfTheOtherKind) {
  const auto w = small_world();
  const auto out = temp_dir("speaker_cli_bad");
  const auto original = graph::Dataset::load(w / "R2R" / "R2R_val_unseen.json");
  auto records = original.paths();
  // A detour: start -> second -> start -> ... is a walk on the graph but no shortest path.
  auto& p = records.front().path;
  p.insert(p.begin() + 1, {p[1], p[0]});
  graph::write_text_file_atomic(out / "detour.json", graph::r2r_json(records));
  const auto d = run_cli(speak_args(out / "detour.json", out / "spoken.json"));
  EXPECT_EQ(d.exit_code, 1);
  EXPECT_NE(
      d.err.find("detour.json: path_id " + std::to_string(records.front().path_id) + ": not a shortest path"),
      std::string::npos)
      << d.err;
  EXPECT_FALSE(std::filesystem::exists(out / "spoken.json"));
  auto any = speak_args(out / "detour.json", out / "spoken.json");
  any.push_back("--allow-any-path");
  EXPECT_EQ(run_cli(any).exit_code, 0);
  // An existing output is kept without --overwrite.
  const auto before = graph::read_text_file(out / "spoken.json");
  const auto again = run_cli(speak_args(w / "R2R" / "R2R_val_unseen.json", out / "spoken.json"));
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("exists (use --overwrite"), std::string::npos) << again.err;
  EXPECT_EQ(graph::read_text_file(out / "spoken.json"), before);
  // An unknown scan, and an unknown viewpoint, name the file and the record.
  records = original.paths();
  records.front().scan = "noSuchScan";
  graph::write_text_file_atomic(out / "scan.json", graph::r2r_json(records));
  const auto sc = run_cli(speak_args(out / "scan.json", out / "s.json"));
  EXPECT_EQ(sc.exit_code, 1);
  EXPECT_NE(sc.err.find("noSuchScan"), std::string::npos) << sc.err;
  EXPECT_FALSE(std::filesystem::exists(out / "s.json"));
  records = original.paths();
  records.front().path.back() = "no-such-viewpoint";
  graph::write_text_file_atomic(out / "unknown.json", graph::r2r_json(records));
  const auto u = run_cli(speak_args(out / "unknown.json", out / "u.json"));
  EXPECT_EQ(u.exit_code, 1);
  EXPECT_NE(u.err.find("unknown.json"), std::string::npos) << u.err;
  EXPECT_NE(u.err.find("no-such-viewpoint"), std::string::npos) << u.err;
  // A follower where a speaker is expected, and the reverse.
  auto follower = speak_args(w / "R2R" / "R2R_val_unseen.json", out / "f.json");
  follower[2] = small_follower_checkpoint().string();
  const auto f = run_cli(follower);
  EXPECT_EQ(f.exit_code, 1);
  EXPECT_NE(f.err.find(small_follower_checkpoint().string()), std::string::npos) << f.err;
  const auto s = run_cli({"run", "--checkpoint", (small_speaker_run() / "best.pt").string(), "--data",
                          w.string(), "--episodes", (w / "R2R" / "R2R_val_unseen.json").string(), "--out",
                          (out / "results.json").string()});
  EXPECT_EQ(s.exit_code, 1);
  EXPECT_NE(s.err.find("best.pt"), std::string::npos) << s.err;
  EXPECT_FALSE(std::filesystem::exists(out / "results.json"));
  // Several instructions need sampling.
  auto count = speak_args(w / "R2R" / "R2R_val_unseen.json", out / "c.json");
  count.insert(count.end(), {"--count", "2"});
  EXPECT_EQ(run_cli(count).exit_code, 1);
}

std::vector<std::string> beam_args(const std::filesystem::path& out, std::vector<std::string> extra) {
  const auto w = small_world();
  std::vector<std::string> args{"run",
                                "--checkpoint",
                                small_follower_checkpoint().string(),
                                "--data",
                                w.string(),
                                "--episodes",
                                (w / "R2R" / "R2R_val_unseen.json").string(),
                                "--out",
                                (out / "results.json").string(),
                                "--beam",
                                "3"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(SpeakerCli, RescoresTheBeamWithAnAlphaSweptOnValidation) {
  const auto w = small_world();
  const auto out = temp_dir("speaker_cli_beam");
  const auto speaker = (small_speaker_run() / "best.pt").string();
  const auto r = run_cli(
      beam_args(out, {"--speaker", speaker, "--alpha-from", (w / "R2R" / "R2R_val_seen.json").string(),
                      "--alpha-out", (out / "alpha.json").string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(sweep of 0..1 by 0.01)"), std::string::npos) << r.out;
  const auto alpha = graph::read_text_file(out / "alpha.json");
  EXPECT_EQ(alpha.rfind("{\"alpha\": ", 0), 0u) << alpha;
  EXPECT_NE(alpha.find("R2R_val_seen.json"), std::string::npos) << alpha;
  EXPECT_TRUE(std::filesystem::exists(out / "results.json"));
  const auto fixed = run_cli(beam_args(out, {"--speaker", speaker, "--alpha", "1", "--overwrite"}));
  ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
  EXPECT_NE(fixed.out.find("alpha 1.00"), std::string::npos) << fixed.out;
}

TEST(SpeakerCli, BadSpeakerOptionsOfTheBeamAreOneLineErrors) {
  const auto out = temp_dir("speaker_cli_beam_bad");
  const auto speaker = (small_speaker_run() / "best.pt").string();
  const auto refused = [&](std::vector<std::string> args, const std::string& message) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 1) << message;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out / "results.json")) << message;
  };
  refused(beam_args(out, {"--speaker", speaker, "--alpha", "1.5"}), "--alpha: 1.500000: must be in [0, 1]");
  refused(beam_args(out, {"--alpha", "0.3"}), "--alpha: needs --speaker");
  auto no_beam = beam_args(out, {"--speaker", speaker});
  no_beam.resize(no_beam.size() - 4);
  no_beam.insert(no_beam.end(), {"--speaker", speaker});
  refused(no_beam, "--speaker: needs --beam");
  refused(beam_args(out, {"--speaker", small_follower_checkpoint().string()}),
          small_follower_checkpoint().string());
}

}  // namespace
}  // namespace avln::test
#endif
