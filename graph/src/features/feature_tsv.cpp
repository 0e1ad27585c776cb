#include <fmt/format.h>

#include <array>
#include <avln/graph/error.hpp>
#include <avln/graph/features/feature_tsv.hpp>
#include <avln/graph/panorama.hpp>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <vector>

namespace avln::graph {
namespace {

static_assert(std::endian::native == std::endian::little, "feature files are little-endian float32");

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
constexpr std::uint8_t kInvalid = 0xff;

constexpr std::array<std::uint8_t, 256> decode_table() {
  std::array<std::uint8_t, 256> table{};
  table.fill(kInvalid);
  for (std::uint8_t i = 0; i < 64; ++i) table[static_cast<unsigned char>(kAlphabet[i])] = i;
  return table;
}
constexpr auto kDecode = decode_table();

std::string describe_char(unsigned char c) {
  return std::isprint(c) ? fmt::format("'{}'", static_cast<char>(c)) : fmt::format("byte 0x{:02x}", c);
}

// Decodes standard padded base64 into `out` (resized); returns an error message, empty when fine.
std::string decode_base64(std::string_view text, std::vector<unsigned char>& out) {
  if (text.size() % 4 != 0)
    return fmt::format("base64 length {} is not a multiple of 4 (short or cut)", text.size());
  const auto* in = reinterpret_cast<const unsigned char*>(text.data());
  std::size_t padding = 0;
  if (!text.empty() && in[text.size() - 1] == '=') padding = in[text.size() - 2] == '=' ? 2 : 1;
  out.resize(text.size() / 4 * 3);
  unsigned char* o = out.data();
  const std::size_t quads = text.size() / 4;
  for (std::size_t q = 0; q < quads; ++q, in += 4, o += 3) {
    std::uint32_t a = kDecode[in[0]], b = kDecode[in[1]], c = kDecode[in[2]], d = kDecode[in[3]];
    if ((a | b | c | d) & 0x80) {  // an invalid character, or the padding of the last quad
      const std::size_t data_chars = q + 1 == quads ? 4 - padding : 4;
      for (std::size_t k = 0; k < 4; ++k) {
        if (k < data_chars && kDecode[in[k]] == kInvalid)
          return fmt::format("invalid base64 character {} at offset {}", describe_char(in[k]), q * 4 + k);
      }
      if (data_chars < 3) c = 0;
      d = 0;
    }
    const std::uint32_t bits = (a << 18) | (b << 12) | (c << 6) | d;
    o[0] = static_cast<unsigned char>(bits >> 16);
    o[1] = static_cast<unsigned char>(bits >> 8);
    o[2] = static_cast<unsigned char>(bits);
  }
  out.resize(out.size() - padding);
  return {};
}

void encode_base64(std::span<const unsigned char> bytes, std::string& out) {
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t bits =
        (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    out += kAlphabet[(bits >> 18) & 63];
    out += kAlphabet[(bits >> 12) & 63];
    out += kAlphabet[(bits >> 6) & 63];
    out += kAlphabet[bits & 63];
  }
  if (const std::size_t rest = bytes.size() - i; rest > 0) {
    std::uint32_t bits = std::uint32_t{bytes[i]} << 16;
    if (rest == 2) bits |= std::uint32_t{bytes[i + 1]} << 8;
    out += kAlphabet[(bits >> 18) & 63];
    out += kAlphabet[(bits >> 12) & 63];
    out += rest == 2 ? kAlphabet[(bits >> 6) & 63] : '=';
    out += '=';
  }
}

template <class T>
bool parse_number(std::string_view text, T& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}

class RowParser {
 public:
  RowParser(std::string file, std::size_t dim) : file_(std::move(file)), floats_(kViewCount * dim) {}

  // Parses `line` (no terminator); `complete` is false for a last line without a newline.
  FeatureRow parse(std::string_view line, std::size_t number, bool complete) {
    item_ = fmt::format("line {}", number);
    complete_ = complete;
    std::array<std::string_view, 6> fields;
    std::size_t count = 0;
    while (true) {
      const std::size_t tab = line.find('\t');
      if (count < fields.size()) fields[count] = line.substr(0, tab);
      ++count;
      if (tab == std::string_view::npos) break;
      line.remove_prefix(tab + 1);
    }
    if (count != fields.size())
      fail(fmt::format(
          "{} tab-separated fields, expected 6 (scanId viewpointId image_w image_h vfov features)", count));
    FeatureRow row;
    row.line = number;
    row.scan = fields[0];
    row.viewpoint = fields[1];
    item_ = fmt::format("line {} viewpoint {}", number, row.viewpoint);
    if (row.scan.empty() || row.viewpoint.empty()) fail("empty scanId or viewpointId");
    if (!parse_number(fields[2], row.image_w) || !parse_number(fields[3], row.image_h))
      fail(fmt::format("image_w '{}' / image_h '{}' are not integers", fields[2], fields[3]));
    if (!parse_number(fields[4], row.vfov) || !std::isfinite(row.vfov))
      fail(fmt::format("vfov '{}' is not a number", fields[4]));
    if (std::string message = decode_base64(fields[5], bytes_); !message.empty())
      fail("features: " + message);
    if (bytes_.size() != floats_.size() * sizeof(float))
      fail(fmt::format("features decode to {} bytes ({} floats), expected 36 x {} = {} floats", bytes_.size(),
                       static_cast<double>(bytes_.size()) / sizeof(float), floats_.size() / kViewCount,
                       floats_.size()));
    std::memcpy(floats_.data(), bytes_.data(), bytes_.size());
    std::uint32_t non_finite = 0;  // exponent all ones: inf or NaN
    for (float v : floats_) non_finite |= (std::bit_cast<std::uint32_t>(v) & 0x7f800000u) == 0x7f800000u;
    if (non_finite) {
      const std::size_t dim = floats_.size() / kViewCount;
      for (std::size_t i = 0; i < floats_.size(); ++i)
        if (!std::isfinite(floats_[i]))
          fail(fmt::format("feature {} of view {} is {}", i % dim, i / dim, floats_[i]));
    }
    row.features = floats_;
    return row;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw Error(file_, item_, complete_ ? message : "truncated last line (no newline): " + message);
  }

  std::string file_;
  std::string item_;
  bool complete_ = true;
  std::vector<unsigned char> bytes_;
  std::vector<float> floats_;
};

}  // namespace

void read_feature_tsv(const std::filesystem::path& path, std::size_t dim,
                      const std::function<void(const FeatureRow&)>& on_row) {
  const std::string file = path.string();
  if (dim == 0) throw Error(file, "", "feature size D must be positive");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(file, "", "cannot open file");
  RowParser parser(file, dim);
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const bool complete = !in.eof();
    std::string_view text = line;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    if (text.empty() && !complete) break;  // nothing after the final newline
    on_row(parser.parse(text, number, complete));
  }
  if (in.bad()) throw Error(file, "", "read error");
}

std::string format_feature_row(std::string_view scan, std::string_view viewpoint,
                               std::span<const float> features, int image_w, int image_h, double vfov) {
  std::string out = fmt::format("{}\t{}\t{}\t{}\t{}\t", scan, viewpoint, image_w, image_h, vfov);
  out.reserve(out.size() + (features.size_bytes() + 2) / 3 * 4 + 2);
  encode_base64({reinterpret_cast<const unsigned char*>(features.data()), features.size_bytes()}, out);
  out += "\r\n";
  return out;
}

}  // namespace avln::graph
