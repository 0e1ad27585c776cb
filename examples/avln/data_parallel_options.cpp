// The data-parallel options, the local launcher of --nproc (fork + exec of /proc/self/exe with this
// process's own arguments) and the group of a rank.
#include "data_parallel_options.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <avln/graph/error.hpp>
#include <avln/policy/process_group.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <thread>
#include <vector>

namespace avln::cli {
namespace {

// A TCP port on 127.0.0.1 that nothing listens on now (the kernel's choice).
int free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw avln::Error("", "--nproc", "cannot open a socket to find a free port");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
  ::close(fd);
  if (!ok) throw avln::Error("", "--nproc", "cannot find a free port on 127.0.0.1");
  return ntohs(address.sin_port);
}

// This process's arguments (argv[1..]) without --nproc and its value.
std::vector<std::string> arguments_without_nproc() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);  // a size-less file: read to its end
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (text.empty())
    throw avln::Error("/proc/self/cmdline", "--nproc", "cannot read this process's arguments");
  std::vector<std::string> args;
  for (std::size_t b = 0, e; b < text.size(); b = e + 1) {
    e = text.find('\0', b);
    if (e == std::string::npos) e = text.size();
    args.push_back(text.substr(b, e - b));
  }
  std::vector<std::string> out;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--nproc") {
      ++i;
      continue;
    }
    if (args[i].rfind("--nproc=", 0) == 0) continue;
    out.push_back(args[i]);
  }
  return out;
}

std::string describe(int status) {
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  return "exited with status " + std::to_string(WEXITSTATUS(status));
}

}  // namespace

void add_data_parallel_options(CLI::App& c, DataParallelCliOptions& o) {
  c.add_option("--nproc", o.nproc,
               "data-parallel training in N local processes (each takes 1/N of every batch; --threads "
               "each)")
      ->check(CLI::Range(1, 256));
  c.add_option("--rank", o.rank,
               "this process's rank in a run across machines (0 serves the rendezvous "
               "and writes the run)")
      ->check(CLI::NonNegativeNumber);
  c.add_option("--world-size", o.world_size, "number of ranks of the run across machines")
      ->check(CLI::Range(1, 4096));
  c.add_option("--master", o.master, "HOST:PORT where rank 0 listens (every rank gives the same)");
  c.add_option("--timeout", o.timeout,
               "seconds to wait for the other ranks at the rendezvous and at each step (must cover rank "
               "0's validations; default 1800)")
      ->check(CLI::PositiveNumber);
  c.add_option("--iface", o.interface,
               "network interface the ranks connect through (default: loopback for a loopback master, "
               "else the host name's address)");
}

bool launch_local_ranks(const DataParallelCliOptions& o) {
  if (o.nproc <= 1) return false;
  if (o.world_size > 1 || o.rank > 0 || !o.master.empty())
    throw avln::Error("", "--nproc", "starts its own ranks: do not give --rank, --world-size or --master");
  const std::string master = "127.0.0.1:" + std::to_string(free_loopback_port());
  const auto base = arguments_without_nproc();
  std::vector<pid_t> children;
  for (int rank = 0; rank < o.nproc; ++rank) {
    std::fflush(nullptr);  // a child must not repeat what this process buffered
    std::vector<std::string> args = base;
    for (const std::string& extra : {std::string("--rank"), std::to_string(rank), std::string("--world-size"),
                                     std::to_string(o.nproc), std::string("--master"), master})
      args.push_back(extra);
    std::vector<char*> argv{const_cast<char*>("avln-learn")};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) {
      for (const pid_t child : children) ::kill(child, SIGKILL);
      throw avln::Error("", "--nproc", "cannot start rank " + std::to_string(rank));
    }
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // the ranks do not outlive the launcher
      ::execv("/proc/self/exe", argv.data());
      ::_exit(127);
    }
    children.push_back(pid);
  }
  std::vector<int> status(children.size(), -1);
  int first_failure = -1;
  auto deadline = std::chrono::steady_clock::time_point::max();
  for (std::size_t running = children.size(); running > 0;) {
    int st = 0;
    const pid_t pid = ::waitpid(-1, &st, WNOHANG);
    if (pid > 0) {
      for (std::size_t r = 0; r < children.size(); ++r) {
        if (children[r] != pid) continue;
        status[r] = st;
        --running;
        if (first_failure < 0 && !(WIFEXITED(st) && WEXITSTATUS(st) == 0)) {
          first_failure = static_cast<int>(r);
          deadline = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<long long>(o.timeout * 1000));
        }
      }
      continue;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      for (std::size_t r = 0; r < children.size(); ++r)
        if (status[r] == -1) ::kill(children[r], SIGKILL);
      deadline = std::chrono::steady_clock::time_point::max();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (first_failure >= 0)
    throw avln::Error("", "--nproc",
                      "rank " + std::to_string(first_failure) + " of " + std::to_string(o.nproc) + " " +
                          describe(status[static_cast<std::size_t>(first_failure)]) +
                          " (its error is above); the run stopped");
  return true;
}

std::unique_ptr<policy::ProcessGroup> join_group(const DataParallelCliOptions& o) {
  if (o.world_size <= 1) {
    if (o.rank > 0) throw avln::Error("", "--rank", "needs --world-size above the rank");
    return nullptr;
  }
  if (o.master.empty()) throw avln::Error("", "--master", "a run across processes needs HOST:PORT of rank 0");
  return std::make_unique<policy::ProcessGroup>(
      policy::GroupOptions{.rank = o.rank,
                           .world_size = o.world_size,
                           .master = o.master,
                           .timeout = std::chrono::seconds(static_cast<long long>(o.timeout)),
                           .interface = o.interface});
}

}  // namespace avln::cli
