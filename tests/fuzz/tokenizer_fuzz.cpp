// Fuzz target: the tokenizer and vocabulary files: the input split as an instruction, read as a
// vocabulary file (one token per line, Vocabulary::load) and, when that is valid, its lines encoded.
// Usage: tokenizer_fuzz CORPUS_DIR   (tests/fuzz/run.sh builds and runs it)
#include <avln/graph/data/tokenizer.hpp>
#include <avln/graph/error.hpp>
#include <cstdint>
#include <fuzz_file.hpp>
#include <stdexcept>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (const auto& token : avln::graph::split_sentence(text))
    if (token.empty()) throw std::logic_error("split_sentence returned an empty token");
  try {
    const auto vocabulary = avln::graph::Vocabulary::load(avln::fuzz::write_input("vocab.txt", data, size));
    for (std::size_t b = 0, e; b < text.size(); b = e + 1) {
      e = std::min(text.find('\n', b), text.size());
      if (const auto ids = vocabulary.encode(text.substr(b, e - b), 80); ids && ids->size() != 80)
        throw std::logic_error("encode returned a wrong length");
    }
  } catch (const avln::Error&) {
  }
  return 0;
}
