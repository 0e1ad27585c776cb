#include <cmath>

#include "connectivity_file.hpp"

namespace avln::graph {
namespace {

namespace od = simdjson::ondemand;

// Appends the elements of a JSON array of booleans to `flags` and the indices of the true ones to
// `open` (either may be null); returns their number, or nullopt unless every element is true or false.
std::optional<std::size_t> read_flags(od::value value, std::vector<std::uint8_t>* flags,
                                      std::vector<VertexId>* open) {
  od::array array;
  if (value.get_array().get(array)) return std::nullopt;
  VertexId k = 0;
  for (auto element : array) {
    bool flag = false;
    if (element.get_bool().get(flag)) return std::nullopt;
    if (flags) flags->push_back(flag ? 1 : 0);
    if (open && flag) open->push_back(k);
    ++k;
  }
  return k;
}

// A finite number, as the DOM reader reads it: an integer token as a 64-bit integer converted to double
// (so "-0" is +0, and an integer beyond 64 bits is refused), any other number as a double. The fuzz
// target found each difference a plain get_double or get_number has from that.
std::optional<double> finite_number(od::value value) {
  // More than 19 digits: simdjson's exact fast path does not apply, and its On-Demand slow path can
  // round differently from the DOM parser's, so such a file is the DOM reader's.
  const std::string_view token = value.raw_json_token();
  if (token.size() > 19) {  // (a token is at least as long as its digits: most need no count)
    std::size_t digits = 0;
    for (const char c : token) digits += c >= '0' && c <= '9' ? 1 : 0;
    if (digits > 19) return std::nullopt;
  }
  od::number_type type;
  if (value.get_number_type().get(type)) return std::nullopt;
  double out = 0;
  if (type == od::number_type::floating_point_number) {
    if (value.get_double().get(out)) return std::nullopt;
  } else if (type == od::number_type::signed_integer) {
    std::int64_t integer = 0;
    if (value.get_int64().get(integer)) return std::nullopt;
    out = static_cast<double>(integer);
  } else {
    std::uint64_t integer = 0;
    if (value.get_uint64().get(integer)) return std::nullopt;
    out = static_cast<double>(integer);
  }
  if (!std::isfinite(out)) return std::nullopt;
  return out;
}

// One viewpoint object, appended to `file`. `n` is the number of viewpoints, taken from the first row
// of `unobstructed` (0 until then); every row must have n entries.
bool read_viewpoint(od::object object, ConnectivityFile& file, std::size_t& n) {
  enum Field : unsigned { kId = 1, kPose = 2, kIncluded = 4, kUnobstructed = 8, kVisible = 16, kHeight = 32 };
  unsigned seen = 0;
  std::size_t visible = 0;
  bool included = false;
  float height = 0;
  for (auto member : object) {
    od::field field;
    std::string_view key;
    if (std::move(member).get(field) || field.unescaped_key().get(key)) return false;
    const Field which = key == "image_id"       ? kId
                        : key == "pose"         ? kPose
                        : key == "included"     ? kIncluded
                        : key == "unobstructed" ? kUnobstructed
                        : key == "visible"      ? kVisible
                        : key == "height"       ? kHeight
                                                : Field{0};
    if (which == 0 || (seen & which) != 0) return false;  // unknown or repeated: the DOM reader's case
    seen |= which;
    od::value value = field.value();
    switch (which) {
      case kId: {
        std::string_view id;
        if (value.get_string().get(id) || id.empty()) return false;
        file.ids.emplace_back(id);
        break;
      }
      case kPose: {
        od::array pose;
        if (value.get_array().get(pose)) return false;
        double numbers[16];
        std::size_t k = 0;
        for (auto element : pose) {
          od::value number;
          if (k == 16 || element.get(number)) return false;
          const auto parsed = finite_number(number);
          if (!parsed) return false;
          numbers[k++] = *parsed;
        }
        if (k != 16) return false;
        file.positions.emplace_back(numbers[3], numbers[7], numbers[11]);
        break;
      }
      case kIncluded:
        if (value.get_bool().get(included)) return false;
        break;
      case kUnobstructed: {
        const auto count = read_flags(value, &file.unobstructed, &file.open);
        if (!count || (n != 0 && *count != n) || *count == 0) return false;
        n = *count;
        file.open_offsets.push_back(static_cast<std::uint32_t>(file.open.size()));
        break;
      }
      case kVisible: {
        const auto count = read_flags(value, nullptr, nullptr);
        if (!count) return false;
        visible = *count;
        break;
      }
      case kHeight: {
        const auto parsed = finite_number(value);
        if (!parsed) return false;
        height = static_cast<float>(*parsed);
        break;
      }
    }
  }
  if ((seen & (kId | kPose | kIncluded | kUnobstructed)) != (kId | kPose | kIncluded | kUnobstructed))
    return false;
  if ((seen & kVisible) != 0 && visible != n) return false;
  file.included.push_back(included ? 1 : 0);
  file.heights.push_back(height);
  return true;
}

}  // namespace

std::optional<ConnectivityFile> read_connectivity_on_demand(od::parser& parser,
                                                            simdjson::padded_string_view json) {
  od::document document;
  od::array entries;
  if (parser.iterate(json).get(document) || document.get_array().get(entries)) return std::nullopt;
  ConnectivityFile file;
  file.open_offsets.push_back(0);
  std::size_t n = 0;
  for (auto entry : entries) {
    od::object object;
    if (entry.get_object().get(object) || !read_viewpoint(object, file, n)) return std::nullopt;
    if (file.ids.size() > n) return std::nullopt;  // more viewpoints than a row has entries
  }
  if (file.ids.size() != n) return std::nullopt;
  const char* trailing = nullptr;  // a location past the array: content after the document's value
  if (!document.current_location().get(trailing)) return std::nullopt;
  return file;
}

}  // namespace avln::graph
