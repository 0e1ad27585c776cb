// Internal (not installed): a loop over [0, count) on a few threads, each with its own scratch state,
// whose failure is the same whatever the thread timing (the exception of the lowest failing index).
// Usage: detail::parallel_for<simdjson::dom::parser>(files.size(), threads,
//                                                    [&](simdjson::dom::parser& p, std::size_t i) { ... });
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

namespace avln::detail {

// Runs body(state..., i) for every i in [0, count) on up to `threads` threads (0 = hardware concurrency);
// every thread default-constructs its own State objects. After a failure no further index is handed out,
// and the exception of the lowest failing index is rethrown.
template <class... State, class Body>
void parallel_for(std::size_t count, unsigned threads, Body&& body) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(count, 1)));
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::size_t failed_at = count;
  std::exception_ptr failure;
  auto work = [&] {
    std::tuple<State...> state;
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        std::apply([&](State&... s) { body(s..., i); }, state);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (i < failed_at) {
          failed_at = i;
          failure = std::current_exception();
        }
        next = count;  // indices already handed out finish; later ones do not matter
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace avln::detail
