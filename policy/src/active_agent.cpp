// The active agent: the follower's decoder step as its scorer, the paper's explorer (where, explore,
// fold) over per-slot navigation state, reorder, and its checkpoint.
#include <avln/detail/json.hpp>
#include <avln/policy/active_agent.hpp>
#include <avln/policy/error.hpp>
#include <cstring>
#include <limits>

#include "active_internal.hpp"
#include "checkpoint.hpp"

namespace avln::policy {
namespace detail {

ExplorerNetImpl::ExplorerNetImpl(const FollowerConfig& f, const ExplorerConfig& e) : kind(e.kind) {
  // The knowledge residual changes the visual columns only (not the angle and graph ones).
  const int h = f.hidden, features = f.feature_size, k = e.knowledge,
            visual = f.feature_size - f.angle_size - f.observations.graph_size();
  auto linear = [](int in, int out) {
    return torch::nn::Linear(torch::nn::LinearOptions(in, out).bias(false));
  };
  if (kind == ExplorerKind::paper) {
    where_attention = register_module("where_attention", SoftDotAttention(h, features));
    where_query = register_module("where_query", linear(features + h, features));
    history_attention = register_module("history_attention", SoftDotAttention(h, features));
    explorer = register_module("explorer", torch::nn::LSTMCell(h + 2 * features, h));
    knowledge_attention = register_module("knowledge_attention", SoftDotAttention(h, features));
    knowledge = register_module("knowledge", torch::nn::LSTMCell(features, k));
    step_query = register_module("step_query", linear(k + h, features));
    residual = register_module("residual", linear(k, visual));
  } else {
    decoder = register_module("decoder", AttentionDecoder(decoder_options(f)));
    knowledge_mlp = register_module(
        "knowledge_mlp",
        torch::nn::Sequential(torch::nn::Linear(h, k),
                              torch::nn::LeakyReLU(torch::nn::LeakyReLUOptions().negative_slope(0.1)),
                              linear(k, visual)));
  }
  critic = register_module(
      "critic", torch::nn::Sequential(torch::nn::Linear(h, h), torch::nn::ReLU(), torch::nn::Linear(h, 1)));
}

torch::Tensor ExplorerNetImpl::knowledge_residual(const torch::Tensor& state) {
  return kind == ExplorerKind::paper ? residual(state) : knowledge_mlp->forward(state);
}

const ActiveAgent::Impl& ActiveAccess::impl(const ActiveAgent& agent) { return *agent.impl_; }
Follower& ActiveAccess::follower(ActiveAgent& agent) { return agent.impl_->follower; }
ExplorerNet& ActiveAccess::explorer(ActiveAgent& agent) { return agent.impl_->net; }
void ActiveAccess::attach(ActiveAgent& agent, ActiveRecorder* recorder) { agent.impl_->recorder = recorder; }

ActiveRecordingScope::ActiveRecordingScope(ActiveAgent& agent, ActiveRecorder& recorder, bool training)
    : agent_(agent), recorder_(recorder), was_training_(agent.training()) {
  recorder_.clear();
  ActiveAccess::attach(agent_, &recorder_);
  agent_.set_training(training);
}

ActiveRecordingScope::~ActiveRecordingScope() {
  ActiveAccess::attach(agent_, nullptr);
  recorder_.clear();
  agent_.set_training(was_training_);
}

}  // namespace detail

namespace {

constexpr const char* kKind = "active";
constexpr float kMasked = -std::numeric_limits<float>::infinity();

void check_config(const ExplorerConfig& c, const std::string& source = "") {
  if (c.knowledge < 1) throw Error(source, "explorer knowledge", "must be positive");
}

Error slot_error(std::size_t slot, const std::string& message) {
  return Error("", "slot " + std::to_string(slot), message);
}

// The slot's state for this navigation step; throws for a slot that was not scored.
detail::ActiveSlot& scored_slot(ActiveAgent::Impl& m, std::size_t slot) {
  if (slot >= m.slots.size() || !m.slots[slot].scored)
    throw slot_error(slot, "not scored in this batch (" + std::to_string(m.slots.size()) + " slots)");
  return m.slots[slot];
}

// The candidate rows of an observation as a (K + 1) x F tensor; throws for another shape.
torch::Tensor candidate_rows(const planners::StepObservation& obs, std::int64_t feature_size) {
  const auto rows = static_cast<std::int64_t>(obs.stop_action()) + 1;
  if (obs.candidate_features.rows() != rows || obs.candidate_features.cols() != feature_size)
    throw Error("", obs.episode ? "instr_id " + obs.episode->instr_id : "episode",
                "observation " + obs.scan->viewpoint_id(obs.viewpoint) + ": candidate features of shape " +
                    std::to_string(obs.candidate_features.rows()) + "x" +
                    std::to_string(obs.candidate_features.cols()) + ", the explorer expects " +
                    std::to_string(rows) + "x" + std::to_string(feature_size));
  auto out = torch::empty({rows, feature_size});
  std::memcpy(out.data_ptr<float>(), obs.candidate_features.data(), sizeof(float) * rows * feature_size);
  return out;
}

std::vector<graph::VertexId> viewpoints_of(const std::vector<graph::Candidate>& candidates) {
  std::vector<graph::VertexId> out;
  out.reserve(candidates.size());
  for (const auto& c : candidates) out.push_back(c.viewpoint);
  return out;
}

// Rows of (K_j + 1) x F stacked into A x C x F (zeros beyond), with the padding mask (A x C) and the
// attention mask (padding and the STOP row, unless the STOP row is the only one).
struct Stacked {
  torch::Tensor rows, padding, attention;
};

Stacked stack_rows(const std::vector<torch::Tensor>& rows) {
  std::int64_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.size(0));
  std::vector<torch::Tensor> padded;
  const auto n = static_cast<std::int64_t>(rows.size());
  auto padding = torch::zeros({n, width}, torch::kBool);
  auto attention = torch::zeros({n, width}, torch::kBool);
  auto pad = padding.accessor<bool, 2>();
  auto att = attention.accessor<bool, 2>();
  for (std::int64_t j = 0; j < n; ++j) {
    const auto size = rows[static_cast<std::size_t>(j)].size(0);
    padded.push_back(torch::constant_pad_nd(rows[static_cast<std::size_t>(j)], {0, 0, 0, width - size}));
    for (std::int64_t k = size; k < width; ++k) pad[j][k] = att[j][k] = true;
    if (size > 1) att[j][size - 1] = true;
  }
  return {torch::stack(padded), padding, attention};
}

// Row j of `logits` (its first sizes[j] entries) as out[j].
void copy_rows(const torch::Tensor& logits, const std::vector<std::int64_t>& sizes,
               std::vector<planners::Logits>& out) {
  const auto values = logits.detach().contiguous();
  out.resize(sizes.size());
  for (std::size_t j = 0; j < sizes.size(); ++j)
    out[j] =
        Eigen::Map<const planners::Logits>(values[static_cast<std::int64_t>(j)].data_ptr<float>(), sizes[j]);
}

void clear_exploration(detail::ActiveSlot& s) {
  s.direction = -1;
  s.steps = 0;
  s.h_ep = s.c_ep = s.h_kw = s.c_kw = s.history = s.action = torch::Tensor();
  s.history_viewpoints.clear();
}

// The released explorer's step at the navigation viewpoint: its decoder from the navigation state
// before this step on this step's inputs, with the candidates `candidates` (A x C x F); keeps the
// resulting state as the slots' where-state.
detail::DecoderStep released_where(ActiveAgent::Impl& m, const std::vector<std::size_t>& slots,
                                   const torch::Tensor& candidates) {
  std::vector<torch::Tensor> heading, panorama, h, c, ctx, mask;
  for (const auto slot : slots) {
    const auto& s = m.slots[slot];
    heading.push_back(s.heading);
    panorama.push_back(s.panorama);
    h.push_back(s.before_h);
    c.push_back(s.before_c);
    ctx.push_back(s.ctx);
    mask.push_back(s.lang_mask);
  }
  auto step = m.net->decoder(torch::stack(heading), torch::stack(panorama), candidates, torch::stack(h),
                             torch::stack(c), torch::stack(ctx), torch::stack(mask));
  for (std::size_t j = 0; j < slots.size(); ++j) {
    auto& s = m.slots[slots[j]];
    s.where_h = step.h_tilde[static_cast<std::int64_t>(j)];
    s.where_c = step.c[static_cast<std::int64_t>(j)];
  }
  return step;
}

// Directions starting: the released explorer continues from the slot's where-state, computed here
// when no where() call made it this round (the scripted gates).
void released_start(ActiveAgent::Impl& m, const std::vector<std::size_t>& starting) {
  std::vector<std::size_t> missing;
  std::vector<torch::Tensor> features;
  for (const auto slot : starting)
    if (!m.slots[slot].where_h.defined()) {
      missing.push_back(slot);
      features.push_back(m.slots[slot].features);
    }
  if (!missing.empty()) released_where(m, missing, stack_rows(features).rows);
  for (const auto slot : starting) {
    auto& s = m.slots[slot];
    s.h_ep = s.where_h;
    s.c_ep = s.where_c;
  }
}

// One paper explorer step for the slots (their state updated); the logits over `observed` and h^ep.
std::pair<torch::Tensor, torch::Tensor> paper_step(ActiveAgent::Impl& m,
                                                   const std::vector<std::size_t>& slots,
                                                   const std::vector<torch::Tensor>& observed) {
  std::vector<torch::Tensor> h_ep, c_ep, h_kw, c_kw, h_nv, actions, history;
  for (const auto slot : slots) {
    const auto& s = m.slots[slot];
    h_ep.push_back(s.h_ep);
    c_ep.push_back(s.c_ep);
    h_kw.push_back(s.h_kw);
    c_kw.push_back(s.c_kw);
    h_nv.push_back(s.h_nv);
    actions.push_back(s.action);
    history.push_back(s.history);
  }
  auto& net = *m.net;
  const auto previous = stack_rows(history);
  const auto state = torch::stack(h_ep);
  const auto x = net.history_attention(state, previous.rows, previous.attention, false).second;
  const auto [h, c] = net.explorer(torch::cat({torch::stack(h_nv), x, torch::stack(actions)}, 1),
                                   std::make_tuple(state, torch::stack(c_ep)));
  const auto y = stack_rows(observed);
  const auto gathered = net.knowledge_attention(h, y.rows, y.attention, false).second;
  const auto [k, kc] = net.knowledge(gathered, std::make_tuple(torch::stack(h_kw), torch::stack(c_kw)));
  const auto query = net.step_query(torch::cat({k, h}, 1));
  const auto out = torch::bmm(y.rows, query.unsqueeze(2)).squeeze(2).masked_fill(y.padding, kMasked);
  for (std::size_t j = 0; j < slots.size(); ++j) {
    const auto row = static_cast<std::int64_t>(j);
    auto& s = m.slots[slots[j]];
    s.h_ep = h[row];
    s.c_ep = c[row];
    s.h_kw = k[row];
    s.c_kw = kc[row];
  }
  return {out, h};
}

// One released explorer step: its decoder on the exploration viewpoints' inputs, continuing from its
// own state; the logits and the LSTM output (critic input).
std::pair<torch::Tensor, torch::Tensor> released_step(ActiveAgent::Impl& m,
                                                      const std::vector<std::size_t>& slots,
                                                      std::span<const planners::ExplorationQuery> queries,
                                                      const std::vector<torch::Tensor>& observed) {
  const std::int64_t f = m.follower.config().feature_size;
  std::vector<double> headings, elevations;
  std::vector<torch::Tensor> panorama, h, c, ctx, mask;
  for (std::size_t j = 0; j < slots.size(); ++j) {
    const auto& obs = queries[j].observation;
    const auto& s = m.slots[slots[j]];
    if (obs.panorama.rows() != graph::kViewCount || obs.panorama.cols() != f)
      throw slot_error(slots[j], "exploration panorama of shape " + std::to_string(obs.panorama.rows()) +
                                     "x" + std::to_string(obs.panorama.cols()) +
                                     ", the explorer expects 36x" + std::to_string(f));
    headings.push_back(obs.heading);
    elevations.push_back(obs.elevation);
    auto rows = torch::empty({graph::kViewCount, f});
    std::memcpy(rows.data_ptr<float>(), obs.panorama.data(), sizeof(float) * graph::kViewCount * f);
    panorama.push_back(rows);
    h.push_back(s.h_ep);
    c.push_back(s.c_ep);
    ctx.push_back(s.ctx);
    mask.push_back(s.lang_mask);
  }
  const auto y = stack_rows(observed);
  const auto step = m.net->decoder(
      detail::angle_features(headings, elevations, m.follower.config().angle_size), torch::stack(panorama),
      y.rows, torch::stack(h), torch::stack(c), torch::stack(ctx), torch::stack(mask));
  for (std::size_t j = 0; j < slots.size(); ++j) {
    auto& s = m.slots[slots[j]];
    s.h_ep = step.h_tilde[static_cast<std::int64_t>(j)];
    s.c_ep = step.c[static_cast<std::int64_t>(j)];
  }
  return {step.logits.masked_fill(y.padding, kMasked), step.h};
}

}  // namespace

