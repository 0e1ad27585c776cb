#include <zlib.h>

#include <avln/graph/error.hpp>
#include <avln/graph/io.hpp>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>

namespace avln::graph {
namespace {

std::string gunzip(const std::string& data, const std::string& source) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw Error(source, "", "cannot initialise gzip decoder");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  std::string out;
  out.reserve(data.size() * 4);  // JSON usually inflates 4-10x: saves most of the regrowth copies
  char buffer[1 << 16];
  int rc = Z_OK;
  while (rc == Z_OK) {
    zs.next_out = reinterpret_cast<Bytef*>(buffer);
    zs.avail_out = sizeof(buffer);
    rc = inflate(&zs, Z_NO_FLUSH);
    if (rc == Z_OK || rc == Z_STREAM_END) out.append(buffer, sizeof(buffer) - zs.avail_out);
    if (rc == Z_BUF_ERROR && zs.avail_in == 0) break;
  }
  inflateEnd(&zs);
  if (rc != Z_STREAM_END) throw Error(source, "", "corrupt or truncated gzip data");
  return out;
}

std::string gzip(std::string_view data, const std::string& source) {
  z_stream zs{};
  if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw Error(source, "", "cannot initialise gzip encoder");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  std::string out;
  char buffer[1 << 16];
  int rc = Z_OK;
  do {
    zs.next_out = reinterpret_cast<Bytef*>(buffer);
    zs.avail_out = sizeof(buffer);
    rc = deflate(&zs, Z_FINISH);
    out.append(buffer, sizeof(buffer) - zs.avail_out);
  } while (rc == Z_OK);
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw Error(source, "", "gzip compression failed");
  return out;
}

bool ends_with_gz(const std::filesystem::path& path) { return path.extension() == ".gz"; }

}  // namespace

std::string read_text_file(const std::filesystem::path& path) {
  std::string text;
  read_text_file(path, text);
  return text;
}

void read_text_file(const std::filesystem::path& path, std::string& text) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path.string(), "", std::string("cannot open file: ") + std::strerror(errno));
  // One read of the file's size (a string stream would copy the text twice).
  text.resize(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  if (!in.read(text.data(), static_cast<std::streamsize>(text.size())))
    throw Error(path.string(), "", "read failed");
  if (text.size() >= 2 && static_cast<unsigned char>(text[0]) == 0x1f &&
      static_cast<unsigned char>(text[1]) == 0x8b)
    text = gunzip(text, path.string());
}

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
  std::random_device rd;
  tmp_ = path_;
  tmp_ += ".tmp" + std::to_string(rd());
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw Error(path_.string(), "", std::string("cannot write file: ") + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ignored;
  std::filesystem::remove(tmp_, ignored);
}

void AtomicFile::commit() {
  out_.flush();
  const bool written = static_cast<bool>(out_);
  const int error = errno;  // of the failed write, before close() can change it
  out_.close();
  if (!written || !out_)
    throw Error(path_.string(), "", std::string("write failed: ") + std::strerror(written ? errno : error));
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw Error(path_.string(), "", "cannot rename temporary file: " + ec.message());
  committed_ = true;
}

void write_text_file_atomic(const std::filesystem::path& path, std::string_view content) {
  std::string compressed;
  if (ends_with_gz(path)) {
    compressed = gzip(content, path.string());
    content = compressed;
  }
  AtomicFile file(path);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.commit();
}

}  // namespace avln::graph
