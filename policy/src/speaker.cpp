// The speaker: its network, teacher-forced scoring, generation and its checkpoint.
#include <algorithm>
#include <avln/detail/json.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/speaker.hpp>
#include <cstring>
#include <limits>
#include <random>

#include "checkpoint.hpp"
#include "config_json.hpp"
#include "speaker_internal.hpp"

namespace avln::policy {
namespace {

constexpr const char* kKind = "speaker";

void check_config(const SpeakerConfig& c, const std::string& source = "") {
  auto bad = [&source](const std::string& item, const std::string& message) {
    throw Error(source, "speaker " + item, message);
  };
  if (c.vocabulary.size() < 5) bad("vocabulary", "needs <PAD>, <UNK>, <EOS>, a word and <BOS>");
  if (c.vocabulary.back() != "<BOS>") bad("vocabulary", "must end with <BOS>");
  if (c.observations.feature_size() != c.feature_size)
    bad("observations", "give " + std::to_string(c.observations.feature_size()) +
                            " columns, not feature_size " + std::to_string(c.feature_size));
  if (c.observations.angle_size != c.angle_size || c.feature_size <= c.angle_size)
    bad("angle_size", std::to_string(c.angle_size) + " does not match the observations");
  if (c.hidden < 2 || c.hidden % 2 != 0) bad("hidden", "must be a positive even number");
  if (c.word_embedding < 1) bad("word_embedding", "must be positive");
  if (c.max_instruction_length < 3) bad("max_instruction_length", "must be at least 3");
  if (!(c.dropout >= 0 && c.dropout < 1) || !(c.feature_dropout >= 0 && c.feature_dropout < 1))
    bad("dropout", "probabilities must be in [0, 1)");
}

std::shared_ptr<const graph::Vocabulary> vocabulary_of(const SpeakerConfig& c, const std::string& source) {
  std::vector<std::string> tokens(c.vocabulary.begin(), c.vocabulary.end() - 1);  // without <BOS>
  return std::make_shared<const graph::Vocabulary>(graph::Vocabulary::from_tokens(std::move(tokens), source));
}

}  // namespace

std::string SpeakerConfig::to_json() const {
  avln::detail::JsonWriter w;
  w.raw("{").key("feature_size").num(feature_size).raw(",").key("angle_size").num(angle_size).raw(",");
  w.key("word_embedding").num(word_embedding).raw(",").key("hidden").num(hidden).raw(",");
  w.key("dropout").num(dropout).raw(",").key("feature_dropout").num(feature_dropout).raw(",");
  w.key("max_instruction_length").num(max_instruction_length).raw("}");
  return w.take();
}

SpeakerConfig SpeakerConfig::from_json(const std::string& json, std::vector<std::string> vocabulary,
                                       ObservationSpec observations, const std::string& source) {
  const detail::ConfigJson j(json, source);
  SpeakerConfig c;
  c.vocabulary = std::move(vocabulary);
  c.observations = std::move(observations);
  c.feature_size = j.integer("feature_size");
  c.angle_size = j.integer("angle_size");
  c.word_embedding = j.integer("word_embedding");
  c.hidden = j.integer("hidden");
  c.dropout = j.number("dropout");
  c.feature_dropout = j.number("feature_dropout");
  c.max_instruction_length = j.integer("max_instruction_length");
  return c;
}

namespace detail {

SpeakerNetImpl::SpeakerNetImpl(const SpeakerConfig& c)
    : visual_size(c.feature_size - c.angle_size - c.observations.graph_size()),
      feature_dropout(c.feature_dropout) {
  const auto lstm = [](int in, int out, bool bidirectional) {
    return torch::nn::LSTM(torch::nn::LSTMOptions(in, out).bidirectional(bidirectional).batch_first(true));
  };
  action_lstm = register_module("encoder_action_lstm", lstm(c.feature_size, c.hidden / 2, true));
  view_att = register_module("encoder_view_att", SoftDotAttention(c.hidden, c.feature_size));
  view_lstm = register_module("encoder_view_lstm", lstm(c.hidden, c.hidden / 2, true));
  embedding = register_module(
      "decoder_embedding",
      torch::nn::Embedding(
          torch::nn::EmbeddingOptions(static_cast<std::int64_t>(c.vocabulary.size()), c.word_embedding)
              .padding_idx(0)));
  decoder_lstm = register_module("decoder_lstm", lstm(c.word_embedding, c.hidden, false));
  route_att = register_module("decoder_route_att", SoftDotAttention(c.hidden, c.hidden));
  projection = register_module("decoder_projection",
                               torch::nn::Linear(c.hidden, static_cast<std::int64_t>(c.vocabulary.size())));
  drop = register_module("drop", torch::nn::Dropout(c.dropout));
}

namespace {

torch::Tensor bilstm(torch::nn::LSTM& lstm, const torch::Tensor& input, const torch::Tensor& lengths) {
  auto packed = torch::nn::utils::rnn::pack_padded_sequence(input, lengths, true, false);
  auto output = std::get<0>(lstm->forward_with_packed_input(packed));
  return std::get<0>(torch::nn::utils::rnn::pad_packed_sequence(output, true, 0.0, input.size(1)));
}

}  // namespace

EncodedRoutes SpeakerNetImpl::encode(const RouteBatch& routes) {
  const auto b = routes.actions.size(0), s = routes.actions.size(1), f = routes.actions.size(2);
  const auto actions = drop_visual_columns(routes.actions, visual_size, feature_dropout, is_training());
  const auto panoramas = drop_visual_columns(routes.panoramas, visual_size, feature_dropout, is_training());
  const auto ctx1 = drop(bilstm(action_lstm, actions, routes.lengths));
  const auto h = ctx1.size(2);
  const auto views = view_att(ctx1.reshape({b * s, h}), panoramas.reshape({b * s, graph::kViewCount, f}),
                              torch::Tensor(), true)
                         .first;
  const auto ctx = drop(bilstm(view_lstm, drop(views.reshape({b, s, h})), routes.lengths));
  const auto positions = torch::arange(s, torch::kLong).unsqueeze(0);
  return {ctx, positions.ge(routes.lengths.unsqueeze(1))};
}

torch::Tensor SpeakerNetImpl::decode(const EncodedRoutes& routes, const torch::Tensor& tokens,
                                     std::tuple<torch::Tensor, torch::Tensor>* state) {
  const auto embeds = drop(embedding(tokens));
  auto [h, next] = state ? decoder_lstm(embeds, *state) : decoder_lstm(embeds);
  if (state) *state = next;
  const auto query = drop(h);  // B x L x H
  // Soft-dot attention of every position over the encoded route.
  auto scores = torch::bmm(route_att->linear_in(query), routes.ctx.transpose(1, 2));  // B x L x S
  scores = scores.masked_fill(routes.mask.unsqueeze(1), -std::numeric_limits<float>::infinity());
  const auto attended = torch::bmm(torch::softmax(scores, 2), routes.ctx);
  const auto tilde = torch::tanh(route_att->linear_out(torch::cat({attended, query}, 2)));
  return projection(drop(tilde));
}

torch::Tensor SpeakerNetImpl::teacher_logits(const RouteBatch& routes, const torch::Tensor& tokens) {
  const auto encoded = encode(routes);
  return decode(encoded, tokens.narrow(1, 0, tokens.size(1) - 1), nullptr);
}

RouteBatch route_batch(std::span<const planners::RouteObservation> routes, int feature_size) {
  std::int64_t width = 1;
  std::vector<std::int64_t> lengths;
  for (std::size_t i = 0; i < routes.size(); ++i) {
    const auto& r = routes[i];
    if (r.steps() == 0) throw Error("", "route " + std::to_string(i), "has no step");
    if (r.actions.cols() != feature_size || r.panoramas.cols() != feature_size ||
        r.panoramas.rows() != graph::kViewCount * r.actions.rows())
      throw Error("", "route " + std::to_string(i),
                  "rows of " + std::to_string(r.actions.cols()) + " columns (" +
                      std::to_string(r.panoramas.rows()) + " panorama rows for " + std::to_string(r.steps()) +
                      " steps), the speaker expects " + std::to_string(feature_size) + " and 36 per step");
    lengths.push_back(static_cast<std::int64_t>(r.steps()));
    width = std::max(width, lengths.back());
  }
  const auto b = static_cast<std::int64_t>(routes.size());
  RouteBatch out{torch::zeros({b, width, feature_size}),
                 torch::zeros({b, width, graph::kViewCount, feature_size}),
                 torch::tensor(lengths, torch::kLong)};
  for (std::int64_t i = 0; i < b; ++i) {
    const auto& r = routes[static_cast<std::size_t>(i)];
    std::memcpy(out.actions[i].data_ptr<float>(), r.actions.data(), sizeof(float) * r.actions.size());
    std::memcpy(out.panoramas[i].data_ptr<float>(), r.panoramas.data(), sizeof(float) * r.panoramas.size());
  }
  return out;
}

torch::Tensor token_batch(std::span<const std::vector<std::int64_t>> tokens, std::int64_t vocabulary_size,
                          std::int64_t bos) {
  std::int64_t width = 2;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const auto& t = tokens[i];
    if (t.empty() || t.front() != bos)
      throw Error("", "instruction " + std::to_string(i), "does not start with <BOS>");
    for (const auto id : t)
      if (id < 0 || id >= vocabulary_size)
        throw Error("", "instruction " + std::to_string(i),
                    "token " + std::to_string(id) + " outside the speaker's vocabulary of " +
                        std::to_string(vocabulary_size) + " tokens");
    width = std::max<std::int64_t>(width, static_cast<std::int64_t>(t.size()));
  }
  auto out = torch::zeros({static_cast<std::int64_t>(tokens.size()), width}, torch::kLong);
  auto a = out.accessor<std::int64_t, 2>();
  for (std::size_t i = 0; i < tokens.size(); ++i)
    for (std::size_t k = 0; k < tokens[i].size(); ++k)
      a[static_cast<std::int64_t>(i)][static_cast<std::int64_t>(k)] = tokens[i][k];
  return out;
}

SpeakerNet& speaker_net(Speaker& speaker) { return SpeakerAccess::impl(speaker).net; }

std::uint64_t parameter_fingerprint(const Speaker& speaker) {
  const auto& impl = SpeakerAccess::impl(speaker);
  std::uint64_t hash = 0xcbf29ce484222325ull;
  const auto add = [&hash](const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 0x100000001b3ull;
  };
  std::string text = impl.config.to_json();
  for (const auto& token : impl.config.vocabulary) text += "\n" + token;
  add(text.data(), text.size());
  for (const auto& p : impl.net->named_parameters()) {
    add(p.key().data(), p.key().size());
    const auto values = p.value().detach().contiguous();
    add(values.data_ptr(), static_cast<std::size_t>(values.numel()) * values.element_size());
  }
  return hash;
}

void write_speaker(CheckpointWriter& w, const Speaker& speaker) {
  const auto& impl = SpeakerAccess::impl(speaker);
  w.string("speaker/config", impl.config.to_json());
  w.tokens("speaker/vocabulary", impl.config.vocabulary);
  w.modules({{"speaker", impl.net.ptr()}});
}

SpeakerConfig read_speaker_config(CheckpointReader& r) {
  auto config = SpeakerConfig::from_json(r.string("speaker/config"), r.tokens("speaker/vocabulary"),
                                         r.observations(), r.file());
  check_config(config, r.file());
  return config;
}

}  // namespace detail