std::string ExplorerConfig::to_json() const {
  avln::detail::JsonWriter w;
  w.raw("{").key("kind").str(enum_name(kind)).raw(",").key("knowledge").num(knowledge).raw("}");
  return w.take();
}

ExplorerConfig ExplorerConfig::from_json(const std::string& json, const std::string& source) {
  simdjson::dom::parser parser;
  const auto obj = avln::detail::object<Error>(avln::detail::parse_json<Error>(parser, json, source), source,
                                               "explorer config");
  ExplorerConfig c;
  // Without "kind": the paper's explorer (the configs written before the released one existed).
  if (avln::detail::has_field(obj, "kind")) {
    const auto kind = avln::detail::string<Error>(
        avln::detail::field<Error>(obj, "kind", source, "explorer config"), source, "explorer config kind");
    const auto parsed = parse_enum<ExplorerKind>(kind);
    if (!parsed)
      throw Error(source, "explorer config kind",
                  "unknown '" + kind + "' (expected " + enum_choices<ExplorerKind>() + ")");
    c.kind = *parsed;
  }
  c.knowledge = static_cast<int>(
      avln::detail::integer<Error>(avln::detail::field<Error>(obj, "knowledge", source, "explorer config"),
                                   source, "explorer config knowledge"));
  return c;
}

