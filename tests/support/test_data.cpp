#include "test_data.hpp"

#include <cstdlib>
#include <fstream>

namespace avln::test {

std::filesystem::path data_dir() {
  std::filesystem::path dir = AVLN_DEFAULT_DATA;
  if (const char* env = std::getenv("AVLN_DATA"); env && *env) dir = env;
  if (!std::filesystem::is_directory(dir / "connectivity")) return {};
  return dir;
}

const graph::ScanSet& real_scans() {
  static const graph::ScanSet scans = graph::ScanSet::load(data_dir() / "connectivity");
  return scans;
}

std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::path(AVLN_BINARY_DIR) / "test-tmp" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path write_file(const std::filesystem::path& path, const std::string& text) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

}  // namespace avln::test
