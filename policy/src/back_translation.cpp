// On-the-fly back-translation: the speaker's instructions for an augmented batch under its mask.
#include <avln/planners/route_observation.hpp>
#include <avln/policy/back_translation.hpp>
#include <avln/policy/error.hpp>

namespace avln::policy {

std::vector<graph::Episode> back_translate(const BackTranslation& translation, const graph::ScanSet& scans,
                                           std::span<const graph::Episode> episodes,
                                           std::span<const float> mask) {
  auto& speaker = *translation.speaker;
  std::vector<planners::RouteObservation> routes;
  for (const auto& e : episodes) {
    if (!e.has_goal()) throw Error("", "instr_id " + e.instr_id, "back-translation needs a goal");
    const auto& scan = scans.scan(e.scan);
    const auto start = scan.find(e.start()), goal = scan.find(e.goal());
    if (!start || !goal) throw Error("", "instr_id " + e.instr_id, "unknown viewpoint in scan " + e.scan);
    const auto path = scans.paths(e.scan).path(*start, *goal);
    routes.push_back(planners::observe_route(scans, *translation.observations, e, path));
  }
  const bool was_training = speaker.training();
  speaker.set_training(false);
  struct RestoreMode {
    Speaker& speaker;
    bool training;
    ~RestoreMode() { speaker.set_training(training); }
  } restore{speaker, was_training};
  const auto words = speaker.generate(
      routes,
      {.max_length = translation.max_words, .min_length = 1, .visual_mask = {mask.begin(), mask.end()}});
  std::vector<graph::Episode> out(episodes.begin(), episodes.end());
  for (std::size_t i = 0; i < out.size(); ++i) out[i].instruction = speaker.decode(words[i]);
  return out;
}

void check_back_translation(const Speaker& speaker, const FollowerConfig& follower,
                            const std::string& source) {
  const auto& mine = speaker.config();
  if (mine.vocabulary != follower.vocabulary)
    throw Error(source, "vocabulary",
                "the speaker's vocabulary (" + std::to_string(mine.vocabulary.size()) +
                    " tokens) differs from the follower's (" + std::to_string(follower.vocabulary.size()) +
                    " tokens): its word ids would not be the follower's");
  const auto& a = mine.observations;
  const auto& b = follower.observations;
  if (a.kind != b.kind || a.hash_dims != b.hash_dims || a.vocabulary != b.vocabulary)
    throw Error(source, "observations",
                "the speaker's object-word columns (" + std::to_string(a.visual_size()) +
                    ") are not the follower's (" + std::to_string(b.visual_size()) +
                    "): they cannot share a mask");
}

}  // namespace avln::policy
