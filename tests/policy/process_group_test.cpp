// ProcessGroup: the shard rule, the master address, and two ranks in two threads of this process
// exchanging sums, bytes and barriers over c10d/Gloo on loopback; a rank that leaves fails the other's
// collective with a policy::Error naming the rank.
#include <gtest/gtest.h>

#include <avln/policy/error.hpp>
#include <avln/policy/process_group.hpp>
#include <future>
#include <numeric>

#include "loopback_master.hpp"

namespace avln::policy {
namespace {

GroupOptions options(int rank, int world, const std::string& master,
                     std::chrono::seconds timeout = std::chrono::seconds(30)) {
  GroupOptions o;
  o.rank = rank;
  o.world_size = world;
  o.master = master;
  o.timeout = timeout;
  return o;
}

// Runs body(group) on ranks 0 and 1, each in its own thread with its own group. A barrier before the
// body lets both finish connecting (a rank's constructor may return before its peer's), and one after
// it, unless `leave` (the body makes a rank leave), keeps both groups until both bodies are done.
template <class Body>
auto on_two_ranks(Body body, bool leave = false) {
  const auto master = test::free_master();
  auto rank = [&](int r) {
    ProcessGroup group(options(r, 2, master));
    group.barrier("the start");
    auto result = body(group);
    if (!leave) group.barrier("the end");
    return result;
  };
  auto one = std::async(std::launch::async, rank, 1);
  auto zero = rank(0);
  return std::make_pair(std::move(zero), one.get());
}

TEST(ProcessGroup, ShardsAreContiguousBlocksInRankOrder) {
  // A group of one takes everything.
  ProcessGroup alone(options(0, 1, test::free_master()));
  EXPECT_EQ(alone.shard(7), std::make_pair(std::size_t{0}, std::size_t{7}));
  const auto [zero, one] = on_two_ranks([](const ProcessGroup& g) {
    return std::vector<std::pair<std::size_t, std::size_t>>{g.shard(16), g.shard(17), g.shard(1)};
  });
  EXPECT_EQ(zero[0], std::make_pair(std::size_t{0}, std::size_t{8}));
  EXPECT_EQ(one[0], std::make_pair(std::size_t{8}, std::size_t{16}));
  EXPECT_EQ(zero[1], std::make_pair(std::size_t{0}, std::size_t{9}));  // the first ranks take one more
  EXPECT_EQ(one[1], std::make_pair(std::size_t{9}, std::size_t{17}));
  EXPECT_EQ(one[2].first, one[2].second);  // empty: RankStep refuses such a batch
}

TEST(ProcessGroup, SumsBroadcastsAndBarriers) {
  const auto [zero, one] = on_two_ranks([](const ProcessGroup& g) {
    std::vector<double> v{1.0 + g.rank(), 0.25, -3.0 * g.rank()};
    g.sum(v, "a test sum");
    const auto text =
        g.broadcast(g.rank() == 0 ? std::string("from rank 0\0with a zero", 23) : "ignored", "bytes");
    const auto empty = g.broadcast("", "nothing");
    g.barrier("the end");
    return std::make_tuple(v, text, empty, g.rank(), g.size());
  });
  for (const auto& r : {zero, one}) {
    EXPECT_EQ(std::get<0>(r), (std::vector<double>{3.0, 0.5, -3.0}));
    EXPECT_EQ(std::get<1>(r), std::string("from rank 0\0with a zero", 23));
    EXPECT_EQ(std::get<2>(r), "");
    EXPECT_EQ(std::get<4>(r), 2);
  }
  EXPECT_EQ(std::get<3>(zero), 0);
  EXPECT_EQ(std::get<3>(one), 1);
}

TEST(ProcessGroup, ARankThatLeavesFailsTheOthersCollective) {
  const auto [zero, one] = on_two_ranks(
      [](const ProcessGroup& g) -> std::string {
        if (g.rank() == 1) return "";  // leaves: its group is destroyed, its sockets close
        std::vector<double> v{1.0};
        try {
          g.sum(v, "the lonely sum");
        } catch (const Error& e) {
          return e.what();
        }
        return "no error";
      },
      true);
  EXPECT_NE(zero.find("rank 0 of 2: the lonely sum failed"), std::string::npos) << zero;
  EXPECT_EQ(zero.find('\n'), std::string::npos) << zero;
}

TEST(ProcessGroup, RefusesBadOptionsAndAMissingMaster) {
  EXPECT_THROW(ProcessGroup(options(2, 2, "127.0.0.1:1")), Error);
  EXPECT_THROW(ProcessGroup(options(0, 0, "127.0.0.1:1")), Error);
  EXPECT_THROW(ProcessGroup(options(0, 2, "nohost")), Error);
  EXPECT_THROW(ProcessGroup(options(0, 2, "127.0.0.1:0")), Error);
  EXPECT_EQ(parse_master("10.0.0.5:29500", "--master"), std::make_pair(std::string("10.0.0.5"), 29500));
  EXPECT_EQ(parse_master("[::1]:80", "--master"), std::make_pair(std::string("::1"), 80));
  // Rank 1 of a group whose rank 0 never comes: the rendezvous gives up at the timeout.
  const auto start = std::chrono::steady_clock::now();
  try {
    ProcessGroup(options(1, 2, test::free_master(), std::chrono::seconds(2)));
    ADD_FAILURE() << "joined a group without rank 0";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rank 1 of 2: rendezvous at 127.0.0.1:"), std::string::npos)
        << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
}

}  // namespace
}  // namespace avln::policy
