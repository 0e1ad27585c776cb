#include "process_heap.hpp"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

namespace avln::cli {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kHeapStep = std::size_t{64} << 20;

char* page_aligned_up(char* p) {
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  return reinterpret_cast<char*>((a + kHugePage - 1) & ~(kHugePage - 1));
}

}  // namespace

void prepare_process_heap() {
  // One arena: the worker threads allocate from the main heap (sbrk), which the madvise below covers,
  // instead of from per-thread arenas that glibc grows 4 KiB mprotect by mprotect.
  mallopt(M_ARENA_MAX, 1);
  // Blocks below 32 MiB (glibc's largest threshold; mallopt refuses more) stay on the heap.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, static_cast<int>(kHeapStep));
  // Grow the heap now by one step, then mark the new range for huge pages. The pages are only
  // reserved: nothing is touched until the program uses them.
  char* before = static_cast<char*>(sbrk(0));
  void* volatile probe = std::malloc(kHeapStep / 4);  // volatile: the pair must not be elided
  char* after = static_cast<char*>(sbrk(0));
  std::free(probe);
  char* begin = page_aligned_up(before);
  if (before == reinterpret_cast<char*>(-1) || after <= begin) return;
  // Best effort: where transparent huge pages are off, the heap keeps its 4 KiB pages.
  madvise(begin, static_cast<std::size_t>(after - begin) & ~(kHugePage - 1), MADV_HUGEPAGE);
}

}  // namespace avln::cli
