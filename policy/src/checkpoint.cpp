#include "checkpoint.hpp"

#include <avln/graph/io.hpp>
#include <avln/policy/checkpoint_kind.hpp>
#include <avln/policy/error.hpp>
#include <sstream>

namespace avln::policy::detail {

CheckpointWriter::CheckpointWriter(const std::string& kind, const ObservationSpec& observations) {
  archive_.write("avln/format", c10::IValue(kCheckpointFormat));
  archive_.write("avln/kind", c10::IValue(kind));
  archive_.write("avln/observations", c10::IValue(observations.to_json()));
}

void CheckpointWriter::modules(const std::vector<NamedModule>& modules) {
  for (const auto& m : modules)
    for (const auto& p : m.module->named_parameters()) archive_.write(m.name + "/" + p.key(), p.value());
}

void CheckpointWriter::string(const std::string& key, const std::string& value) {
  archive_.write(key, c10::IValue(value));
}

void CheckpointWriter::integer(const std::string& key, std::int64_t value) {
  archive_.write(key, c10::IValue(value));
}

void CheckpointWriter::tensor(const std::string& key, const torch::Tensor& value) {
  archive_.write(key, value);
}

void CheckpointWriter::archive(const std::string& key, torch::serialize::OutputArchive& value) {
  archive_.write(key, value);
}

void CheckpointWriter::save(const std::filesystem::path& file) {
  std::ostringstream out;
  archive_.save_to(out);
  graph::write_text_file_atomic(file, out.str());
}

CheckpointReader::CheckpointReader(const std::filesystem::path& file, const std::string& kind)
    : file_(file.string()) {
  const std::string bytes = graph::read_text_file(file);
  try {
    archive_.load_from(bytes.data(), bytes.size());
  } catch (const std::exception&) {
    throw Error(file_, "", "not a readable avln checkpoint (corrupt or truncated)");
  }
  c10::IValue format;
  if (!archive_.try_read("avln/format", format) || !format.isInt())
    throw Error(file_, "avln/format",
                "missing: not an avln checkpoint of format " + std::to_string(kCheckpointFormat) +
                    " (written by an older avln?)");
  if (format.toInt() != kCheckpointFormat)
    throw Error(file_, "avln/format",
                "format " + std::to_string(format.toInt()) + ", this avln reads format " +
                    std::to_string(kCheckpointFormat));
  const auto stored = string("avln/kind");
  const auto a = [](const std::string& word) {
    return std::string(word.find_first_of("aeiou") == 0 ? "an " : "a ") + word;
  };
  if (!kind.empty() && stored != kind)
    throw Error(file_, "avln/kind", a(stored) + " checkpoint, expected " + a(kind) + " checkpoint");
  observations_ = ObservationSpec::from_json(string("avln/observations"), file_);
}

void CheckpointReader::modules(const std::vector<NamedModule>& modules) {
  torch::NoGradGuard no_grad;
  for (const auto& m : modules)
    for (auto& p : m.module->named_parameters()) {
      torch::Tensor stored;
      const std::string key = m.name + "/" + p.key();
      if (!archive_.try_read(key, stored))
        throw Error(file_, "parameter " + key, "missing from the checkpoint");
      if (stored.sizes() != p.value().sizes())
        throw Error(file_, "parameter " + key,
                    "shape " + c10::str(stored.sizes()) + " does not match the model's " +
                        c10::str(p.value().sizes()));
      p.value().copy_(stored);
    }
}

std::string CheckpointReader::string(const std::string& key) {
  c10::IValue value;
  if (!archive_.try_read(key, value) || !value.isString())
    throw Error(file_, key, "missing from the checkpoint");
  return value.toStringRef();
}

std::int64_t CheckpointReader::integer(const std::string& key) {
  c10::IValue value;
  if (!archive_.try_read(key, value) || !value.isInt())
    throw Error(file_, key, "missing from the checkpoint");
  return value.toInt();
}

bool CheckpointReader::contains(const std::string& key) {
  c10::IValue value;
  return archive_.try_read(key, value);
}

torch::Tensor CheckpointReader::tensor(const std::string& key) {
  torch::Tensor value;
  if (!archive_.try_read(key, value)) throw Error(file_, key, "missing from the checkpoint");
  return value;
}

void CheckpointReader::archive(const std::string& key, torch::serialize::InputArchive& value) {
  if (!archive_.try_read(key, value)) throw Error(file_, key, "missing from the checkpoint");
}

void CheckpointWriter::tokens(const std::string& key, const std::vector<std::string>& tokens) {
  std::string text;
  for (const auto& token : tokens) text += token + '\n';
  string(key, text);
}

std::vector<std::string> CheckpointReader::tokens(const std::string& key) {
  const std::string text = string(key);
  std::vector<std::string> out;
  for (std::size_t b = 0, e; b < text.size(); b = e + 1) {
    e = text.find('\n', b);
    if (e == std::string::npos) throw Error(file_, key, "not newline-terminated");
    out.push_back(text.substr(b, e - b));
  }
  return out;
}

}  // namespace avln::policy::detail

namespace avln::policy {

std::string checkpoint_kind(const std::filesystem::path& file) {
  return detail::CheckpointReader(file, "").string("avln/kind");
}

}  // namespace avln::policy