ActiveAgent::ActiveAgent(Follower follower, ExplorerConfig explorer, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(Impl{std::move(follower), explorer, nullptr, nullptr, {}})) {
  check_config(explorer);
  const auto& f = impl_->follower.config();
  // The explorer reads raw feature rows as its own; tied words are not wired into it yet.
  if (f.observations.view_encoding != ViewEncoding::bag)
    throw Error("", "follower observations",
                "the active agent needs the bag view encoding (this follower has " +
                    std::string(enum_name(f.observations.view_encoding)) + ")");
  impl_->net = detail::with_seeded_global_generator(seed, [&] { return detail::ExplorerNet(f, explorer); });
  if (explorer.kind == ExplorerKind::released) {  // the released explorer starts as the follower's decoder
    const torch::NoGradGuard no_grad;
    const auto source = detail::FollowerAccess::net(impl_->follower)->decoder->named_parameters();
    for (auto& p : impl_->net->decoder->named_parameters()) p.value().copy_(source[p.key()]);
  }
  impl_->net->train(impl_->follower.training());
}

ActiveAgent ActiveAgent::from_follower(const std::filesystem::path& follower_checkpoint,
                                       InstructionEncoder encode, ExplorerConfig explorer,
                                       std::uint64_t seed) {
  return ActiveAgent(Follower::load(follower_checkpoint, std::move(encode)), explorer, seed);
}

