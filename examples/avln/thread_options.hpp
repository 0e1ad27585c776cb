// The thread options of the learned-model commands: --threads (libtorch's CPU threads) and
// --reproducible-threads (the bytes of one thread on any number: single_thread_blas.hpp).
// Usage: add_thread_options(cmd, &o->threads, &o->reproducible_threads);
//        configure_threads(o.threads, o.reproducible_threads);   // once, before any model runs
#pragma once

#include <CLI/CLI.hpp>

namespace avln::cli {

void add_thread_options(CLI::App* command, int* threads, bool* reproducible);

// The process's runtime for the models (policy::configure_process_runtime) and the products' rule.
void configure_threads(int threads, bool reproducible);

}  // namespace avln::cli
