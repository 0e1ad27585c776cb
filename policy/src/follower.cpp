// The follower's libtorch side in one translation unit (the only one of avln that includes
// <torch/torch.h>): the modules (encoder, attention decoder step, critic), Follower, its checkpoints,
// and FollowerTrainer (imitation, A2C, their mixture, resumable checkpoints). One unit keeps the torch
// types out of every header and costs one torch compile instead of two.
#include <malloc.h>
#include <torch/torch.h>

#include <avln/detail/json.hpp>
#include <avln/graph/io.hpp>
#include <avln/graph/seeded_random.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/trainer.hpp>
#include <cmath>
#include <sstream>

// ---- modules and the state a Follower keeps for one batch ----

namespace avln::policy::detail {

// SoftDotAttention (reference 2.1): scores = M (W_in q); tilde = tanh(W_out [m; q]).
struct SoftDotAttentionImpl : torch::nn::Module {
  SoftDotAttentionImpl(int query_size, int context_size);
  // Returns (tilde, m). `mask` (B x N, true = ignore) may be undefined.
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& query, const torch::Tensor& context,
                                                  const torch::Tensor& mask, bool want_tilde);
  torch::nn::Linear linear_in{nullptr}, linear_out{nullptr};
};
TORCH_MODULE(SoftDotAttention);

struct EncoderImpl : torch::nn::Module {
  explicit EncoderImpl(const FollowerConfig& c);
  // tokens B x L (0 = pad), lengths B. Returns ctx (B x L x H, dropped out), h~0, c0.
  std::tuple<torch::Tensor, torch::Tensor, torch::Tensor> forward(const torch::Tensor& tokens,
                                                                  const torch::Tensor& lengths);
  torch::nn::Embedding embedding{nullptr};
  torch::nn::LSTM lstm{nullptr};
  torch::nn::Linear encoder2decoder{nullptr};
  torch::nn::Dropout drop{nullptr};
};
TORCH_MODULE(Encoder);

struct DecoderStep {
  torch::Tensor h;        // LSTM output (critic input)
  torch::Tensor c;        // cell
  torch::Tensor h_tilde;  // attention output, the carried hidden state
  torch::Tensor logits;   // A x C raw candidate scores
};

struct DecoderImpl : torch::nn::Module {
  explicit DecoderImpl(const FollowerConfig& c);
  // action A x angle, panorama A x 36 x F, candidates A x C x F, state (h~, c), ctx A x L x H, mask A x L.
  DecoderStep forward(const torch::Tensor& action, const torch::Tensor& panorama,
                      const torch::Tensor& candidates, const torch::Tensor& h_tilde, const torch::Tensor& c,
                      const torch::Tensor& ctx, const torch::Tensor& lang_mask);
  torch::Tensor feature_drop(const torch::Tensor& features);

  int visual_size;
  double feature_dropout;
  torch::nn::Sequential embedding{nullptr};
  torch::nn::Dropout drop{nullptr};
  torch::nn::LSTMCell lstm{nullptr};
  SoftDotAttention feat_att{nullptr}, lang_att{nullptr};
  torch::nn::Linear candidate_query{nullptr};
};
TORCH_MODULE(Decoder);

struct NetImpl : torch::nn::Module {
  explicit NetImpl(const FollowerConfig& c);
  Encoder encoder{nullptr};
  Decoder decoder{nullptr};
  torch::nn::Sequential critic{nullptr};
};
TORCH_MODULE(Net);

// The angle feature [sin h, cos h, sin e, cos e] repeated size/4 times.
torch::Tensor angle_features(const std::vector<double>& headings, const std::vector<double>& elevations,
                             int size);

// Per-step outputs kept while recording (training): for the running slots of that step.
struct StepRecord {
  torch::Tensor slots;       // A (int64)
  torch::Tensor logits;      // A x C, padding = -inf
  torch::Tensor h;           // A x H
  std::vector<int> actions;  // K_j + 1 each (number of valid logits)
};

}  // namespace avln::policy::detail

namespace avln::policy {

struct Follower::Impl {
  FollowerConfig config;
  InstructionEncoder encode;
  detail::Net net{nullptr};
  bool recording = false;
  std::vector<detail::StepRecord> records;
  // Batch state, one row per slot.
  torch::Tensor ctx, lang_mask, h_tilde, c;
  std::vector<std::string> instr_ids;
  // Critic value of h (A x H) -> A.
  torch::Tensor value(const torch::Tensor& h) { return net->critic->forward(h).squeeze(1); }
};

}  // namespace avln::policy

