// Fuzz target: a results file, .json or .json.gz (evaluation::read_results: gzip is recognised by its
// magic), then the list format written back and read again.
// Usage: results_fuzz CORPUS_DIR   (tests/fuzz/run.sh builds and runs it)
#include <avln/evaluation/results.hpp>
#include <avln/graph/error.hpp>
#include <cstdint>
#include <fuzz_file.hpp>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto results = avln::evaluation::read_results(avln::fuzz::write_input("results.json", data, size));
    const auto again = avln::evaluation::parse_results(avln::evaluation::results_to_json(results), "again");
    if (again.size() != results.size()) throw std::logic_error("results_to_json lost entries");
  } catch (const avln::Error&) {
  }
  return 0;
}
