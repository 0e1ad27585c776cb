// SpeakerTrainer: batches of (route observations, instruction), the cross-entropy, resumable
// checkpoints; the speaker's validation (greedy instructions and their BLEU).
#include <avln/detail/json.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/speaker_trainer.hpp>
#include <map>

#include "adam_state.hpp"
#include "checkpoint.hpp"
#include "data_parallel.hpp"
#include "speaker_internal.hpp"
#include "training_mode_scope.hpp"
#include "training_progress.hpp"

namespace avln::policy {
namespace {

// Routes and encoded instructions of a batch of episodes; throws policy::Error naming the episode.
struct SpeakerBatch {
  std::vector<planners::RouteObservation> routes;
  std::vector<std::vector<std::int64_t>> tokens;
};

SpeakerBatch speaker_batch(const Speaker& speaker, const graph::ScanSet& scans,
                           const planners::ObservationSource& observations,
                           std::span<const graph::Episode> episodes) {
  SpeakerBatch out;
  for (const auto& e : episodes) {
    out.routes.push_back(planners::observe_route(scans, observations, e));
    out.tokens.push_back(speaker.encode(e.instruction));
    if (out.tokens.back().size() < 3)
      throw Error("", "instr_id " + e.instr_id, "the instruction encodes to fewer than 3 tokens");
  }
  return out;
}

// Mean cross-entropy over the non-padding target tokens.
torch::Tensor batch_loss(Speaker& speaker, const SpeakerBatch& batch) {
  auto& net = detail::speaker_net(speaker);
  const auto& config = speaker.config();
  const auto ids = detail::token_batch(batch.tokens, static_cast<std::int64_t>(config.vocabulary.size()),
                                       speaker.vocabulary().bos());
  const auto logits = net->teacher_logits(detail::route_batch(batch.routes, config.feature_size), ids);
  const auto targets = ids.narrow(1, 1, ids.size(1) - 1);
  return torch::nn::functional::cross_entropy(
      logits.reshape({-1, logits.size(2)}), targets.reshape({-1}),
      torch::nn::functional::CrossEntropyFuncOptions().ignore_index(graph::Vocabulary::kPad));
}

void check_episodes(const std::vector<graph::Episode>& train) {
  if (train.empty()) throw Error("", "training set", "has no episodes");
  for (const auto& e : train) {
    if (!e.has_goal()) throw Error("training set", "instr_id " + e.instr_id, "the speaker needs a route");
    if (e.instruction.empty())
      throw Error("training set", "instr_id " + e.instr_id, "the speaker needs an instruction");
  }
}

}  // namespace

std::string SpeakerTrainOptions::to_json() const {
  avln::detail::JsonWriter w;
  w.raw("{").key("batch").num(batch).raw(",").key("seed").num(seed).raw(",");
  w.key("learning_rate").num(learning_rate).raw(",").key("gradient_clip").num(gradient_clip).raw("}");
  return w.take();
}

SpeakerTrainOptions SpeakerTrainOptions::from_json(const std::string& json, const std::string& source) {
  simdjson::dom::parser parser;
  const auto obj =
      avln::detail::object<Error>(avln::detail::parse_json<Error>(parser, json, source), source, "options");
  auto field = [&](const char* key) { return avln::detail::field<Error>(obj, key, source, "options"); };
  auto item = [](const char* key) { return std::string("options ") + key; };
  SpeakerTrainOptions o;
  o.batch = static_cast<int>(avln::detail::integer<Error>(field("batch"), source, item("batch")));
  if (field("seed").get(o.seed)) throw Error(source, item("seed"), "expected an unsigned 64-bit integer");
  o.learning_rate = avln::detail::number<Error>(field("learning_rate"), source, item("learning_rate"));
  o.gradient_clip = avln::detail::number<Error>(field("gradient_clip"), source, item("gradient_clip"));
  return o;
}

void check_same_speaker(const std::string& file, const SpeakerConfig& stored, const SpeakerConfig& mine) {
  if (stored.vocabulary != mine.vocabulary)
    throw Error(file, "vocabulary",
                "the checkpoint's vocabulary (" + std::to_string(stored.vocabulary.size()) +
                    " tokens) differs from this run's (" + std::to_string(mine.vocabulary.size()) +
                    " tokens)");
  if (stored.to_json() != mine.to_json())
    throw Error(
        file, "speaker config",
        "the checkpoint holds a speaker of another size: " + stored.to_json() + " vs " + mine.to_json());
  if (!(stored.observations == mine.observations))
    throw Error(file, "observations",
                "the checkpoint was trained on other observations: " + stored.observations.to_json());
}

struct SpeakerTrainer::State {
  Speaker* speaker;
  const graph::ScanSet* scans;
  const planners::ObservationSource* observations;
  std::vector<graph::Episode> train;
  SpeakerTrainOptions options;
  std::unique_ptr<torch::optim::Adam> adam;
  detail::TrainingProgress progress;