ActiveAgent::~ActiveAgent() = default;
ActiveAgent::ActiveAgent(ActiveAgent&&) noexcept = default;
ActiveAgent& ActiveAgent::operator=(ActiveAgent&&) noexcept = default;

const FollowerConfig& ActiveAgent::follower_config() const noexcept { return impl_->follower.config(); }
const ExplorerConfig& ActiveAgent::explorer_config() const noexcept { return impl_->config; }

void ActiveAgent::set_training(bool training) {
  impl_->follower.set_training(training);
  impl_->net->train(training);
}

bool ActiveAgent::training() const noexcept { return impl_->follower.training(); }

std::size_t ActiveAgent::parameter_count() const {
  std::size_t n = impl_->follower.parameter_count();
  for (const auto& p : impl_->net->parameters()) n += static_cast<std::size_t>(p.numel());
  return n;
}

void ActiveAgent::begin(std::span<const graph::Episode> episodes) {
  auto& m = *impl_;
  detail::begin_batch(detail::FollowerAccess::state(m.follower), episodes, m.keep_graph());
  m.slots.assign(episodes.size(), {});
  if (m.recorder) m.recorder->clear();
}

void ActiveAgent::end() {
  impl_->follower.end();
  impl_->slots.clear();
}

void ActiveAgent::begin_exploration(std::span<const graph::Episode> episodes) {
  if (episodes.size() != impl_->slots.size())
    throw Error("", "explorer",
                "begin() with " + std::to_string(episodes.size()) + " episodes, the navigation batch has " +
                    std::to_string(impl_->slots.size()));
}

