// Process-wide settings for programs that run the learned models. They change global state (libtorch's
// thread pool, glibc malloc's thresholds), so only an executable calls this, once, at start-up; the
// library itself never does.
// Usage: int main() { avln::policy::configure_process_runtime(1); ... }
#pragma once

namespace avln::policy {

// Sets the libtorch CPU threads (at least 1) and glibc malloc's mmap/trim thresholds and top pad, so
// that big freed tensor buffers are kept for reuse instead of being returned to the OS at every step.
void configure_process_runtime(int threads);

}  // namespace avln::policy
