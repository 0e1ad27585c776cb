#include <malloc.h>
#include <torch/torch.h>

#include <algorithm>
#include <avln/policy/runtime.hpp>

namespace avln::policy {

void configure_process_runtime(int threads) {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest: mallopt refuses more and changes nothing
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
  torch::set_num_threads(std::max(threads, 1));
}

}  // namespace avln::policy
