#include "thread_options.hpp"

#include <avln/policy/runtime.hpp>

#include "single_thread_blas.hpp"

namespace avln::cli {

void add_thread_options(CLI::App* command, int* threads, bool* reproducible) {
  command->add_option("--threads", *threads, "libtorch CPU threads")->check(CLI::PositiveNumber);
  command->add_flag("--reproducible-threads", *reproducible,
                    "matrix products on one thread, so that any --threads writes the bytes of --threads 1 "
                    "(slower; docs/conventions.md 10.2)");
}

void configure_threads(int threads, bool reproducible) {
  policy::configure_process_runtime(threads);
  keep_blas_products_on_one_thread(reproducible);
}

}  // namespace avln::cli
