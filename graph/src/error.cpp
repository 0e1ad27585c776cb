#include <avln/graph/error.hpp>

namespace avln {
namespace {
std::string compose(const std::string& file, const std::string& item, const std::string& message) {
  std::string out;
  for (const std::string* part : {&file, &item}) {
    if (!part->empty()) {
      out += *part;
      out += ": ";
    }
  }
  out += message;
  for (char& c : out) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return out;
}
}  // namespace

Error::Error(std::string file, std::string item, const std::string& message)
    : std::runtime_error(compose(file, item, message)), file_(std::move(file)), item_(std::move(item)) {}

}  // namespace avln