namespace avln::policy::detail {

// Archive helpers shared by the follower and the trainer's checkpoints.
std::string archive_bytes(torch::serialize::OutputArchive& archive);
// Parses bytes read from `file`; throws policy::Error("<file>", "", "not a checkpoint ...") when corrupt.
void read_archive(torch::serialize::InputArchive& archive, const std::string& bytes, const std::string& file);
void write_follower(torch::serialize::OutputArchive& archive, const Follower::Impl& impl);
// The config and vocabulary stored by write_follower.
FollowerConfig read_follower_config(torch::serialize::InputArchive& archive, const std::string& file);
// Copies the stored parameters into `net`, checking every name and shape.
void read_parameters(torch::serialize::InputArchive& archive, Net& net, const std::string& file);
std::string read_string(torch::serialize::InputArchive& archive, const std::string& key,
                        const std::string& file);

}  // namespace avln::policy::detail

// ---- Follower ----

namespace avln::policy {
namespace detail {

SoftDotAttentionImpl::SoftDotAttentionImpl(int query_size, int context_size) {
  linear_in = register_module(
      "linear_in", torch::nn::Linear(torch::nn::LinearOptions(query_size, context_size).bias(false)));
  linear_out = register_module(
      "linear_out",
      torch::nn::Linear(torch::nn::LinearOptions(query_size + context_size, query_size).bias(false)));
}

std::pair<torch::Tensor, torch::Tensor> SoftDotAttentionImpl::forward(const torch::Tensor& query,
                                                                      const torch::Tensor& context,
                                                                      const torch::Tensor& mask,
                                                                      bool want_tilde) {
  auto scores = torch::bmm(context, linear_in(query).unsqueeze(2)).squeeze(2);
  if (mask.defined()) scores = scores.masked_fill(mask, -std::numeric_limits<float>::infinity());
  const auto alpha = torch::softmax(scores, 1);
  const auto m = torch::bmm(alpha.unsqueeze(1), context).squeeze(1);
  if (!want_tilde) return {torch::Tensor(), m};
  return {torch::tanh(linear_out(torch::cat({m, query}, 1))), m};
}

EncoderImpl::EncoderImpl(const FollowerConfig& c) {
  embedding = register_module(
      "embedding", torch::nn::Embedding(torch::nn::EmbeddingOptions(
                                            static_cast<std::int64_t>(c.vocabulary.size()), c.word_embedding)
                                            .padding_idx(0)));
  lstm = register_module(
      "lstm",
      torch::nn::LSTM(
          torch::nn::LSTMOptions(c.word_embedding, c.hidden / 2).bidirectional(true).batch_first(true)));
  encoder2decoder = register_module("encoder2decoder", torch::nn::Linear(c.hidden, c.hidden));
  drop = register_module("drop", torch::nn::Dropout(c.dropout));
}

std::tuple<torch::Tensor, torch::Tensor, torch::Tensor> EncoderImpl::forward(const torch::Tensor& tokens,
                                                                             const torch::Tensor& lengths) {
  const auto embeds = drop(embedding(tokens));
  auto packed = torch::nn::utils::rnn::pack_padded_sequence(embeds, lengths, /*batch_first=*/true,
                                                            /*enforce_sorted=*/false);
  auto [output, state] = lstm->forward_with_packed_input(packed);
  auto ctx = std::get<0>(
      torch::nn::utils::rnn::pad_packed_sequence(output, /*batch_first=*/true, 0.0, tokens.size(1)));
  const auto& cell = std::get<1>(state);                            // 2 x B x H/2: forward, backward
  auto c0 = torch::cat({cell[1], cell[0]}, 1);                      // backward half first (reference 1.2)
  auto h0 = torch::tanh(encoder2decoder(std::get<0>(ctx.max(1))));  // max over the padded length
  return {drop(ctx), h0, c0};
}

DecoderImpl::DecoderImpl(const FollowerConfig& c)
    : visual_size(c.feature_size - c.angle_size), feature_dropout(c.feature_dropout) {
  embedding = register_module(
      "embedding",
      torch::nn::Sequential(torch::nn::Linear(c.angle_size, c.action_embedding), torch::nn::Tanh()));
  drop = register_module("drop", torch::nn::Dropout(c.dropout));
  lstm = register_module("lstm", torch::nn::LSTMCell(c.action_embedding + c.feature_size, c.hidden));
  feat_att = register_module("feat_att", SoftDotAttention(c.hidden, c.feature_size));
  lang_att = register_module("lang_att", SoftDotAttention(c.hidden, c.hidden));
  candidate_query = register_module(
      "candidate_query", torch::nn::Linear(torch::nn::LinearOptions(c.hidden, c.feature_size).bias(false)));
}

torch::Tensor DecoderImpl::feature_drop(const torch::Tensor& features) {
  if (!is_training() || feature_dropout <= 0) return features;
  return torch::cat({torch::dropout(features.narrow(2, 0, visual_size), feature_dropout, true),
                     features.narrow(2, visual_size, features.size(2) - visual_size)},
                    2);
}

DecoderStep DecoderImpl::forward(const torch::Tensor& action, const torch::Tensor& panorama,
                                 const torch::Tensor& candidates, const torch::Tensor& h_tilde,
                                 const torch::Tensor& c, const torch::Tensor& ctx,
                                 const torch::Tensor& lang_mask) {
  const auto e = drop(embedding->forward(action));
  const auto x = feat_att(drop(h_tilde), feature_drop(panorama), torch::Tensor(), false).second;
  auto [h, c1] = lstm(torch::cat({e, x}, 1), std::make_tuple(h_tilde, c));  // h~ is the recurrent hidden
  auto h_tilde1 = lang_att(drop(h), ctx, lang_mask, true).first;
  const auto q = candidate_query(drop(h_tilde1));
  auto logits = torch::bmm(feature_drop(candidates), q.unsqueeze(2)).squeeze(2);
  return {h, c1, h_tilde1, logits};
}

NetImpl::NetImpl(const FollowerConfig& c) {
  encoder = register_module("encoder", Encoder(c));
  decoder = register_module("decoder", Decoder(c));
  critic = register_module(
      "critic", torch::nn::Sequential(torch::nn::Linear(c.hidden, c.hidden), torch::nn::ReLU(),
                                      torch::nn::Dropout(c.dropout), torch::nn::Linear(c.hidden, 1)));
}

torch::Tensor angle_features(const std::vector<double>& headings, const std::vector<double>& elevations,
                             int size) {
  const auto n = static_cast<std::int64_t>(headings.size());
  auto out = torch::empty({n, size});
  auto a = out.accessor<float, 2>();
  for (std::int64_t i = 0; i < n; ++i) {
    const float v[4] = {static_cast<float>(std::sin(headings[i])), static_cast<float>(std::cos(headings[i])),
                        static_cast<float>(std::sin(elevations[i])),
                        static_cast<float>(std::cos(elevations[i]))};
    for (int k = 0; k < size; ++k) a[i][k] = v[k % 4];
  }
  return out;
}

std::string archive_bytes(torch::serialize::OutputArchive& archive) {
  std::ostringstream out;
  archive.save_to(out);
  return out.str();
}

void read_archive(torch::serialize::InputArchive& archive, const std::string& bytes,
                  const std::string& file) {
  try {
    archive.load_from(bytes.data(), bytes.size());
  } catch (const std::exception&) {
    throw Error(file, "", "not a readable avln checkpoint (corrupt or truncated)");
  }
}

std::string read_string(torch::serialize::InputArchive& archive, const std::string& key,
                        const std::string& file) {
  c10::IValue value;
  if (!archive.try_read(key, value) || !value.isString())
    throw Error(file, key, "missing from the checkpoint");
  return value.toStringRef();
}

void write_follower(torch::serialize::OutputArchive& archive, const Follower::Impl& impl) {
  archive.write("follower/config", c10::IValue(impl.config.to_json()));
  std::string words;
  for (const auto& w : impl.config.vocabulary) words += w + '\n';
  archive.write("follower/vocabulary", c10::IValue(words));
  archive.write("follower/observations", c10::IValue(impl.config.observations));
  for (const auto& p : impl.net->named_parameters()) archive.write("follower/" + p.key(), p.value());
}

FollowerConfig read_follower_config(torch::serialize::InputArchive& archive, const std::string& file) {
  const std::string words = read_string(archive, "follower/vocabulary", file);
  std::vector<std::string> vocabulary;
  for (std::size_t b = 0, e; b < words.size(); b = e + 1) {
    e = words.find('\n', b);
    if (e == std::string::npos) throw Error(file, "follower/vocabulary", "not newline-terminated");
    vocabulary.push_back(words.substr(b, e - b));
  }
  return FollowerConfig::from_json(read_string(archive, "follower/config", file), std::move(vocabulary),
                                   read_string(archive, "follower/observations", file), file);
}

void read_parameters(torch::serialize::InputArchive& archive, Net& net, const std::string& file) {
  torch::NoGradGuard no_grad;
  for (auto& p : net->named_parameters()) {
    torch::Tensor stored;
    const std::string key = "follower/" + p.key();
    if (!archive.try_read(key, stored))
      throw Error(file, "parameter " + p.key(), "missing from the checkpoint");
    if (stored.sizes() != p.value().sizes())
      throw Error(
          file, "parameter " + p.key(),
          "shape " + c10::str(stored.sizes()) + " does not match the model's " + c10::str(p.value().sizes()));
    p.value().copy_(stored);
  }
}

}  // namespace detail

std::string FollowerConfig::to_json() const {
  avln::detail::JsonWriter w;
  w.raw("{");
  w.key("feature_size").num(feature_size).raw(",").key("angle_size").num(angle_size).raw(",");
  w.key("word_embedding").num(word_embedding).raw(",").key("hidden").num(hidden).raw(",");
  w.key("action_embedding").num(action_embedding).raw(",").key("dropout").num(dropout).raw(",");
  w.key("feature_dropout")
      .num(feature_dropout)
      .raw(",")
      .key("max_instruction_length")
      .num(max_instruction_length);
  w.raw("}");
  return w.take();
}

FollowerConfig FollowerConfig::from_json(const std::string& json, std::vector<std::string> vocabulary,
                                         std::string observations, const std::string& source) {
  simdjson::dom::parser parser;
  const auto obj =
      avln::detail::object<Error>(avln::detail::parse_json<Error>(parser, json, source), source, "config");
  auto integer = [&](const char* key) {
    return static_cast<int>(avln::detail::integer<Error>(
        avln::detail::field<Error>(obj, key, source, "config"), source, std::string("config ") + key));
  };
  auto number = [&](const char* key) {
    return avln::detail::number<Error>(avln::detail::field<Error>(obj, key, source, "config"), source,
                                       std::string("config ") + key);
  };
  FollowerConfig c;
  c.vocabulary = std::move(vocabulary);
  c.observations = std::move(observations);
  c.feature_size = integer("feature_size");
  c.angle_size = integer("angle_size");
  c.word_embedding = integer("word_embedding");
  c.hidden = integer("hidden");
  c.action_embedding = integer("action_embedding");
  c.dropout = number("dropout");
  c.feature_dropout = number("feature_dropout");
  c.max_instruction_length = integer("max_instruction_length");
  return c;
}

namespace {

void check_config(const FollowerConfig& c) {
  auto bad = [](const std::string& item, const std::string& message) {
    throw Error("", "follower " + item, message);
  };
  if (c.vocabulary.size() < 4) bad("vocabulary", "needs at least <PAD>, <UNK>, <EOS> and one word");
  if (c.angle_size < 4 || c.angle_size % 4 != 0) bad("angle_size", "must be a positive multiple of 4");
  if (c.feature_size <= c.angle_size)
    bad("feature_size", "must exceed angle_size (" + std::to_string(c.angle_size) + ")");
  if (c.hidden < 2 || c.hidden % 2 != 0) bad("hidden", "must be a positive even number");
  if (c.word_embedding < 1 || c.action_embedding < 1) bad("embedding", "sizes must be positive");
  if (c.max_instruction_length < 3) bad("max_instruction_length", "must be at least 3");
  if (!(c.dropout >= 0 && c.dropout < 1) || !(c.feature_dropout >= 0 && c.feature_dropout < 1))
    bad("dropout", "probabilities must be in [0, 1)");
}

}  // namespace

Follower::Follower(FollowerConfig config, InstructionEncoder encode, std::uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  check_config(config);
  impl_->config = std::move(config);
  impl_->encode = std::move(encode);
  torch::manual_seed(seed);
  impl_->net = detail::Net(impl_->config);
  impl_->net->eval();
}

void Follower::configure_runtime(int threads) {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
  torch::set_num_threads(std::max(threads, 1));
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

void Follower::begin(std::span<const graph::Episode> episodes) {
  auto& m = *impl_;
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
    if (length < 3) throw Error(episode.instr_id, "instruction", "encodes to fewer than 3 tokens");
    for (auto id : ids)
      if (id < 0 || id >= vocab)
        throw Error(episode.instr_id, "token " + std::to_string(id),
                    "outside the follower's vocabulary of " + std::to_string(vocab) + " tokens");
    width = std::max(width, length);
    lengths.push_back(length);
    encoded.push_back(std::move(ids));
    m.instr_ids.push_back(episode.instr_id);
  }
  auto tokens = torch::zeros({static_cast<std::int64_t>(episodes.size()), width}, torch::kLong);
  auto t = tokens.accessor<std::int64_t, 2>();
  for (std::size_t i = 0; i < encoded.size(); ++i)
    for (std::int64_t k = 0; k < lengths[i]; ++k) t[static_cast<std::int64_t>(i)][k] = encoded[i][k];
  const torch::AutoGradMode grad_mode(m.recording);
  std::tie(m.ctx, m.h_tilde, m.c) = m.net->encoder(tokens, torch::tensor(lengths, torch::kLong));
  m.lang_mask = tokens.eq(0);
  m.records.clear();
}

void Follower::score(std::span<const planners::StepObservation> observations,
                     std::vector<planners::Logits>& logits) {
  auto& m = *impl_;
  const auto n = static_cast<std::int64_t>(observations.size());
  const std::int64_t f = m.config.feature_size;
  std::int64_t width = 0;
  std::vector<std::int64_t> slots;
  std::vector<double> headings, elevations;
  for (const auto& obs : observations) {
    if (obs.panorama.rows() != graph::kViewCount || obs.panorama.cols() != f ||
        obs.candidate_features.cols() != f || obs.candidate_features.rows() != obs.stop_action() + 1)
      throw Error(
          obs.episode ? obs.episode->instr_id : "", "observation " + obs.scan->viewpoint_id(obs.viewpoint),
          "features of shape " + std::to_string(obs.panorama.rows()) + "x" +
              std::to_string(obs.panorama.cols()) + " and " + std::to_string(obs.candidate_features.rows()) +
              "x" + std::to_string(obs.candidate_features.cols()) + ", the follower expects 36x" +
              std::to_string(f) + " and " + std::to_string(obs.stop_action() + 1) + "x" + std::to_string(f));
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
  const torch::AutoGradMode grad_mode(m.recording);
  const auto index = torch::tensor(slots, torch::kLong);
  const auto step =
      m.net->decoder(detail::angle_features(headings, elevations, m.config.angle_size), panorama, candidates,
                     m.h_tilde.index_select(0, index), m.c.index_select(0, index),
                     m.ctx.index_select(0, index), m.lang_mask.index_select(0, index));
  m.h_tilde = m.h_tilde.index_copy(0, index, step.h_tilde);
  m.c = m.c.index_copy(0, index, step.c);
  const auto masked = step.logits.masked_fill(padding, -std::numeric_limits<float>::infinity());
  const auto values = masked.detach().contiguous();
  logits.resize(observations.size());
  for (std::int64_t j = 0; j < n; ++j) {
    const int k = observations[j].stop_action() + 1;
    logits[j] = Eigen::Map<const planners::Logits>(values[j].data_ptr<float>(), k);
  }
  if (m.recording) {
    detail::StepRecord record{index, masked, step.h, {}};
    for (const auto& obs : observations) record.actions.push_back(obs.stop_action() + 1);
    m.records.push_back(std::move(record));
  }
}

void Follower::end() {
  auto& m = *impl_;
  m.ctx = m.lang_mask = m.h_tilde = m.c = torch::Tensor();
}

void Follower::save(const std::filesystem::path& file) const {
  torch::serialize::OutputArchive archive;
  detail::write_follower(archive, *impl_);
  graph::write_text_file_atomic(file, detail::archive_bytes(archive));
}

Follower Follower::load(const std::filesystem::path& file, InstructionEncoder encode) {
  torch::serialize::InputArchive archive;
  detail::read_archive(archive, graph::read_text_file(file), file.string());
  Follower follower(detail::read_follower_config(archive, file.string()), std::move(encode), 0);
  detail::read_parameters(archive, follower.impl_->net, file.string());
  return follower;
}

}  // namespace avln::policy

// ---- FollowerTrainer ----

namespace avln::policy {
namespace {

const char* name(Feedback f) {
  return f == Feedback::teacher ? "teacher" : f == Feedback::sample ? "sample" : "mix";
}
const char* name(RewardKind r) { return r == RewardKind::paper ? "paper" : "envdrop"; }

// What a rollout records per step, aligned with the follower's StepRecords.
struct StepData {
  std::vector<int> actions, teachers;
  std::vector<double> rewards;
};

class RolloutRecorder : public planners::NavigatorVisitor {
 public:
  RolloutRecorder(const graph::ScanSet& scans, const TrainOptions& options)
      : scans_(scans), options_(options) {}
  std::vector<StepData> steps;