Speaker::Speaker(SpeakerConfig config, std::uint64_t seed) : impl_(std::make_unique<Impl>()) {
  check_config(config);
  impl_->vocabulary = vocabulary_of(config, "speaker vocabulary");
  impl_->config = std::move(config);
  impl_->net = detail::with_seeded_global_generator(seed, [&] { return detail::SpeakerNet(impl_->config); });
  impl_->net->eval();
}

Speaker::~Speaker() = default;
Speaker::Speaker(Speaker&&) noexcept = default;
Speaker& Speaker::operator=(Speaker&&) noexcept = default;

const SpeakerConfig& Speaker::config() const noexcept { return impl_->config; }
const graph::Vocabulary& Speaker::vocabulary() const noexcept { return *impl_->vocabulary; }
void Speaker::set_training(bool training) { impl_->net->train(training); }
bool Speaker::training() const noexcept { return impl_->net->is_training(); }

std::size_t Speaker::parameter_count() const {
  std::size_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += static_cast<std::size_t>(p.numel());
  return n;
}

std::vector<std::int64_t> Speaker::encode(const std::string& instruction) const {
  const auto ids =
      impl_->vocabulary->encode(instruction, static_cast<std::size_t>(impl_->config.max_instruction_length));
  if (!ids) return {};
  std::vector<std::int64_t> out;
  for (const auto id : *ids) {
    if (id == graph::Vocabulary::kPad) break;
    out.push_back(id);
  }
  return out;
}

