// ProcessGroup: c10d's TCPStore rendezvous and ProcessGroupGloo collectives, with their errors as
// policy::Error lines.
#include <torch/torch.h>

#include <avln/graph/blocks.hpp>
#include <avln/policy/error.hpp>
#include <avln/policy/process_group.hpp>
#include <cstring>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include "data_parallel.hpp"

namespace avln::policy {
namespace {

// The first line of an exception's text (c10's messages carry a backtrace after it).
std::string first_line(const std::exception& e) {
  const auto* c10 = dynamic_cast<const c10::Error*>(&e);
  std::string text = c10 ? c10->what_without_backtrace() : e.what();
  if (const auto end = text.find('\n'); end != std::string::npos) text.resize(end);
  return text;
}

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

}  // namespace

std::pair<std::string, int> parse_master(const std::string& text, const std::string& option) {
  const auto colon = text.rfind(':');
  std::string host = colon == std::string::npos ? "" : text.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  const std::string port_text = colon == std::string::npos ? "" : text.substr(colon + 1);
  int port = 0;
  bool digits = !port_text.empty() && port_text.size() <= 5;
  for (const char c : port_text) digits = digits && c >= '0' && c <= '9';
  if (digits) port = std::stoi(port_text);
  if (host.empty() || !digits || port < 1 || port > 65535)
    throw Error("", option, "'" + text + "' is not HOST:PORT (a port 1..65535)");
  return {host, port};
}

struct ProcessGroup::Impl {
  int rank = 0, size = 1;
  std::chrono::seconds timeout{};
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;

  [[noreturn]] void fail(const std::string& what, const std::exception& e) const {
    throw Error("", "rank " + std::to_string(rank) + " of " + std::to_string(size),
                what + " failed: " + first_line(e) +
                    " (another rank stopped, hung past the timeout, or the network failed)");
  }
  void wait(const c10::intrusive_ptr<c10d::Work>& work, const std::string& what) const {
    try {
      work->wait(std::chrono::duration_cast<std::chrono::milliseconds>(timeout));
    } catch (const std::exception& e) {
      fail(what, e);
    }
  }
};

ProcessGroup::ProcessGroup(const GroupOptions& o) : impl_(std::make_unique<Impl>()) {
  if (o.world_size < 1) throw Error("", "world size", std::to_string(o.world_size) + " is not positive");
  if (o.rank < 0 || o.rank >= o.world_size)
    throw Error("", "rank", std::to_string(o.rank) + " is outside 0.." + std::to_string(o.world_size - 1));
  if (o.timeout.count() < 1) throw Error("", "timeout", "must be at least one second");
  const auto [host, port] = parse_master(o.master, "master");
  auto& s = *impl_;
  s.rank = o.rank;
  s.size = o.world_size;
  s.timeout = o.timeout;
  const auto timeout = std::chrono::duration_cast<std::chrono::milliseconds>(o.timeout);
  try {
    c10d::TCPStoreOptions store;
    store.port = static_cast<std::uint16_t>(port);
    store.isServer = o.rank == 0;
    store.numWorkers = static_cast<std::size_t>(o.world_size);
    store.waitWorkers = true;
    store.timeout = timeout;
    s.store = c10::make_intrusive<c10d::TCPStore>(host, store);
  } catch (const std::exception& e) {
    throw Error("", "rank " + std::to_string(o.rank) + " of " + std::to_string(o.world_size),
                "rendezvous at " + o.master + " failed: " + first_line(e));
  }
  try {
    auto options = c10d::ProcessGroupGloo::Options::create(timeout);
    if (!o.interface.empty())
      options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(o.interface));
    else if (is_loopback(host))
      options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
    else
      options->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
    s.group = c10::make_intrusive<c10d::ProcessGroupGloo>(s.store, o.rank, o.world_size, options);
  } catch (const std::exception& e) {
    throw Error("", "rank " + std::to_string(o.rank) + " of " + std::to_string(o.world_size),
                "connecting the ranks through " + o.master + " failed: " + first_line(e));
  }
}

ProcessGroup::~ProcessGroup() = default;
int ProcessGroup::rank() const noexcept { return impl_->rank; }
int ProcessGroup::size() const noexcept { return impl_->size; }

std::pair<std::size_t, std::size_t> ProcessGroup::shard(std::size_t count) const noexcept {
  return graph::block_of(static_cast<std::size_t>(impl_->rank), static_cast<std::size_t>(impl_->size), count);
}

void ProcessGroup::sum(std::span<double> values, const std::string& what) const {
  auto t = torch::from_blob(values.data(), {static_cast<std::int64_t>(values.size())}, torch::kDouble);
  detail::ProcessGroupAccess::sum(*this, t, what);
}

std::string ProcessGroup::broadcast(const std::string& bytes, const std::string& what) const {
  const auto& s = *impl_;
  std::vector<at::Tensor> size{torch::tensor({static_cast<std::int64_t>(s.rank == 0 ? bytes.size() : 0)})};
  s.wait(s.group->broadcast(size), what);
  const auto n = size[0].item<std::int64_t>();
  std::vector<at::Tensor> data{torch::empty({n}, torch::kUInt8)};
  if (s.rank == 0 && n > 0) std::memcpy(data[0].data_ptr(), bytes.data(), static_cast<std::size_t>(n));
  if (n == 0) return {};
  s.wait(s.group->broadcast(data), what);
  return {reinterpret_cast<const char*>(data[0].data_ptr()), static_cast<std::size_t>(n)};
}

void ProcessGroup::barrier(const std::string& what) const { impl_->wait(impl_->group->barrier(), what); }

namespace detail {

void ProcessGroupAccess::sum(const ProcessGroup& group, torch::Tensor& tensor, const std::string& what) {
  const auto& s = *group.impl_;
  std::vector<at::Tensor> tensors{tensor};
  s.wait(s.group->allreduce(tensors), what);
}

}  // namespace detail

}  // namespace avln::policy