  void on_step(int, std::span<const planners::StepObservation> observations,
               std::span<const planners::Logits>, std::span<const int> actions) override {
    StepData data;
    for (std::size_t j = 0; j < observations.size(); ++j) {
      const auto& obs = observations[j];
      data.actions.push_back(actions[j]);
      data.teachers.push_back(obs.teacher_action);
      data.rewards.push_back(reward(obs, actions[j]));
    }
    steps.push_back(std::move(data));
  }

 private:
  double reward(const planners::StepObservation& obs, int action) const {
    const bool paper = options_.reward == RewardKind::paper;
    if (action == obs.stop_action()) {
      const double bonus = paper ? 3.0 : 2.0;
      return obs.distance_to_goal < options_.success_distance ? bonus : -bonus;
    }
    const auto& paths = scans_.paths(obs.scan->name());
    const double after =
        paths.distance((*obs.candidates)[action].viewpoint, obs.scan->index(obs.episode->goal()));
    const double change = obs.distance_to_goal - after;
    if (paper) return change;
    return change > 0 ? 1.0 : change < 0 ? -1.0 : 0.0;
  }

  const graph::ScanSet& scans_;
  const TrainOptions& options_;
};

}  // namespace

void check_observations(const graph::ScanSet& scans, const planners::ObservationSource& observations,
                        std::span<const graph::Episode> episodes, const std::string& source) {
  for (const auto& e : episodes) {
    if (!scans.contains(e.scan)) throw Error(source, e.instr_id, "unknown scan " + e.scan);
    const auto& scan = scans.scan(e.scan);
    const auto start = scan.find(e.start());
    if (!start) throw Error(source, e.instr_id, "unknown viewpoint " + e.start());
    if (!observations.has(scan, *start))
      throw Error(source, e.instr_id,
                  "no observations for scan " + e.scan + " (viewpoint " + e.start() + ")");
  }
}

std::string TrainOptions::to_json() const {
  avln::detail::JsonWriter w;
  w.raw("{").key("batch").num(batch).raw(",").key("seed").num(seed).raw(",");
  w.key("feedback").str(name(feedback)).raw(",").key("ml_weight").num(ml_weight).raw(",");
  w.key("reward").str(name(reward)).raw(",").key("learning_rate").num(learning_rate).raw(",");
  w.key("gradient_clip").num(gradient_clip).raw(",").key("gamma").num(gamma).raw(",");
  w.key("entropy_weight").num(entropy_weight).raw(",").key("success_distance").num(success_distance).raw(",");
  w.key("max_steps").num(max_steps).raw("}");
  return w.take();
}

TrainOptions TrainOptions::from_json(const std::string& json, const std::string& source) {
  simdjson::dom::parser parser;
  const auto obj =
      avln::detail::object<Error>(avln::detail::parse_json<Error>(parser, json, source), source, "options");
  auto field = [&](const char* key) { return avln::detail::field<Error>(obj, key, source, "options"); };
  auto number = [&](const char* key) {
    return avln::detail::number<Error>(field(key), source, std::string("options ") + key);
  };
  auto integer = [&](const char* key) {
    return avln::detail::integer<Error>(field(key), source, std::string("options ") + key);
  };
  auto text = [&](const char* key) {
    return avln::detail::string<Error>(field(key), source, std::string("options ") + key);
  };
  TrainOptions o;
  o.batch = static_cast<int>(integer("batch"));
  o.seed = static_cast<std::uint64_t>(integer("seed"));
  const auto feedback = text("feedback");
  if (feedback == "teacher")
    o.feedback = Feedback::teacher;
  else if (feedback == "sample")
    o.feedback = Feedback::sample;
  else if (feedback == "mix")
    o.feedback = Feedback::mix;
  else
    throw Error(source, "options feedback", "unknown feedback '" + feedback + "'");
  o.ml_weight = number("ml_weight");
  const auto reward = text("reward");
  if (reward == "paper")
    o.reward = RewardKind::paper;
  else if (reward == "envdrop")
    o.reward = RewardKind::envdrop;
  else
    throw Error(source, "options reward", "unknown reward '" + reward + "'");
  o.learning_rate = number("learning_rate");
  o.gradient_clip = number("gradient_clip");
  o.gamma = number("gamma");
  o.entropy_weight = number("entropy_weight");
  o.success_distance = number("success_distance");
  o.max_steps = static_cast<int>(integer("max_steps"));
  return o;
}

struct FollowerTrainer::State {
  Follower* follower;
  const graph::ScanSet* scans;
  const planners::ObservationSource* observations;
  std::vector<graph::Episode> train;
  TrainOptions options;
  std::unique_ptr<torch::optim::Adam> adam;
  std::mt19937_64 data_rng;
  std::vector<std::int64_t> order;  // shuffled episode indices of the current pass
  std::size_t position = 0;
  long long iteration = 0;

