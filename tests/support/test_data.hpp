// Test helpers: where the real data is (AVLN_DATA, else ../shared/data), shared loaded scans, temp dirs.
// Usage: const auto& scans = avln::test::real_scans();  // skips the test when the data is absent
#pragma once

#include <avln/graph/error.hpp>
#include <avln/graph/scan_set.hpp>
#include <filesystem>
#include <string>

namespace avln::test {

// The data folder, or an empty path when it does not exist.
std::filesystem::path data_dir();
// All 90 real scans with shortest paths, loaded once per process. Call through AVLN_REQUIRE_DATA().
const graph::ScanSet& real_scans();
// A fresh empty folder under the build tree, removed and recreated on each call with the same name.
std::filesystem::path temp_dir(const std::string& name);
// Writes text to a file (creating folders) and returns its path.
std::filesystem::path write_file(const std::filesystem::path& path, const std::string& text);

// The one-line message of the E that f() throws, or "no error" (another exception type escapes).
template <class E = avln::Error, class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace avln::test

#define AVLN_REQUIRE_DATA()                                                                  \
  do {                                                                                       \
    if (::avln::test::data_dir().empty()) GTEST_SKIP() << "real data not found (AVLN_DATA)"; \
  } while (0)