std::string Speaker::decode(std::span<const std::int64_t> words) const {
  std::string out;
  for (const auto id : words) {
    if (!out.empty()) out += ' ';
    out += impl_->vocabulary->token(static_cast<int>(id));
  }
  return out;
}

std::vector<std::vector<double>> Speaker::token_log_probs(std::span<const planners::RouteObservation> routes,
                                                          std::span<const std::vector<std::int64_t>> tokens) {
  auto& m = *impl_;
  if (routes.size() != tokens.size())
    throw Error(
        "", "speaker",
        std::to_string(routes.size()) + " routes but " + std::to_string(tokens.size()) + " instructions");
  if (routes.empty()) return {};
  const auto batch = detail::route_batch(routes, m.config.feature_size);
  const auto ids =
      detail::token_batch(tokens, static_cast<std::int64_t>(m.config.vocabulary.size()), m.vocabulary->bos());
  const torch::NoGradGuard no_grad;
  const auto log_probs = torch::log_softmax(m.net->teacher_logits(batch, ids), 2);
  const auto targets = ids.narrow(1, 1, ids.size(1) - 1);
  const auto picked = log_probs.gather(2, targets.unsqueeze(2)).squeeze(2).contiguous();
  std::vector<std::vector<double>> out(tokens.size());
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const auto row = picked[static_cast<std::int64_t>(i)];
    const float* p = row.data_ptr<float>();
    for (std::size_t k = 1; k < tokens[i].size(); ++k) {
      out[i].push_back(p[k - 1]);
      if (tokens[i][k] == graph::Vocabulary::kEos) break;
    }
  }
  return out;
}