  std::vector<graph::Episode> next_batch() {
    std::vector<graph::Episode> batch;
    while (batch.size() < static_cast<std::size_t>(options.batch)) {
      if (position == order.size()) {  // new pass: Fisher-Yates with our own bounded draw
        order.resize(train.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::int64_t>(i);
        for (std::size_t i = order.size(); i > 1; --i)
          std::swap(order[i - 1], order[graph::uniform_below(data_rng, i)]);
        position = 0;
      }
      batch.push_back(train[static_cast<std::size_t>(order[position++])]);
    }
    return batch;
  }

  // Runs a recorded rollout; returns what the visitor saw, the follower's records stay in impl.records.
  std::vector<StepData> rollout(std::span<const graph::Episode> batch, planners::Choice choice,
                                std::uint64_t seed) {
    auto& impl = follower->impl();
    impl.recording = true;
    RolloutRecorder recorder(*scans, options);
    planners::Navigator nav(*scans, *follower,
                            {.choice = choice, .max_steps = options.max_steps, .seed = seed}, observations);
    try {
      nav.run(batch, &recorder);
    } catch (...) {
      impl.recording = false;
      throw;
    }
    impl.recording = false;
    return std::move(recorder.steps);
  }

  torch::Tensor imitation(const std::vector<StepData>& steps, std::size_t batch_size) {
    auto& records = follower->impl().records;
    torch::Tensor loss = torch::zeros({});
    for (std::size_t t = 0; t < steps.size(); ++t) {
      const auto target =
          torch::tensor(std::vector<std::int64_t>(steps[t].teachers.begin(), steps[t].teachers.end()));
      loss = loss + torch::nn::functional::cross_entropy(
                        records[t].logits, target,
                        torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kSum));
    }
    return loss / static_cast<double>(batch_size);
  }

