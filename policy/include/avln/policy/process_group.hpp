// A data-parallel group of training processes on libtorch's distributed layer (c10d): rendezvous through
// c10d's TCPStore, served by rank 0 at the master address, and collectives over ProcessGroupGloo (TCP).
// policy::run_training takes one (RunOptions::group): every rank draws the same global batch and trains on
// its own shard of it, the gradients are averaged over the ranks before each optimizer step, rank 0 alone
// validates and writes the run folder (docs/agent.md 5.11).
// Usage: avln::policy::ProcessGroup group({.rank = 1, .world_size = 2, .master = "10.0.0.5:29500"});
//        avln::policy::run_training(trainer, validation, validator, {.dir = "runs/a", .group = &group}, out);
//
// Errors: a rendezvous that does not complete within the timeout, a collective that a peer leaves (its
// process died: its sockets close, seen at once) or does not join within the timeout (a hung peer)
// throw policy::Error naming this rank and what was being exchanged; a process group is not usable after
// one. Lifetimes and threads: one collective at a time per group (the calls block until every rank has
// made the same call, in the same order); the group outlives the trainers that use it.
#pragma once

#include <chrono>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <utility>

namespace avln::policy {

namespace detail {
struct ProcessGroupAccess;
}

struct GroupOptions {
  int rank = 0;                            // 0 .. world_size - 1; rank 0 serves the store and writes the run
  int world_size = 1;                      // >= 1
  std::string master = "127.0.0.1:29500";  // HOST:PORT where rank 0's store listens
  std::chrono::seconds timeout{1800};      // rendezvous and each collective (covers rank 0's validations)
  // The network interface Gloo connects through ("eth0"); empty: loopback when the master is a loopback
  // address, otherwise the address this machine's host name resolves to.
  std::string interface;
};

// "HOST:PORT" (an IPv6 host in brackets); throws policy::Error naming `option` for anything else.
std::pair<std::string, int> parse_master(const std::string& text, const std::string& option);

class ProcessGroup {
 public:
  // Joins the group (blocks until all world_size ranks have joined). Throws policy::Error for a rank
  // outside 0 .. world_size - 1, a bad master address, a timeout or a network failure.
  explicit ProcessGroup(const GroupOptions& options);
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  int rank() const noexcept;
  int size() const noexcept;
  // The block [first, last) of `count` items this rank takes: contiguous, in rank order, the sizes
  // differing by at most one (the first count % size ranks take one more).
  std::pair<std::size_t, std::size_t> shard(std::size_t count) const noexcept;

  // Element-wise sum over the ranks, in place, in double precision (`what` names the exchange in errors).
  void sum(std::span<double> values, const std::string& what) const;
  // Rank 0's `bytes` on every rank (the argument is ignored elsewhere).
  std::string broadcast(const std::string& bytes, const std::string& what) const;
  // Returns when every rank has called it.
  void barrier(const std::string& what) const;

 private:
  friend struct detail::ProcessGroupAccess;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace avln::policy