void ActiveAgent::end_exploration() {
  for (auto& s : impl_->slots) clear_exploration(s);
}

void ActiveAgent::score(std::span<const planners::StepObservation> observations,
                        std::vector<planners::Logits>& logits) {
  auto& m = *impl_;
  const auto step =
      detail::score_step(detail::FollowerAccess::state(m.follower), observations, m.keep_graph());
  detail::copy_logits(step.logits, observations, logits);
  const torch::AutoGradMode grad_mode(m.keep_graph());
  const std::int64_t f = m.follower.config().feature_size;
  detail::NavigationRecord record;
  for (std::size_t j = 0; j < observations.size(); ++j) {
    const auto& obs = observations[j];
    const auto row = static_cast<std::int64_t>(j);
    const std::int64_t size = obs.stop_action() + 1;
    auto& s = m.slots[obs.slot];
    clear_exploration(s);
    s.h_nv = step.h_tilde[row];
    s.query = step.query[row];
    s.features = candidate_rows(obs, f);
    s.seen = step.candidates[row].narrow(0, 0, size);
    s.logits = step.logits[row].narrow(0, 0, size);
    s.viewpoints = viewpoints_of(*obs.candidates);
    s.folded.assign(obs.candidates->size(), false);
    s.scored = true;
    if (m.config.kind == ExplorerKind::released) {
      s.before_h = step.h_tilde_before[row];
      s.before_c = step.c_before[row];
      s.heading = step.action[row];
      s.panorama = step.panorama[row];
      s.ctx = step.ctx[row];
      s.lang_mask = step.lang_mask[row];
      s.where_h = s.where_c = torch::Tensor();
    }
    if (m.recorder) {
      s.record = m.recorder->navigation.size();
      s.row = j;
      record.slots.push_back(obs.slot);
      record.logits.push_back(s.logits);
    }
  }
  if (m.recorder) {
    record.h = step.h;
    m.recorder->navigation.push_back(std::move(record));
  }
}

void ActiveAgent::reorder(std::span<const std::size_t> parents) {
  auto& m = *impl_;
  if (m.recorder) throw Error("", "active agent", "reorder() while a trainer records its steps");
  m.follower.reorder(parents);  // checks the parents
  std::vector<detail::ActiveSlot> slots;
  slots.reserve(parents.size());
  for (const auto p : parents) slots.push_back(m.slots[p]);
  m.slots = std::move(slots);
}