  torch::Tensor a2c(const std::vector<StepData>& steps, std::size_t batch_size) {
    auto& impl = follower->impl();
    auto& records = impl.records;
    // Discounted returns per slot, backwards; an episode cut by the step limit bootstraps with 0.
    std::vector<std::vector<double>> returns(steps.size());
    std::vector<double> running(batch_size, 0.0);
    for (std::size_t t = steps.size(); t-- > 0;) {
      const auto slots = records[t].slots.accessor<std::int64_t, 1>();
      returns[t].resize(steps[t].rewards.size());
      for (std::size_t j = 0; j < steps[t].rewards.size(); ++j) {
        auto& r = running[static_cast<std::size_t>(slots[static_cast<std::int64_t>(j)])];
        r = steps[t].rewards[j] + options.gamma * r;
        returns[t][j] = r;
      }
    }
    torch::Tensor loss = torch::zeros({});
    double total = 0;
    for (std::size_t t = 0; t < steps.size(); ++t) {
      const auto& rec = records[t];
      const auto log_probs = torch::log_softmax(rec.logits, 1);
      const auto action =
          torch::tensor(std::vector<std::int64_t>(steps[t].actions.begin(), steps[t].actions.end()));
      const auto chosen = log_probs.gather(1, action.unsqueeze(1)).squeeze(1);
      const auto finite = log_probs.masked_fill(torch::isinf(log_probs), 0.0);
      const auto entropy = -(finite.exp() * finite).sum(1);
      const auto value = impl.value(rec.h);
      const auto ret = torch::tensor(returns[t], torch::kFloat);
      const auto advantage = (ret - value).detach();
      loss = loss + (-chosen * advantage).sum() + 0.5 * (ret - value).pow(2).sum() -
             options.entropy_weight * entropy.sum();
      total += static_cast<double>(steps[t].actions.size());
    }
    return loss / std::max(total, 1.0);
  }
};

FollowerTrainer::FollowerTrainer(Follower& follower, const graph::ScanSet& scans,
                                 const planners::ObservationSource& observations,
                                 std::vector<graph::Episode> train, TrainOptions options)
    : state_(std::make_unique<State>()) {
  if (train.empty()) throw Error("", "training set", "has no episodes");
  for (const auto& e : train)
    if (!e.has_goal()) throw Error(e.instr_id, "goal", "training needs episodes with goals");
  if (options.batch < 1) throw Error("", "batch", "must be positive");
  check_observations(scans, observations, train, "training set");
  if (observations.feature_size() != follower.config().feature_size)
    throw Error("", "observations",
                "feature size " + std::to_string(observations.feature_size()) +
                    " differs from the follower's " + std::to_string(follower.config().feature_size));
  auto& s = *state_;
  s.follower = &follower;
  s.scans = &scans;
  s.observations = &observations;
  s.train = std::move(train);
  s.options = options;
  s.data_rng.seed(options.seed);
  s.adam = std::make_unique<torch::optim::Adam>(follower.impl().net->parameters(),
                                                torch::optim::AdamOptions(options.learning_rate));
  torch::manual_seed(options.seed);
}

FollowerTrainer::~FollowerTrainer() = default;
long long FollowerTrainer::iteration() const noexcept { return state_->iteration; }
const TrainOptions& FollowerTrainer::options() const noexcept { return state_->options; }
Follower& FollowerTrainer::follower() noexcept { return *state_->follower; }
const graph::ScanSet& FollowerTrainer::scans() const noexcept { return *state_->scans; }
const planners::ObservationSource& FollowerTrainer::observations() const noexcept {
  return *state_->observations;
}

IterationLosses FollowerTrainer::step() {
  auto& s = *state_;
  auto& impl = s.follower->impl();
  const auto batch = s.next_batch();
  s.follower->set_training(true);
  IterationLosses out;
  torch::Tensor loss = torch::zeros({});
  if (s.options.feedback != Feedback::sample) {
    const auto steps = s.rollout(batch, planners::Choice::teacher, 0);
    const auto il = s.imitation(steps, batch.size());
    out.imitation = il.item<double>();
    loss = loss + il * (s.options.feedback == Feedback::teacher ? 1.0 : s.options.ml_weight);
  }
  if (s.options.feedback != Feedback::teacher) {
    const std::uint64_t seed =
        s.options.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(s.iteration);
    const auto steps = s.rollout(batch, planners::Choice::sample, seed);
    const auto rl = s.a2c(steps, batch.size());
    out.a2c = rl.item<double>();
    loss = loss + rl;
  }
  s.adam->zero_grad();
  loss.backward();
  for (auto* module : std::initializer_list<torch::nn::Module*>{
           impl.net->encoder.get(), impl.net->decoder.get(), impl.net->critic.get()})
    torch::nn::utils::clip_grad_norm_(module->parameters(), s.options.gradient_clip);
  s.adam->step();
  impl.records.clear();
  s.follower->set_training(false);
  out.total = loss.item<double>();
  ++s.iteration;
  return out;
}

double FollowerTrainer::imitation_loss(std::span<const graph::Episode> episodes) {
  auto& s = *state_;
  const bool was_training = s.follower->training();
  s.follower->set_training(false);
  const torch::NoGradGuard no_grad;
  const auto steps = s.rollout(episodes, planners::Choice::teacher, 0);
  const double loss = s.imitation(steps, episodes.size()).item<double>();
  s.follower->impl().records.clear();
  s.follower->set_training(was_training);
  return loss;
}

void FollowerTrainer::save_checkpoint(const std::filesystem::path& file) const {
  const auto& s = *state_;
  torch::serialize::OutputArchive archive;
  detail::write_follower(archive, s.follower->impl());
  torch::serialize::OutputArchive optimizer;
  s.adam->save(optimizer);
  archive.write("trainer/optimizer", optimizer);
  archive.write("trainer/options", c10::IValue(s.options.to_json()));
  archive.write("trainer/iteration", c10::IValue(static_cast<std::int64_t>(s.iteration)));
  std::ostringstream rng;
  rng << s.data_rng;
  archive.write("trainer/data_rng", c10::IValue(rng.str()));
  archive.write("trainer/order", torch::tensor(s.order, torch::kLong));
  archive.write("trainer/position", c10::IValue(static_cast<std::int64_t>(s.position)));
  auto generator = at::detail::getDefaultCPUGenerator();
  {
    std::lock_guard<std::mutex> lock(generator.mutex());
    archive.write("trainer/torch_rng", generator.get_state());
  }
  graph::write_text_file_atomic(file, detail::archive_bytes(archive));
}

void FollowerTrainer::load_checkpoint(const std::filesystem::path& file) {
  auto& s = *state_;
  const std::string path = file.string();
  torch::serialize::InputArchive archive;
  detail::read_archive(archive, graph::read_text_file(file), path);
  const auto stored = detail::read_follower_config(archive, path);
  const auto& mine = s.follower->config();
  if (stored.vocabulary != mine.vocabulary)
    throw Error(path, "vocabulary",
                "the checkpoint's vocabulary (" + std::to_string(stored.vocabulary.size()) +
                    " tokens) differs from this run's (" + std::to_string(mine.vocabulary.size()) +
                    " tokens)");
  if (stored.to_json() != mine.to_json())
    throw Error(
        path, "follower config",
        "the checkpoint holds a model of another size: " + stored.to_json() + " vs " + mine.to_json());
  if (stored.observations != mine.observations)
    throw Error(path, "observations",
                "the checkpoint was trained on other observations: " + stored.observations);
  const auto options = TrainOptions::from_json(detail::read_string(archive, "trainer/options", path), path);
  if (!(options == s.options))
    throw Error(path, "training options",
                "the checkpoint was trained with " + options.to_json() + ", not " + s.options.to_json());
  detail::read_parameters(archive, s.follower->impl().net, path);
  try {
    torch::serialize::InputArchive optimizer;
    archive.read("trainer/optimizer", optimizer);
    s.adam->load(optimizer);
    c10::IValue value;
    archive.read("trainer/iteration", value);
    s.iteration = value.toInt();
    archive.read("trainer/position", value);
    s.position = static_cast<std::size_t>(value.toInt());
    std::istringstream rng(detail::read_string(archive, "trainer/data_rng", path));
    rng >> s.data_rng;
    torch::Tensor order, generator_state;
    archive.read("trainer/order", order);
    s.order.assign(order.data_ptr<std::int64_t>(), order.data_ptr<std::int64_t>() + order.numel());
    archive.read("trainer/torch_rng", generator_state);
    auto generator = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(generator.mutex());
    generator.set_state(generator_state);
  } catch (const c10::Error& e) {
    throw Error(path, "trainer state", std::string("unreadable: ") + e.what_without_backtrace());
  }
  if (s.position > s.order.size()) throw Error(path, "trainer/position", "beyond the stored data order");
  for (auto i : s.order)
    if (i < 0 || static_cast<std::size_t>(i) >= s.train.size())
      throw Error(path, "trainer/order", "refers to episodes this training set does not have");
}

}  // namespace avln::policy