std::vector<std::vector<std::int64_t>> Speaker::generate(std::span<const planners::RouteObservation> routes,
                                                         const GenerateOptions& options,
                                                         std::span<const std::string> keys) {
  auto& m = *impl_;
  if (options.sample && keys.size() != routes.size())
    throw Error("", "speaker", "sampling needs one key per route");
  if (routes.empty()) return {};
  const int max_length = options.max_length > 0 ? options.max_length : m.config.max_instruction_length - 2;
  const auto b = static_cast<std::int64_t>(routes.size());
  const torch::NoGradGuard no_grad;
  auto batch = detail::route_batch(routes, m.config.feature_size);
  if (!options.visual_mask.empty()) {
    const auto visual = m.net->visual_size;
    if (static_cast<std::int64_t>(options.visual_mask.size()) != visual)
      throw Error("", "speaker",
                  "a visual mask of " + std::to_string(options.visual_mask.size()) + " entries for " +
                      std::to_string(visual) + " visual columns");
    const auto mask = torch::tensor(options.visual_mask, torch::kFloat);
    const auto scale = torch::cat({mask, torch::ones({m.config.feature_size - visual})});
    batch.actions.mul_(scale);
    batch.panoramas.mul_(scale);
  }
  const auto encoded = m.net->encode(batch);
  const auto hidden = m.config.hidden;
  std::tuple<torch::Tensor, torch::Tensor> state{torch::zeros({1, b, hidden}), torch::zeros({1, b, hidden})};
  auto previous = torch::full({b, 1}, m.vocabulary->bos(), torch::kLong);
  std::vector<std::mt19937_64> streams;
  if (options.sample)
    for (const auto& key : keys) streams.emplace_back(planners::keyed_seed(options.seed, key));
  std::vector<std::vector<std::int64_t>> out(routes.size());
  std::vector<bool> ended(routes.size(), false);
  for (int step = 0; step < max_length; ++step) {
    auto logits = m.net->decode(encoded, previous, &state).squeeze(1);  // B x V
    for (const int banned : {graph::Vocabulary::kUnk, graph::Vocabulary::kPad, m.vocabulary->bos()})
      logits.select(1, banned).fill_(-std::numeric_limits<float>::infinity());
    if (step < options.min_length)
      logits.select(1, graph::Vocabulary::kEos).fill_(-std::numeric_limits<float>::infinity());
    std::vector<std::int64_t> chosen(routes.size(), graph::Vocabulary::kEos);
    if (options.sample) {
      const auto rows = logits.contiguous();
      for (std::int64_t i = 0; i < b; ++i)
        chosen[static_cast<std::size_t>(i)] = planners::sample_action(
            Eigen::Map<const planners::Logits>(rows[i].data_ptr<float>(), rows.size(1)),
            streams[static_cast<std::size_t>(i)]);
    } else {
      const auto best = logits.argmax(1).contiguous();
      for (std::int64_t i = 0; i < b; ++i) chosen[static_cast<std::size_t>(i)] = best[i].item<std::int64_t>();
    }
    bool all = true;
    for (std::size_t i = 0; i < routes.size(); ++i) {
      if (ended[i]) continue;
      if (chosen[i] == graph::Vocabulary::kEos)
        ended[i] = true;
      else
        out[i].push_back(chosen[i]);
      all = all && ended[i];
    }
    if (all) break;
    previous = torch::tensor(chosen, torch::kLong).unsqueeze(1);
  }
  return out;
}

void Speaker::save(const std::filesystem::path& file) const {
  detail::CheckpointWriter w(kKind, impl_->config.observations);
  detail::write_speaker(w, *this);
  w.save(file);
}

Speaker Speaker::load(const std::filesystem::path& file) {
  detail::CheckpointReader r(file, kKind);
  Speaker speaker(detail::read_speaker_config(r), 0);
  r.modules({{"speaker", speaker.impl_->net.ptr()}});
  return speaker;
}

}  // namespace avln::policy
