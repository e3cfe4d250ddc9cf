// SPDX-License-Identifier: BSD-3-Clause
// OBJ: one `v x y z` line a point, metres with micrometre resolution.
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstring>

#include "cloud_formats.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/cloud_reader.hpp"

namespace omniprof {
namespace {

// Fixed-point with six decimals through integer arithmetic: several times faster
// than general float formatting, and exact to the micrometre.
char* put_fixed6(char* out, double value) {
  auto micro = static_cast<long long>(std::llround(value * 1e6));
  if (micro < 0) {
    *out++ = '-';
    micro = -micro;
  }
  out = std::to_chars(out, out + 24, micro / 1000000).ptr;
  *out++ = '.';
  auto frac = static_cast<unsigned>(micro % 1000000);
  for (int i = 5; i >= 0; --i) {
    out[i] = static_cast<char>('0' + frac % 10);
    frac /= 10;
  }
  return out + 6;
}

class ObjWriter final : public CloudWriter {
 public:
  explicit ObjWriter(const std::filesystem::path& path) : file_(path) {
    file_.write("# OmniProf point cloud: world frame, metres\n");
  }
  void write(std::span<const CloudPoint> points) override {
    char* out = buffer_;
    for (const auto& p : points) {
      if (out > buffer_ + sizeof buffer_ - kMaxLine) {
        file_.write(buffer_, static_cast<std::size_t>(out - buffer_));
        out = buffer_;
      }
      *out++ = 'v';
      *out++ = ' ';
      out = put_fixed6(out, p.x);
      *out++ = ' ';
      out = put_fixed6(out, p.y);
      *out++ = ' ';
      out = put_fixed6(out, p.z);
      *out++ = '\n';
    }
    file_.write(buffer_, static_cast<std::size_t>(out - buffer_));
    points_ += points.size();
  }
  void commit() override { file_.commit(); }

 private:
  static constexpr std::size_t kMaxLine = 3 * 28 + 8;  // "v " + 3 numbers of <= 27 chars + separators
  AtomicFile file_;
  char buffer_[1 << 16];
};

}  // namespace

std::unique_ptr<CloudWriter> detail::make_obj_writer(const std::filesystem::path& path) {
  return std::make_unique<ObjWriter>(path);
}

std::vector<CloudPoint> read_obj(const std::filesystem::path& path, CloudFieldSet* fields) {
  if (fields != nullptr) *fields = {};  // `v x y z` only
  const std::string data = read_text_file(path);
  std::vector<CloudPoint> points;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < data.size()) {
    auto eol = data.find('\n', pos);
    if (eol == std::string::npos) eol = data.size();
    const char* p = data.data() + pos;
    const char* end = data.data() + eol;
    pos = eol + 1;
    ++line_no;
    if (end - p < 2 || p[0] != 'v' || (p[1] != ' ' && p[1] != '\t')) continue;  // not a vertex
    p += 2;
    float xyz[3];
    for (float& c : xyz) {
      while (p < end && (*p == ' ' || *p == '\t')) ++p;
      const auto [next, ec] = std::from_chars(p, end, c);
      if (ec != std::errc()) {
        throw FormatError(fmt::format("{}:{}: a vertex needs three numbers", path.string(), line_no));
      }
      p = next;
    }
    points.push_back({xyz[0], xyz[1], xyz[2]});
  }
  return points;
}

}  // namespace omniprof
