#include "checkpoint.hpp"

#include <algorithm>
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

std::vector<std::pair<std::string, torch::Tensor>> CheckpointReader::parameters() {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& key : archive_.keys()) {
    if (key.rfind("avln/", 0) == 0 || key.rfind("trainer/", 0) == 0) continue;
    torch::Tensor value;
    if (archive_.try_read(key, value)) out.emplace_back(key, value);
  }
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  return out;
}

}  // namespace avln::policy::detail

namespace avln::policy {

ParameterComparison compare_parameters(const std::filesystem::path& a, const std::filesystem::path& b) {
  detail::CheckpointReader ra(a, "");
  detail::CheckpointReader rb(b, ra.string("avln/kind"));
  const auto pa = ra.parameters(), pb = rb.parameters();
  const auto missing = [](const std::string& in, const std::string& key, const std::string& other) {
    return Error(in, "parameter " + key, "missing (" + other + " has it)");
  };
  ParameterComparison out;
  std::size_t j = 0;
  for (const auto& [key, x] : pa) {
    if (j < pb.size() && pb[j].first < key) throw missing(ra.file(), pb[j].first, rb.file());
    if (j == pb.size() || pb[j].first != key) throw missing(rb.file(), key, ra.file());
    const auto& y = pb[j++].second;
    if (x.sizes() != y.sizes())
      throw Error(
          rb.file(), "parameter " + key,
          "shape " + c10::str(y.sizes()) + " differs from " + c10::str(x.sizes()) + " in " + ra.file());
    const double d =
        x.numel() ? (x.to(torch::kDouble) - y.to(torch::kDouble)).abs().max().item<double>() : 0.0;
    ++out.parameters;
    out.values += static_cast<std::size_t>(x.numel());
    if (out.worst.empty() || d > out.max_abs) {
      out.max_abs = d;
      out.worst = key;
    }
  }
  if (j < pb.size()) throw missing(ra.file(), pb[j].first, rb.file());
  return out;
}

std::string checkpoint_kind(const std::filesystem::path& file) {
  return detail::CheckpointReader(file, "").string("avln/kind");
}

}  // namespace avln::policy