void ActiveAgent::where(std::span<const planners::DirectionQuery> queries,
                        std::vector<planners::Logits>& logits) {
  auto& m = *impl_;
  const torch::AutoGradMode grad_mode(m.keep_graph());
  std::vector<torch::Tensor> features, states;
  std::vector<std::int64_t> sizes;
  std::vector<std::size_t> slots;
  for (const auto& q : queries) {
    auto& s = scored_slot(m, q.navigation->slot);
    if (q.navigation->stop_action() != static_cast<int>(s.viewpoints.size()))
      throw slot_error(q.navigation->slot, "where() with " + std::to_string(q.navigation->stop_action()) +
                                               " candidates, the scored step has " +
                                               std::to_string(s.viewpoints.size()));
    features.push_back(s.features);
    states.push_back(s.h_nv);
    sizes.push_back(s.features.size(0));
    slots.push_back(q.navigation->slot);
  }
  if (queries.empty()) {
    logits.clear();
    return;
  }
  const auto v = stack_rows(features);
  torch::Tensor out, h;
  if (m.config.kind == ExplorerKind::paper) {
    h = torch::stack(states);
    const auto summary = m.net->where_attention(h, v.rows, v.attention, false).second;
    const auto query = m.net->where_query(torch::cat({summary, h}, 1));
    out = torch::bmm(v.rows, query.unsqueeze(2)).squeeze(2).masked_fill(v.padding, kMasked);
  } else {
    const auto step = released_where(m, slots, v.rows);
    out = step.logits.masked_fill(v.padding, kMasked);
    h = step.h;
  }
  copy_rows(out, sizes, logits);
  if (m.recorder) {
    auto explored = v.padding.clone();
    auto e = explored.accessor<bool, 2>();
    for (std::size_t j = 0; j < queries.size(); ++j)
      for (std::size_t k = 0; k < queries[j].explored->size(); ++k)
        if ((*queries[j].explored)[k]) e[static_cast<std::int64_t>(j)][static_cast<std::int64_t>(k)] = true;
    m.recorder->where.push_back({std::move(slots), out.masked_fill(explored, kMasked), h});
  }
}

void ActiveAgent::explore(std::span<const planners::ExplorationQuery> queries,
                          std::vector<planners::Logits>& logits) {
  auto& m = *impl_;
  const torch::AutoGradMode grad_mode(m.keep_graph());
  const std::int64_t f = m.follower.config().feature_size;
  std::vector<torch::Tensor> observed;
  std::vector<std::int64_t> sizes;
  std::vector<std::size_t> slots, starting;
  for (const auto& q : queries) {
    const std::size_t slot = q.observation.slot;
    auto& s = scored_slot(m, slot);
    if (q.step == 1) {
      if (q.direction < 0 || q.direction >= static_cast<int>(s.folded.size()))
        throw slot_error(slot, "direction " + std::to_string(q.direction) + " is not one of its " +
                                   std::to_string(s.folded.size()) + " candidates");
      if (s.folded[static_cast<std::size_t>(q.direction)])
        throw slot_error(slot, "direction " + std::to_string(q.direction) + " was explored at this step");
      if (s.direction >= 0)
        throw slot_error(slot, "direction " + std::to_string(s.direction) + " is still being explored");
      s.direction = q.direction;
      if (m.config.kind == ExplorerKind::paper) {
        s.h_ep = s.h_nv;
        s.c_ep = torch::zeros_like(s.h_nv);
        s.h_kw = s.c_kw = torch::zeros({m.config.knowledge});
      } else {
        starting.push_back(slot);
      }
      s.history = s.features;
      s.history_viewpoints = s.viewpoints;
      s.action = s.features[q.direction];
    } else {
      if (q.direction != s.direction || q.step != s.steps + 1)
        throw slot_error(slot, "exploration step " + std::to_string(q.step) + " of direction " +
                                   std::to_string(q.direction) + " out of sequence (step " +
                                   std::to_string(s.steps) + " of direction " + std::to_string(s.direction) +
                                   " came last)");
      const auto at =
          std::find(s.history_viewpoints.begin(), s.history_viewpoints.end(), q.observation.viewpoint);
      if (at == s.history_viewpoints.end())
        throw slot_error(slot, "exploration step " + std::to_string(q.step) + " at viewpoint " +
                                   q.observation.scan->viewpoint_id(q.observation.viewpoint) +
                                   ", not a candidate of the previous one");
      s.action = s.history[at - s.history_viewpoints.begin()];
    }
    observed.push_back(candidate_rows(q.observation, f));
    sizes.push_back(observed.back().size(0));
    slots.push_back(slot);
  }
  if (queries.empty()) {
    logits.clear();
    return;
  }
  if (!starting.empty()) released_start(m, starting);
  const auto [out, h] = m.config.kind == ExplorerKind::paper ? paper_step(m, slots, observed)
                                                             : released_step(m, slots, queries, observed);
  copy_rows(out, sizes, logits);
  for (std::size_t j = 0; j < queries.size(); ++j) {
    auto& s = m.slots[slots[j]];
    s.history = observed[j];
    s.history_viewpoints = viewpoints_of(*queries[j].observation.candidates);
    s.steps = queries[j].step;
  }
  if (m.recorder) m.recorder->explore.push_back({std::move(slots), out, h});
}

