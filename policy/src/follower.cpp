// The follower scorer: its network, batch state, fork/reorder, and its checkpoint.
#include <avln/detail/json.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/follower.hpp>
#include <cstring>
#include <limits>

#include "checkpoint.hpp"
#include "config_json.hpp"
#include "follower_internal.hpp"

namespace avln::policy {
namespace detail {

FollowerNetImpl::FollowerNetImpl(const FollowerConfig& c) {
  encoder = register_module("encoder", InstructionEncoderModule(InstructionEncoderOptions{
                                           .vocabulary_size = static_cast<std::int64_t>(c.vocabulary.size()),
                                           .word_embedding = c.word_embedding,
                                           .hidden = c.hidden,
                                           .dropout = c.dropout,
                                           .max_length = c.max_instruction_length}));
  views = register_module("views", ViewEncoder(c.observations, c.vocabulary, c.word_embedding));
  decoder = register_module("decoder", AttentionDecoder(decoder_options(c)));
  critic = register_module(
      "critic", torch::nn::Sequential(torch::nn::Linear(c.hidden, c.hidden), torch::nn::ReLU(),
                                      torch::nn::Dropout(c.dropout), torch::nn::Linear(c.hidden, 1)));
}

DecoderOptions decoder_options(const FollowerConfig& c) {
  const auto& spec = c.observations;
  const int visual = spec.view_encoding == ViewEncoding::tied_words ? c.word_embedding
                                                                    : static_cast<int>(spec.visual_size());
  return {.feature_size = visual + c.angle_size + spec.graph_size(),
          .angle_size = c.angle_size,
          .extra_size = spec.graph_size(),
          .action_embedding = c.action_embedding,
          .hidden = c.hidden,
          .dropout = c.dropout,
          .feature_dropout = c.feature_dropout};
}

FollowerNet& FollowerAccess::net(Follower& follower) { return follower.impl_->net; }
const Follower::Impl& FollowerAccess::impl(const Follower& follower) { return *follower.impl_; }
Follower::Impl& FollowerAccess::state(Follower& follower) { return *follower.impl_; }
void FollowerAccess::attach(Follower& follower, StepRecorder* recorder) {
  follower.impl_->recorder = recorder;
}

RecordingScope::RecordingScope(Follower& follower, StepRecorder& recorder, bool training)
    : follower_(follower), recorder_(recorder), was_training_(follower.training()) {
  recorder_.steps.clear();
  FollowerAccess::attach(follower_, &recorder_);
  follower_.set_training(training);
}

RecordingScope::~RecordingScope() {
  FollowerAccess::attach(follower_, nullptr);
  recorder_.steps.clear();
  follower_.set_training(was_training_);
}

}  // namespace detail

namespace {

constexpr const char* kKind = "follower";

void check_config(const FollowerConfig& c, const std::string& source = "") {
  auto bad = [&source](const std::string& item, const std::string& message) {
    throw Error(source, "follower " + item, message);
  };
  if (c.vocabulary.size() < 4) bad("vocabulary", "needs at least <PAD>, <UNK>, <EOS> and one word");
  if (c.angle_size < 4 || c.angle_size % 4 != 0) bad("angle_size", "must be a positive multiple of 4");
  if (c.feature_size <= c.angle_size)
    bad("feature_size", "must exceed angle_size (" + std::to_string(c.angle_size) + ")");
  if (c.observations.angle_size != c.angle_size)
    bad("observations", "angle size " + std::to_string(c.observations.angle_size) +
                            " differs from angle_size " + std::to_string(c.angle_size));
  if (c.observations.feature_size() != c.feature_size)
    bad("observations", "give " + std::to_string(c.observations.visual_size()) + " visual + " +
                            std::to_string(c.angle_size) + " angle + " +
                            std::to_string(c.observations.graph_size()) +
                            " graph columns, not feature_size " + std::to_string(c.feature_size));
  if (c.hidden < 2 || c.hidden % 2 != 0) bad("hidden", "must be a positive even number");
  if (c.word_embedding < 1 || c.action_embedding < 1) bad("embedding", "sizes must be positive");
  if (c.max_instruction_length < 3) bad("max_instruction_length", "must be at least 3");
  if (!(c.dropout >= 0 && c.dropout < 1) || !(c.feature_dropout >= 0 && c.feature_dropout < 1) ||
      !(c.environment_dropout >= 0 && c.environment_dropout < 1))
    bad("dropout", "probabilities must be in [0, 1)");
}

std::string item_of(const graph::Episode* episode) {
  return episode ? "instr_id " + episode->instr_id : "episode";
}

}  // namespace

std::string FollowerConfig::to_json() const {
  avln::detail::JsonWriter w;
  w.raw("{");
  w.key("feature_size").num(feature_size).raw(",").key("angle_size").num(angle_size).raw(",");
  w.key("word_embedding").num(word_embedding).raw(",").key("hidden").num(hidden).raw(",");
  w.key("action_embedding").num(action_embedding).raw(",").key("dropout").num(dropout).raw(",");
  w.key("feature_dropout").num(feature_dropout).raw(",");
  // Absent when 0, so that configs (and run identities) of followers without it read as before.
  if (environment_dropout != 0) w.key("environment_dropout").num(environment_dropout).raw(",");
  w.key("max_instruction_length").num(max_instruction_length);
  w.raw("}");
  return w.take();
}

FollowerConfig FollowerConfig::from_json(const std::string& json, std::vector<std::string> vocabulary,
                                         ObservationSpec observations, const std::string& source) {
  const detail::ConfigJson j(json, source);
  FollowerConfig c;
  c.vocabulary = std::move(vocabulary);
  c.observations = std::move(observations);
  c.feature_size = j.integer("feature_size");
  c.angle_size = j.integer("angle_size");
  c.word_embedding = j.integer("word_embedding");
  c.hidden = j.integer("hidden");
  c.action_embedding = j.integer("action_embedding");
  c.dropout = j.number("dropout");
  c.feature_dropout = j.number("feature_dropout");
  if (j.has("environment_dropout")) c.environment_dropout = j.number("environment_dropout");
  c.max_instruction_length = j.integer("max_instruction_length");
  return c;
}

Follower::Follower(FollowerConfig config, InstructionEncoder encode, std::uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  check_config(config);
  impl_->config = std::move(config);
  impl_->encode = std::move(encode);
  impl_->net = detail::with_seeded_global_generator(seed, [&] { return detail::FollowerNet(impl_->config); });
  impl_->net->eval();
}

Follower::~Follower() = default;
Follower::Follower(Follower&&) noexcept = default;
Follower& Follower::operator=(Follower&&) noexcept = default;

const FollowerConfig& Follower::config() const noexcept { return impl_->config; }
void Follower::set_training(bool training) { impl_->net->train(training); }
bool Follower::training() const noexcept { return impl_->net->is_training(); }

std::size_t Follower::parameter_count() const {
  std::size_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += static_cast<std::size_t>(p.numel());
  return n;
}

void Follower::set_batch_mask(std::vector<float> mask) {
  auto& m = *impl_;
  if (mask.empty()) {
    m.batch_mask = torch::Tensor();
    return;
  }
  const auto visual = m.config.observations.visual_size();
  if (mask.size() != visual)
    throw Error("", "follower",
                "a batch mask of " + std::to_string(mask.size()) + " entries for " + std::to_string(visual) +
                    " visual columns");
  m.batch_mask = torch::tensor(mask, torch::kFloat);
}

void Follower::begin(std::span<const graph::Episode> episodes) {
  auto& m = *impl_;
  detail::begin_batch(m, episodes, m.recorder && m.recorder->keep_graph);
  if (m.recorder) m.recorder->steps.clear();
}

void Follower::score(std::span<const planners::StepObservation> observations,
                     std::vector<planners::Logits>& logits) {
  auto& m = *impl_;
  const auto step = detail::score_step(m, observations, m.recorder && m.recorder->keep_graph);
  detail::copy_logits(step.logits, observations, logits);
  if (m.recorder) m.recorder->steps.push_back({step.slots, step.logits, step.h});
}

void Follower::reorder(std::span<const std::size_t> parents) {
  auto& m = *impl_;
  if (m.recorder) throw Error("", "follower", "reorder() while a trainer records its steps");
  check_parents(parents, m.instr_ids.size());
  std::vector<std::int64_t> rows(parents.begin(), parents.end());
  std::vector<std::string> ids;
  for (const auto p : parents) ids.push_back(m.instr_ids[p]);
  m.instr_ids = std::move(ids);
  if (!m.ctx.defined()) return;
  const auto index = torch::tensor(rows, torch::kLong);
  for (auto* t : {&m.ctx, &m.lang_mask, &m.h_tilde, &m.c}) *t = t->index_select(0, index);
}

void Follower::end() {
  auto& m = *impl_;
  m.ctx = m.lang_mask = m.h_tilde = m.c = torch::Tensor();
  m.instr_ids.clear();
  m.environment_masks.clear();
}

planners::FeatureMatrix Follower::encode_views(const planners::FeatureMatrix& rows) const {
  auto& m = *impl_;
  if (rows.cols() != m.config.feature_size)
    throw Error("", "feature rows",
                std::to_string(rows.cols()) + " columns, the follower expects " +
                    std::to_string(m.config.feature_size));
  const torch::NoGradGuard no_grad;
  const auto in = torch::from_blob(const_cast<float*>(rows.data()), {rows.rows(), rows.cols()}).clone();
  const auto out = m.net->views(in, m.net->encoder->embedding->weight).contiguous();
  return Eigen::Map<const planners::FeatureMatrix>(out.data_ptr<float>(), out.size(0), out.size(1));
}

std::vector<float> Follower::token_embedding(std::int64_t token) const {
  const auto& weight = impl_->net->encoder->embedding->weight;
  if (token < 0 || token >= weight.size(0))
    throw Error("", "token " + std::to_string(token),
                "outside the follower's vocabulary of " + std::to_string(weight.size(0)) + " tokens");
  const auto row = weight[token].detach().contiguous();
  return {row.data_ptr<float>(), row.data_ptr<float>() + row.numel()};
}

void Follower::save(const std::filesystem::path& file) const {
  detail::CheckpointWriter w(kKind, impl_->config.observations);
  detail::write_follower(w, *this);
  w.save(file);
}

Follower Follower::load(const std::filesystem::path& file, InstructionEncoder encode) {
  detail::CheckpointReader r(file, kKind);
  Follower follower(detail::read_follower_config(r), std::move(encode), 0);
  r.modules({{"follower", follower.impl_->net.ptr()}});
  return follower;
}

namespace detail {

void begin_batch(Follower::Impl& m, std::span<const graph::Episode> episodes, bool keep_graph) {
  const auto vocab = static_cast<std::int64_t>(m.config.vocabulary.size());
  std::vector<std::vector<std::int64_t>> encoded;
  std::vector<std::int64_t> lengths;
  std::int64_t width = 1;
  m.instr_ids.clear();
  for (const auto& episode : episodes) {
    auto ids = m.encode(episode.instruction);
    if (ids.size() > static_cast<std::size_t>(m.config.max_instruction_length))
      ids.resize(m.config.max_instruction_length);
    std::int64_t length = 0;
    while (length < static_cast<std::int64_t>(ids.size()) && ids[length] != 0) ++length;
    if (length < 3) throw Error("", item_of(&episode), "the instruction encodes to fewer than 3 tokens");
    for (auto id : ids)
      if (id < 0 || id >= vocab)
        throw Error("", item_of(&episode),
                    "token " + std::to_string(id) + " outside the follower's vocabulary of " +
                        std::to_string(vocab) + " tokens");
    width = std::max(width, length);
    lengths.push_back(length);
    encoded.push_back(std::move(ids));
    m.instr_ids.push_back(episode.instr_id);
  }
  auto tokens = torch::zeros({static_cast<std::int64_t>(episodes.size()), width}, torch::kLong);
  auto t = tokens.accessor<std::int64_t, 2>();
  for (std::size_t i = 0; i < encoded.size(); ++i)
    for (std::int64_t k = 0; k < lengths[i]; ++k) t[static_cast<std::int64_t>(i)][k] = encoded[i][k];
  const torch::AutoGradMode grad_mode(keep_graph);
  std::tie(m.ctx, m.h_tilde, m.c) = m.net->encoder(tokens, torch::tensor(lengths, torch::kLong));
  m.lang_mask = tokens.eq(0);
  m.environment_masks.clear();
  const bool masked = m.net->is_training() && m.batch_mask.defined();
  m.net->decoder->features_dropped = masked;
  if (masked) {
    for (const auto& episode : episodes) m.environment_masks.emplace(episode.scan, m.batch_mask);
  } else if (m.net->is_training() && m.config.environment_dropout > 0) {
    std::vector<std::string> scans;
    for (const auto& episode : episodes) scans.push_back(episode.scan);
    m.environment_masks = environment_masks(
        scans, static_cast<std::int64_t>(m.config.observations.visual_size()), m.config.environment_dropout);
  }
}

ScoredStep score_step(Follower::Impl& m, std::span<const planners::StepObservation> observations,
                      bool keep_graph) {
  const auto n = static_cast<std::int64_t>(observations.size());
  const std::int64_t f = m.config.feature_size;
  std::int64_t width = 0;
  std::vector<std::int64_t> slots;
  std::vector<double> headings, elevations;
  for (const auto& obs : observations) {
    if (obs.slot >= m.instr_ids.size())
      throw Error("", "slot " + std::to_string(obs.slot),
                  "beyond the " + std::to_string(m.instr_ids.size()) + " slots of the batch");
    if (obs.panorama.rows() != graph::kViewCount || obs.panorama.cols() != f ||
        obs.candidate_features.cols() != f || obs.candidate_features.rows() != obs.stop_action() + 1)
      throw Error("", item_of(obs.episode),
                  "observation " + obs.scan->viewpoint_id(obs.viewpoint) + ": features of shape " +
                      std::to_string(obs.panorama.rows()) + "x" + std::to_string(obs.panorama.cols()) +
                      " and " + std::to_string(obs.candidate_features.rows()) + "x" +
                      std::to_string(obs.candidate_features.cols()) + ", the follower expects 36x" +
                      std::to_string(f) + " and " + std::to_string(obs.stop_action() + 1) + "x" +
                      std::to_string(f));
    width = std::max<std::int64_t>(width, obs.stop_action() + 1);
    slots.push_back(static_cast<std::int64_t>(obs.slot));
    headings.push_back(obs.heading);
    elevations.push_back(obs.elevation);
  }
  auto panorama = torch::empty({n, graph::kViewCount, f});
  auto candidates = torch::zeros({n, width, f});
  auto padding = torch::zeros({n, width}, torch::kBool);
  auto pad = padding.accessor<bool, 2>();
  for (std::int64_t j = 0; j < n; ++j) {
    const auto& obs = observations[j];
    std::memcpy(panorama[j].data_ptr<float>(), obs.panorama.data(), sizeof(float) * graph::kViewCount * f);
    std::memcpy(candidates[j].data_ptr<float>(), obs.candidate_features.data(),
                sizeof(float) * (obs.stop_action() + 1) * f);
    for (std::int64_t k = obs.stop_action() + 1; k < width; ++k) pad[j][k] = true;
  }
  if (!m.environment_masks.empty()) {
    std::vector<torch::Tensor> masks;
    for (const auto& obs : observations) {
      const auto it = m.environment_masks.find(obs.scan->name());
      if (it == m.environment_masks.end())
        throw Error("", item_of(obs.episode), "scan " + obs.scan->name() + " is not one of the batch's");
      masks.push_back(it->second);
    }
    const auto stacked = torch::stack(masks);
    panorama = apply_environment_masks(panorama, stacked);
    candidates = apply_environment_masks(candidates, stacked);
  }
  const torch::AutoGradMode grad_mode(keep_graph);
  const auto& words = m.net->encoder->embedding->weight;
  panorama = m.net->views(panorama, words);
  candidates = m.net->views(candidates, words);
  const auto index = torch::tensor(slots, torch::kLong);
  const auto action = detail::angle_features(headings, elevations, m.config.angle_size);
  const auto h_tilde = m.h_tilde.index_select(0, index), c = m.c.index_select(0, index);
  const auto ctx = m.ctx.index_select(0, index), lang_mask = m.lang_mask.index_select(0, index);
  auto step = m.net->decoder(action, panorama, candidates, h_tilde, c, ctx, lang_mask);
  m.h_tilde = m.h_tilde.index_copy(0, index, step.h_tilde);
  m.c = m.c.index_copy(0, index, step.c);
  const auto masked = step.logits.masked_fill(padding, -std::numeric_limits<float>::infinity());
  return {index,    masked,  step.h, step.h_tilde, step.query, step.candidates, action,
          panorama, h_tilde, c,      ctx,          lang_mask};
}

void copy_logits(const torch::Tensor& logits, std::span<const planners::StepObservation> observations,
                 std::vector<planners::Logits>& out) {
  const auto values = logits.detach().contiguous();
  out.resize(observations.size());
  for (std::size_t j = 0; j < observations.size(); ++j)
    out[j] = Eigen::Map<const planners::Logits>(values[static_cast<std::int64_t>(j)].data_ptr<float>(),
                                                observations[j].stop_action() + 1);
}

void write_follower(CheckpointWriter& w, const Follower& follower) {
  const auto& impl = FollowerAccess::impl(follower);
  w.string("follower/config", impl.config.to_json());
  w.tokens("follower/vocabulary", impl.config.vocabulary);
  w.modules({{"follower", impl.net.ptr()}});
}

FollowerConfig read_follower_config(CheckpointReader& r) {
  auto config = FollowerConfig::from_json(r.string("follower/config"), r.tokens("follower/vocabulary"),
                                          r.observations(), r.file());
  check_config(config, r.file());
  return config;
}

}  // namespace detail
}  // namespace avln::policy
