#include "single_thread_blas.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace avln::cli {
namespace {

std::atomic<bool> one_thread{false};

using Sgemm = void (*)(const char*, const char*, const int*, const int*, const int*, const float*,
                       const float*, const int*, const float*, const int*, const float*, float*, const int*);
using SetThreads = void (*)(int);
using GetThreads = int (*)();

// A symbol of the libraries loaded after this executable (the system BLAS, the OpenMP runtime).
template <class F>
F next_symbol(const char* name) {
  void* symbol = dlsym(RTLD_NEXT, name);
  if (symbol == nullptr) {
    std::fprintf(stderr, "avln: %s: not found in the loaded libraries (BLAS, OpenMP)\n", name);
    std::abort();
  }
  return reinterpret_cast<F>(symbol);
}

}  // namespace

void keep_blas_products_on_one_thread(bool on) { one_thread.store(on, std::memory_order_relaxed); }

}  // namespace avln::cli

// The BLAS single-precision product, C = alpha op(A) op(B) + beta C (column-major), as libtorch calls it.
extern "C" void sgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
                       const float* alpha, const float* a, const int* lda, const float* b, const int* ldb,
                       const float* beta, float* c, const int* ldc) {
  using namespace avln::cli;
  static const Sgemm blas = next_symbol<Sgemm>("sgemm_");
  if (!one_thread.load(std::memory_order_relaxed)) {
    blas(transa, transb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
    return;
  }
  // OpenBLAS's OpenMP build runs a product on as many threads as the calling thread's OpenMP setting.
  static const SetThreads set_threads = next_symbol<SetThreads>("omp_set_num_threads");
  static const GetThreads get_threads = next_symbol<GetThreads>("omp_get_max_threads");
  const int threads = get_threads();
  set_threads(1);
  blas(transa, transb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
  set_threads(threads);
}