void ActiveAgent::fold(std::span<const planners::DirectionEnd> ends,
                       std::span<planners::Logits* const> navigation_logits) {
  auto& m = *impl_;
  if (ends.empty()) return;
  const torch::AutoGradMode grad_mode(m.keep_graph());
  std::vector<torch::Tensor> knowledge;
  for (const auto& e : ends) {
    auto& s = scored_slot(m, e.slot);
    if (e.direction != s.direction || e.steps != s.steps || s.steps < 1)
      throw slot_error(e.slot, "fold() of direction " + std::to_string(e.direction) + " after " +
                                   std::to_string(e.steps) + " steps, but " + std::to_string(s.steps) +
                                   " steps of direction " + std::to_string(s.direction) + " were explored");
    knowledge.push_back(m.config.kind == ExplorerKind::paper ? s.h_kw : s.h_ep);
  }
  const auto residuals = m.net->knowledge_residual(torch::stack(knowledge));
  const auto& config = m.follower.config();
  const auto angle = torch::zeros({config.angle_size + config.observations.graph_size()});
  for (std::size_t j = 0; j < ends.size(); ++j) {
    auto& s = m.slots[ends[j].slot];
    const auto direction = static_cast<std::size_t>(s.direction);
    const auto rows = s.features.size(0);
    if (navigation_logits[j]->size() != rows)
      throw slot_error(ends[j].slot, "fold() with " + std::to_string(navigation_logits[j]->size()) +
                                         " navigation logits for " + std::to_string(rows) + " actions");
    auto pick = torch::zeros({rows, 1});
    pick[static_cast<std::int64_t>(direction)][0] = 1.0f;
    const auto delta = pick * torch::cat({residuals[static_cast<std::int64_t>(j)], angle}).unsqueeze(0);
    s.features = s.features + delta;
    s.seen = s.seen + delta;
    s.folded[direction] = true;
    auto explored = torch::zeros({rows}, torch::kBool);
    for (std::size_t k = 0; k < s.folded.size(); ++k)
      if (s.folded[k]) explored[static_cast<std::int64_t>(k)] = true;
    s.logits = torch::where(explored, torch::mv(s.seen, s.query), s.logits);
    const auto values = s.logits.detach().contiguous();
    for (std::size_t k = 0; k < s.folded.size(); ++k)
      if (s.folded[k])
        (*navigation_logits[j])[static_cast<Eigen::Index>(k)] =
            values[static_cast<std::int64_t>(k)].item<float>();
    if (m.recorder) m.recorder->navigation[s.record].logits[s.row] = s.logits;
    clear_exploration(s);
    s.where_h = s.where_c = torch::Tensor();  // the next round starts from the updated candidates
  }
}

void ActiveAgent::save(const std::filesystem::path& file) const {
  detail::CheckpointWriter w(kKind, impl_->follower.config().observations);
  detail::write_active(w, *this);
  w.save(file);
}

ActiveAgent ActiveAgent::load(const std::filesystem::path& file, InstructionEncoder encode) {
  detail::CheckpointReader r(file, kKind);
  Follower follower(detail::read_follower_config(r), std::move(encode), 0);
  r.modules({{"follower", detail::FollowerAccess::net(follower).ptr()}});
  ActiveAgent agent(std::move(follower), detail::read_explorer_config(r), 0);
  r.modules({{"explorer", agent.impl_->net.ptr()}});
  return agent;
}

namespace detail {

void write_active(CheckpointWriter& w, const ActiveAgent& agent) {
  const auto& impl = ActiveAccess::impl(agent);
  write_follower(w, impl.follower);
  w.string("explorer/config", impl.config.to_json());
  w.modules({{"explorer", impl.net.ptr()}});
}

ExplorerConfig read_explorer_config(CheckpointReader& r) {
  auto config = ExplorerConfig::from_json(r.string("explorer/config"), r.file());
  check_config(config, r.file());
  return config;
}

}  // namespace detail
}  // namespace avln::policy
