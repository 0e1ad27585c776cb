// Matrix products on one thread while libtorch's other operations keep theirs: an `sgemm_` of this
// executable's own, which libtorch's calls reach before the system BLAS's (it is exported through
// exported_symbols.list), and which passes each call on to that BLAS, on one OpenMP thread when asked.
// OpenBLAS's threaded products round differently from its single-threaded ones, and nothing else that
// the models run does (docs/conventions.md 10.2), so with this on, any thread count gives the bytes of
// one thread. Only the avln-learn executable has it; a program linking avln::policy does not.
// Usage: keep_blas_products_on_one_thread(options.reproducible_threads);
#pragma once

namespace avln::cli {

void keep_blas_products_on_one_thread(bool on);

}  // namespace avln::cli
