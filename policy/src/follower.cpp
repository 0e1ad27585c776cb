#include <malloc.h>

#include <avln/detail/json.hpp>
#include <avln/graph/io.hpp>
#include <avln/policy/error.hpp>
#include <cmath>
#include <sstream>

#include "follower_net.hpp"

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
