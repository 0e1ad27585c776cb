#include <algorithm>
#include <avln/detail/parallel_for.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/io.hpp>
#include <avln/graph/scan_set.hpp>
#include <exception>
#include <numeric>
#include <sstream>
#include <unordered_set>

namespace avln::graph {
namespace {

const std::string kSuffix = "_connectivity.json";

}  // namespace

std::vector<std::string> list_scans(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) throw Error(dir.string(), "", "not a directory");
  std::vector<std::string> names;
  const auto list = dir / "scans.txt";
  if (std::filesystem::exists(list)) {
    std::istringstream in(read_text_file(list));
    for (std::string line; std::getline(in, line);) {
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
      if (!line.empty()) names.push_back(line);
    }
    return names;
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string file = entry.path().filename().string();
    if (file.size() > kSuffix.size() && file.ends_with(kSuffix))
      names.push_back(file.substr(0, file.size() - kSuffix.size()));
  }
  std::sort(names.begin(), names.end());
  return names;
}

ScanSet ScanSet::load(const std::filesystem::path& dir, const std::vector<std::string>& names,
                      unsigned threads, Distances distances) {
  // Checked first: with `names` given, a missing folder would otherwise surface as its first file.
  if (!std::filesystem::is_directory(dir)) throw Error(dir.string(), "", "not a directory");
  std::vector<std::string> chosen = names.empty() ? list_scans(dir) : names;
  if (chosen.empty()) throw Error(dir.string(), "", "no scans to load");
  std::unordered_set<std::string> seen;
  for (const auto& name : chosen)
    if (!seen.insert(name).second) throw Error(dir.string(), "scan " + name, "listed twice");
  // Each scan is parsed and its shortest paths computed on the same thread. The largest files go
  // first: the threads finish together, and each thread's parser and text buffer reach their final
  // size on its first file. The error thrown is that of the first bad file in `chosen` order.
  const std::size_t n = chosen.size();
  std::vector<std::uintmax_t> bytes(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::error_code missing;
    bytes[i] = std::filesystem::file_size(dir / (chosen[i] + kSuffix), missing);
    if (missing) bytes[i] = 0;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return bytes[a] > bytes[b]; });
  ScanSet set;
  set.dir_ = dir;
  set.scans_.resize(n);
  std::vector<std::exception_ptr> failures(n);
  detail::parallel_for(n, threads, [&](std::size_t k) {
    const std::size_t i = order[k];
    try {
      const auto file = dir / (chosen[i] + kSuffix);
      if (!std::filesystem::exists(file))
        throw Error(file.string(), "scan " + chosen[i], "connectivity file not found");
      set.scans_[i].scan = std::make_unique<Scan>(Scan::load(file));
      set.scans_[i].paths = std::make_unique<ShortestPaths>(*set.scans_[i].scan, distances);
    } catch (...) {
      failures[i] = std::current_exception();
    }
  });
  for (const auto& failure : failures)
    if (failure) std::rethrow_exception(failure);
  return set;
}

ScanSet ScanSet::from_scans(std::vector<Scan> scans, unsigned threads) {
  ScanSet set;
  set.scans_.resize(scans.size());
  for (std::size_t i = 0; i < scans.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j)
      if (set.scans_[j].scan->name() == scans[i].name())
        throw Error("", "scan " + scans[i].name(), "loaded twice");
    set.scans_[i].scan = std::make_unique<Scan>(std::move(scans[i]));
  }
  detail::parallel_for(set.scans_.size(), threads, [&](std::size_t i) {
    set.scans_[i].paths = std::make_unique<ShortestPaths>(*set.scans_[i].scan);
  });
  return set;
}

std::size_t ScanSet::position(const std::string& name) const {
  for (std::size_t i = 0; i < scans_.size(); ++i)
    if (scans_[i].scan->name() == name) return i;
  throw Error(dir_.string(), "scan " + name, "unknown scan");
}

bool ScanSet::contains(const std::string& name) const {
  return std::any_of(scans_.begin(), scans_.end(), [&](const Entry& e) { return e.scan->name() == name; });
}

const Scan& ScanSet::scan(const std::string& name) const { return *scans_[position(name)].scan; }
const ShortestPaths& ScanSet::paths(const std::string& name) const { return *scans_[position(name)].paths; }

}  // namespace avln::graph
