#include "adam_state.hpp"

#include <avln/policy/error.hpp>
#include <memory>
#include <string>
#include <vector>

#include "checkpoint.hpp"

namespace avln::policy::detail {
namespace {

std::vector<torch::Tensor> parameters_of(torch::optim::Adam& adam) {
  std::vector<torch::Tensor> out;
  for (auto& group : adam.param_groups())
    for (auto& p : group.params()) out.push_back(p);
  return out;
}

std::string key_of(const torch::Tensor& p) { return c10::guts::to_string(p.unsafeGetTensorImpl()); }

std::string entry(std::size_t i, const char* name) {
  return "trainer/adam/" + std::to_string(i) + "/" + name;
}

}  // namespace

void write_adam_state(CheckpointWriter& w, torch::optim::Adam& adam) {
  const auto params = parameters_of(adam);
  w.integer("trainer/adam/count", static_cast<std::int64_t>(params.size()));
  for (std::size_t i = 0; i < params.size(); ++i) {
    const auto it = adam.state().find(key_of(params[i]));
    if (it == adam.state().end()) {
      w.integer(entry(i, "step"), -1);
      continue;
    }
    const auto& s = static_cast<const torch::optim::AdamParamState&>(*it->second);
    w.integer(entry(i, "step"), s.step());
    w.tensor(entry(i, "exp_avg"), s.exp_avg());
    w.tensor(entry(i, "exp_avg_sq"), s.exp_avg_sq());
    if (s.max_exp_avg_sq().defined()) w.tensor(entry(i, "max_exp_avg_sq"), s.max_exp_avg_sq());
  }
}

std::function<void()> read_adam_state(CheckpointReader& r, torch::optim::Adam& adam) {
  const auto params = parameters_of(adam);
  if (!r.contains("trainer/adam/count")) {  // a checkpoint of the earlier layout
    auto archive = std::make_shared<torch::serialize::InputArchive>();
    r.archive("trainer/optimizer", *archive);
    const std::string file = r.file();
    return [&adam, archive, file] {
      try {
        adam.load(*archive);
      } catch (const c10::Error& e) {
        throw Error(file, "trainer/optimizer", std::string("unreadable: ") + e.what_without_backtrace());
      }
    };
  }
  const auto count = r.integer("trainer/adam/count");
  if (count != static_cast<std::int64_t>(params.size()))
    throw Error(r.file(), "trainer/adam/count",
                std::to_string(count) + " parameters, the model has " + std::to_string(params.size()));
  std::vector<std::unique_ptr<torch::optim::AdamParamState>> states;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const auto step = r.integer(entry(i, "step"));
    if (step < 0) {
      states.push_back(nullptr);
      continue;
    }
    auto s = std::make_unique<torch::optim::AdamParamState>();
    s->step(step);
    auto read = [&](const char* name) {
      auto t = r.tensor(entry(i, name));
      if (t.sizes() != params[i].sizes())
        throw Error(r.file(), entry(i, name),
                    "shape " + c10::str(t.sizes()) + " does not match the parameter's " +
                        c10::str(params[i].sizes()));
      return t;
    };
    s->exp_avg(read("exp_avg"));
    s->exp_avg_sq(read("exp_avg_sq"));
    if (r.contains(entry(i, "max_exp_avg_sq"))) s->max_exp_avg_sq(read("max_exp_avg_sq"));
    states.push_back(std::move(s));
  }
  auto shared = std::make_shared<decltype(states)>(std::move(states));
  return [&adam, params, shared] {
    adam.state().clear();
    for (std::size_t i = 0; i < params.size(); ++i)
      if ((*shared)[i]) adam.state()[key_of(params[i])] = std::move((*shared)[i]);
  };
}

}  // namespace avln::policy::detail