  State(Speaker& s, const graph::ScanSet& sc, const planners::ObservationSource& o,
        std::vector<graph::Episode> t, SpeakerTrainOptions opt)
      : speaker(&s),
        scans(&sc),
        observations(&o),
        train(std::move(t)),
        options(opt),
        adam(std::make_unique<torch::optim::Adam>(detail::speaker_net(s)->parameters(),
                                                  torch::optim::AdamOptions(opt.learning_rate))),
        progress(opt.seed) {}
};

SpeakerTrainer::SpeakerTrainer(Speaker& speaker, const graph::ScanSet& scans,
                               const planners::ObservationSource& observations,
                               std::vector<graph::Episode> train, SpeakerTrainOptions options) {
  check_episodes(train);
  if (options.batch < 1) throw Error("", "batch", "must be positive");
  check_observations(scans, observations, train, "training set");
  if (observations.feature_size() != speaker.config().feature_size)
    throw Error("", "observations",
                "feature size " + std::to_string(observations.feature_size()) +
                    " differs from the speaker's " + std::to_string(speaker.config().feature_size));
  state_ = std::make_unique<State>(speaker, scans, observations, std::move(train), options);
}

SpeakerTrainer::~SpeakerTrainer() = default;
long long SpeakerTrainer::iteration() const noexcept { return state_->progress.iteration; }

IterationLosses SpeakerTrainer::step() {
  auto& s = *state_;
  const auto saved = s.progress;
  try {
    detail::RankStep rank(process_group(), s.options.seed, s.progress.iteration);
    const auto episodes = rank.shard(s.progress.next_batch(s.train, s.options.batch));
    const auto batch = speaker_batch(*s.speaker, *s.scans, *s.observations, episodes);
    const detail::GeneratorStreamScope stream(rank.dropout_stream(s.progress.dropout_rng));
    const detail::TrainingModeScope training(*s.speaker, true);
    const auto loss = batch_loss(*s.speaker, batch);
    s.adam->zero_grad();
    loss.backward();
    IterationLosses out;
    out.imitation = out.total = loss.item<double>();
    double words = 0;  // the loss is a mean over the target words
    for (const auto& tokens : batch.tokens) words += static_cast<double>(tokens.size() - 1);
    rank.average(*s.adam, words, out);
    torch::nn::utils::clip_grad_norm_(detail::speaker_net(*s.speaker)->parameters(), s.options.gradient_clip);
    s.adam->step();
    ++s.progress.iteration;
    return out;
  } catch (...) {
    s.progress = saved;
    throw;
  }
}

void SpeakerTrainer::save_checkpoint(const std::filesystem::path& file) const {
  const auto& s = *state_;
  detail::CheckpointWriter w("speaker", s.speaker->config().observations);
  detail::write_speaker(w, *s.speaker);
  detail::write_adam_state(w, *s.adam);
  w.string("trainer/options", s.options.to_json());
  s.progress.write(w);
  w.save(file);
}

void SpeakerTrainer::load_checkpoint(const std::filesystem::path& file) {
  auto& s = *state_;
  detail::CheckpointReader r(file, "speaker");
  const std::string& path = r.file();
  check_same_speaker(path, detail::read_speaker_config(r), s.speaker->config());
  const auto options = SpeakerTrainOptions::from_json(r.string("trainer/options"), path);
  if (!(options == s.options))
    throw Error(path, "training options",
                "the checkpoint was trained with " + options.to_json() + ", not " + s.options.to_json());
  auto progress = detail::TrainingProgress::read(r, s.train.size());
  const auto install_optimizer = detail::read_adam_state(r, *s.adam);
  r.modules({{"speaker", detail::speaker_net(*s.speaker).ptr()}});
  install_optimizer();
  s.progress = std::move(progress);
}

void SpeakerTrainer::save_model(const std::filesystem::path& file) const { state_->speaker->save(file); }

double speaker_loss(Speaker& speaker, const graph::ScanSet& scans,
                    const planners::ObservationSource& observations, std::span<const graph::Episode> episodes,
                    std::size_t batch) {
  if (batch == 0) throw Error("", "batch", "must be positive");
  const detail::TrainingModeScope evaluation(speaker, false);
  const torch::NoGradGuard no_grad;
  double sum = 0;
  std::size_t tokens = 0;
  for (std::size_t b = 0; b < episodes.size(); b += batch) {
    const auto part = speaker_batch(speaker, scans, observations,
                                    episodes.subspan(b, std::min(batch, episodes.size() - b)));
    std::size_t n = 0;
    for (const auto& t : part.tokens) n += t.size() - 1;
    sum += batch_loss(speaker, part).item<double>() * static_cast<double>(n);
    tokens += n;
  }
  return tokens ? sum / static_cast<double>(tokens) : 0.0;
}

SpokenPaths speak_paths(Speaker& speaker, const graph::ScanSet& scans,
                        const planners::ObservationSource& observations,
                        std::span<const graph::Episode> episodes, std::size_t batch) {
  if (batch == 0) throw Error("", "batch", "must be positive");
  SpokenPaths out;
  std::map<long long, std::size_t> index;
  for (const auto& e : episodes) {
    const auto [it, added] = index.emplace(e.path_id, out.paths.size());
    if (added) {
      out.paths.push_back(&e);
      out.references.emplace_back();
    }
    out.references[it->second].push_back(graph::split_sentence(e.instruction));
  }
  const detail::TrainingModeScope evaluation(speaker, false);
  for (std::size_t b = 0; b < out.paths.size(); b += batch) {
    std::vector<planners::RouteObservation> routes;
    for (std::size_t i = b; i < std::min(b + batch, out.paths.size()); ++i)
      routes.push_back(planners::observe_route(scans, observations, *out.paths[i]));
    for (const auto& words : speaker.generate(routes, {})) {
      evaluation::Sentence sentence;
      for (const auto id : words) sentence.push_back(speaker.vocabulary().token(static_cast<int>(id)));
      out.hypotheses.push_back(std::move(sentence));
    }
  }
  return out;
}

evaluation::BleuScore speaker_bleu(Speaker& speaker, const graph::ScanSet& scans,
                                   const planners::ObservationSource& observations,
                                   std::span<const graph::Episode> episodes, std::size_t batch) {
  const auto spoken = speak_paths(speaker, scans, observations, episodes, batch);
  return evaluation::corpus_bleu(spoken.hypotheses, spoken.references);
}

}  // namespace avln::policy
