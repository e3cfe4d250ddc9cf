// Binary PCD (v0.7) with float fields x y z intensity.
#include <fmt/format.h>

#include <cstring>
#include <sstream>
#include <vector>

#include "cloud_formats.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

constexpr const char* kComment = "# .PCD v0.7 - written by OmniProf\n";

std::string pcd_header(std::uint64_t count) {
  return fmt::format("{}"
                     "VERSION 0.7\n"
                     "FIELDS x y z intensity\n"
                     "SIZE 4 4 4 4\n"
                     "TYPE F F F F\n"
                     "COUNT 1 1 1 1\n"
                     "WIDTH {}\n"
                     "HEIGHT 1\n"
                     "VIEWPOINT 0 0 0 1 0 0 0\n"
                     "POINTS {}\n"
                     "DATA binary\n",
                     kComment, count, count);
}

class PcdWriter final : public detail::FixedHeaderWriter {
 public:
  explicit PcdWriter(const std::filesystem::path& path)
      : FixedHeaderWriter(path, {.size = 256, .comment = kComment, .text = pcd_header}) {
    buffer_.reserve(kChunk * 4);
  }
  void write(std::span<const CloudPoint> points) override {
    for (std::size_t start = 0; start < points.size(); start += kChunk) {
      const std::size_t n = std::min(kChunk, points.size() - start);
      buffer_.resize(n * 4);
      float* out = buffer_.data();
      for (std::size_t i = start; i < start + n; ++i, out += 4) {
        const auto& p = points[i];
        out[0] = p.x;
        out[1] = p.y;
        out[2] = p.z;
        out[3] = p.intensity;
      }
      file_.write(buffer_.data(), buffer_.size() * sizeof(float));
    }
    points_ += points.size();
  }

 private:
  static constexpr std::size_t kChunk = 16384;
  std::vector<float> buffer_;
};

}  // namespace

std::unique_ptr<CloudWriter> detail::make_pcd_writer(const std::filesystem::path& path) {
  return std::make_unique<PcdWriter>(path);
}

std::vector<CloudPoint> read_pcd(const std::filesystem::path& path) {
  const std::string data = read_text_file(path);
  const auto fail = [&](const std::string& what) -> void { throw FormatError(path.string() + ": " + what); };
  std::size_t pos = 0;
  std::vector<std::string> fields;
  std::uint64_t count = 0;
  bool binary = false, sizes_ok = false;
  int line_no = 0;
  while (pos < data.size()) {
    const auto eol = data.find('\n', pos);
    if (eol == std::string::npos) fail("header has no DATA line");
    const std::string line = data.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "FIELDS") {
      for (std::string f; words >> f;) fields.push_back(f);
    } else if (key == "SIZE" || key == "TYPE") {
      sizes_ok = true;
      for (std::string s; words >> s;) sizes_ok = sizes_ok && (s == "4" || s == "F");
      if (!sizes_ok) fail(fmt::format("line {}: only 4-byte float fields are supported", line_no));
    } else if (key == "POINTS") {
      words >> count;
    } else if (key == "DATA") {
      std::string kind;
      words >> kind;
      binary = kind == "binary";
      break;
    }
  }
  if (!binary) fail("only DATA binary PCD is supported");
  const std::size_t stride = fields.size() * 4;
  const auto index = [&](const char* name) {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (fields[i] == name) return static_cast<int>(i);
    }
    return -1;
  };
  const int x = index("x"), y = index("y"), z = index("z"), intensity = index("intensity");
  if (x < 0 || y < 0 || z < 0) fail("fields have no x, y, z");
  if (data.size() - pos < count * stride) {
    fail(fmt::format("truncated: {} points need {} bytes, the file holds {}", count, count * stride, data.size() - pos));
  }
  std::vector<CloudPoint> points(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const char* rec = data.data() + pos + i * stride;
    const auto get = [rec](int f) {
      float v;
      std::memcpy(&v, rec + 4 * f, 4);
      return v;
    };
    points[i].x = get(x);
    points[i].y = get(y);
    points[i].z = get(z);
    if (intensity >= 0) points[i].intensity = get(intensity);
  }
  return points;
}

}  // namespace omniprof
