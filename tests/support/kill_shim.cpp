// An LD_PRELOAD library for the kill tests (tests/examples/kill_writers_cli_test.cpp): it sends the
// process SIGKILL at a chosen point of its file writes, or records every file it commits.
//
// A commit is a rename of a temporary file (a name ending in ".tmp" and digits, the pattern of
// graph::AtomicFile) onto its real name; commits are counted from 1 in the order the process makes them.
//   AVLN_KILL_AT="K:write"    the K-th committed file is killed while its temporary is being written: the
//                             first write() to it writes half its bytes, then SIGKILL;
//   AVLN_KILL_AT="K:rename"   SIGKILL just before the K-th rename (the temporary complete, the old file in
//                             place);
//   AVLN_KILL_AT="K:renamed"  SIGKILL just after the K-th rename;
//   AVLN_KILL_AT="K:append"   the K-th write() to a file opened for appending (a log) writes half its
//                             bytes, then SIGKILL;
//   AVLN_KILL_RECORD=DIR      after each commit K, copies the new file to DIR/K and appends "K<TAB>path"
//                             to DIR/index.
// The kill is the process's own raise(SIGKILL): nothing of the process runs after it, as with kill -9
// from outside, but at a point that does not depend on timing.
#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/uio.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

using WriteFn = ssize_t (*)(int, const void*, size_t);
using WritevFn = ssize_t (*)(int, const struct iovec*, int);
using RenameFn = int (*)(const char*, const char*);

template <class F>
F next(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

WriteFn real_write() {
  static const WriteFn f = next<WriteFn>("write");
  return f;
}

enum class Phase { none, write, rename, renamed, append };

struct Plan {
  long at = 0;
  Phase phase = Phase::none;
  std::string record;
};

const Plan& plan() {
  static const Plan p = [] {
    Plan q;
    if (const char* r = std::getenv("AVLN_KILL_RECORD")) q.record = r;
    const char* at = std::getenv("AVLN_KILL_AT");
    if (!at) return q;
    char* rest = nullptr;
    q.at = std::strtol(at, &rest, 10);
    const std::string phase = rest && *rest == ':' ? rest + 1 : "";
    if (phase == "write") q.phase = Phase::write;
    if (phase == "rename") q.phase = Phase::rename;
    if (phase == "renamed") q.phase = Phase::renamed;
    if (phase == "append") q.phase = Phase::append;
    return q;
  }();
  return p;
}

std::atomic<long> commits{0};
std::atomic<long> appends{0};

bool is_temporary(const char* path) {
  const char* slash = std::strrchr(path, '/');
  const char* name = slash ? slash + 1 : path;
  const char* tmp = std::strstr(name, ".tmp");
  if (!tmp) return false;
  const char* digits = tmp + 4;
  if (*digits == '\0') return false;
  for (const char* c = digits; *c; ++c)
    if (*c < '0' || *c > '9') return false;
  return true;
}

bool fd_is_temporary(int fd) {
  char link[64];
  char path[4096];
  std::snprintf(link, sizeof(link), "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof(path) - 1);
  if (n <= 0) return false;
  path[n] = '\0';
  return is_temporary(path);
}

bool fd_appends(int fd) {
  const int flags = fcntl(fd, F_GETFL);
  return flags != -1 && (flags & O_APPEND);
}

// Writes the first half of `bytes` bytes at `data`, then kills the process.
[[noreturn]] void write_half_and_die(int fd, const char* data, size_t bytes) {
  const size_t half = bytes / 2;
  for (size_t done = 0; done < half;) {
    const ssize_t n = real_write()(fd, data + done, half - done);
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
  raise(SIGKILL);
  std::abort();
}

// True when this write must be cut short: the temporary of the planned commit, or the planned append.
bool cut_here(int fd) {
  const Plan& p = plan();
  if (p.phase == Phase::write) return commits.load() == p.at - 1 && fd_is_temporary(fd);
  if (p.phase == Phase::append) return fd_appends(fd) && ++appends == p.at;
  return false;
}

void record(long k, const char* path) {
  const std::string dir = plan().record;
  const std::string copy = dir + "/" + std::to_string(k);
  const int in = open(path, O_RDONLY | O_CLOEXEC);
  const int out = open(copy.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  char buffer[1 << 16];
  for (ssize_t n; in >= 0 && out >= 0 && (n = read(in, buffer, sizeof(buffer))) > 0;)
    if (real_write()(out, buffer, static_cast<size_t>(n)) != n) break;
  if (in >= 0) close(in);
  if (out >= 0) close(out);
  const std::string line = std::to_string(k) + "\t" + path + "\n";
  const int index = open((dir + "/index").c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (index >= 0) {
    (void)real_write()(index, line.data(), line.size());
    close(index);
  }
}

}  // namespace

extern "C" {

ssize_t write(int fd, const void* data, size_t bytes) {
  if (plan().phase != Phase::none && cut_here(fd))
    write_half_and_die(fd, static_cast<const char*>(data), bytes);
  return real_write()(fd, data, bytes);
}

ssize_t writev(int fd, const struct iovec* iov, int count) {
  static const WritevFn real = next<WritevFn>("writev");
  if (plan().phase != Phase::none && cut_here(fd)) {
    std::string all;
    for (int i = 0; i < count; ++i) all.append(static_cast<const char*>(iov[i].iov_base), iov[i].iov_len);
    write_half_and_die(fd, all.data(), all.size());
  }
  return real(fd, iov, count);
}

int rename(const char* from, const char* to) {
  static const RenameFn real = next<RenameFn>("rename");
  if (!is_temporary(from)) return real(from, to);
  const Plan& p = plan();
  const long k = ++commits;
  if (p.phase == Phase::rename && k == p.at) raise(SIGKILL);
  const int result = real(from, to);
  if (result == 0 && !p.record.empty()) record(k, to);
  if (p.phase == Phase::renamed && k == p.at) raise(SIGKILL);
  return result;
}

}  // extern "C"
