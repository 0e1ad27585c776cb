// The data-parallel options of `avln train follower|active|speaker` (docs/agent.md 5.11): --nproc N
// starts N local ranks of the same command line on loopback and waits for them; --rank, --world-size
// and --master make this process one rank of a run across machines.
// Usage: DataParallelCliOptions dp;  add_data_parallel_options(*command, dp);
//        if (launch_local_ranks(dp)) return;   // --nproc: the ranks ran the command
//        const auto group = join_group(dp);  // null when alone; RunOptions::group = group.get()
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

namespace avln::policy {
class ProcessGroup;
}

namespace avln::cli {

struct DataParallelCliOptions {
  int nproc = 1;
  int rank = 0;
  int world_size = 1;
  std::string master;
  double timeout = 1800;  // seconds
  std::string interface;

  bool joins_group() const noexcept { return world_size > 1; }
  // Whether this process prints the run's progress and summary (rank 0, or alone).
  bool reports() const noexcept { return rank == 0; }
};

void add_data_parallel_options(CLI::App& command, DataParallelCliOptions& options);
// With --nproc N > 1: runs this process's command line as N child processes, ranks 0..N-1 of a group on
// 127.0.0.1 at a free port, and returns true once all have exited 0. When one fails, the others stop on
// their own (the group's errors) or are killed after --timeout; throws avln::Error naming the first rank
// that failed and how. Returns false without --nproc (or with 1). Throws for --nproc with --rank.
bool launch_local_ranks(const DataParallelCliOptions& options);
// The group of --rank/--world-size/--master (null when --world-size is 1). Throws policy::Error.
std::unique_ptr<policy::ProcessGroup> join_group(const DataParallelCliOptions& options);

}  // namespace avln::cli
