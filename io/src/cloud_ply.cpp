// Binary little-endian PLY: the CloudPoint record as the vertex element.
#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "cloud_formats.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

static_assert(std::endian::native == std::endian::little, "PLY records are written as they lie in memory");

constexpr const char* kComment = "comment written by OmniProf\n";

std::string ply_header(std::uint64_t count) {
  return fmt::format("ply\n"
                     "format binary_little_endian 1.0\n"
                     "{}"
                     "comment world frame, metres; range_sigma: predicted 1-sigma range error\n"
                     "element vertex {}\n"
                     "property float x\n"
                     "property float y\n"
                     "property float z\n"
                     "property float intensity\n"
                     "property int ray\n"
                     "property uint frame\n"
                     "property float range_sigma\n"
                     "end_header\n",
                     kComment, count);
}

class PlyWriter final : public detail::FixedHeaderWriter {
 public:
  explicit PlyWriter(const std::filesystem::path& path)
      : FixedHeaderWriter(path, {.size = 384, .comment = kComment, .text = ply_header}) {}
  void write(std::span<const CloudPoint> points) override {
    file_.write(points.data(), points.size_bytes());
    points_ += points.size();
  }
};

struct Property {
  std::string name;
  std::string type;
  std::size_t offset = 0;
  std::size_t size = 0;
};

std::size_t type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double read_scalar(const std::uint8_t* p, const std::string& t) {
  const auto get = [p]<typename T>(T) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  if (t == "char" || t == "int8") return get(std::int8_t{});
  if (t == "uchar" || t == "uint8") return get(std::uint8_t{});
  if (t == "short" || t == "int16") return get(std::int16_t{});
  if (t == "ushort" || t == "uint16") return get(std::uint16_t{});
  if (t == "int" || t == "int32") return get(std::int32_t{});
  if (t == "uint" || t == "uint32") return get(std::uint32_t{});
  if (t == "float" || t == "float32") return get(float{});
  return get(double{});
}

// An index property (ray, frame) must be an integer its field can hold: anything else is a
// damaged file, not a value to convert (out-of-range float-to-int conversion is undefined).
template <typename T>
T index_field(double value, const std::filesystem::path& path, const char* name, std::uint64_t vertex) {
  if (!(value >= static_cast<double>(std::numeric_limits<T>::min()) &&
        value <= static_cast<double>(std::numeric_limits<T>::max()) && value == std::floor(value))) {
    throw FormatError(fmt::format("{}: vertex {}: {} = {} is not a valid index", path.string(), vertex, name, value));
  }
  return static_cast<T>(value);
}

}  // namespace

std::unique_ptr<CloudWriter> detail::make_ply_writer(const std::filesystem::path& path) {
  return std::make_unique<PlyWriter>(path);
}

std::vector<CloudPoint> read_ply(const std::filesystem::path& path) {
  const std::string data = read_text_file(path);
  const auto fail = [&](const std::string& what) -> void { throw FormatError(path.string() + ": " + what); };
  const auto end = data.find("end_header\n");
  if (data.rfind("ply\n", 0) != 0 || end == std::string::npos) fail("not a PLY file");
  std::istringstream header(data.substr(0, end));
  std::string line;
  std::uint64_t count = 0;
  bool in_vertex = false, binary = false;
  std::size_t stride = 0;
  std::vector<Property> props;
  int line_no = 0;
  while (std::getline(header, line)) {
    ++line_no;
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      std::string kind;
      words >> kind;
      binary = kind == "binary_little_endian";
    } else if (word == "element") {
      std::string name;
      words >> name >> count;
      if (in_vertex || name != "vertex") fail("only a single vertex element is supported");
      in_vertex = true;
    } else if (word == "property") {
      Property p;
      words >> p.type >> p.name;
      p.size = type_size(p.type);
      if (p.size == 0) fail(fmt::format("line {}: unsupported property '{}'", line_no, line));
      p.offset = stride;
      stride += p.size;
      props.push_back(p);
    }
  }
  if (!binary) fail("only binary_little_endian PLY is supported");
  const std::size_t body = end + std::strlen("end_header\n");
  if (stride == 0 || data.size() - body < count * stride) {
    fail(fmt::format("truncated: {} vertices of {} bytes need {} bytes, the file holds {}", count, stride,
                     count * stride, data.size() - body));
  }
  const auto find = [&](const char* name) -> const Property* {
    for (const auto& p : props) {
      if (p.name == name) return &p;
    }
    return nullptr;
  };
  const Property* x = find("x");
  const Property* y = find("y");
  const Property* z = find("z");
  if (x == nullptr || y == nullptr || z == nullptr) fail("vertices have no x, y, z");
  const Property* intensity = find("intensity");
  const Property* ray = find("ray");
  const Property* frame = find("frame");
  const Property* sigma = find("range_sigma");
  std::vector<CloudPoint> points(count);
  const auto* base = reinterpret_cast<const std::uint8_t*>(data.data()) + body;
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::uint8_t* rec = base + i * stride;
    auto& pt = points[i];
    pt.x = static_cast<float>(read_scalar(rec + x->offset, x->type));
    pt.y = static_cast<float>(read_scalar(rec + y->offset, y->type));
    pt.z = static_cast<float>(read_scalar(rec + z->offset, z->type));
    if (intensity) pt.intensity = static_cast<float>(read_scalar(rec + intensity->offset, intensity->type));
    if (ray) pt.ray = index_field<std::int32_t>(read_scalar(rec + ray->offset, ray->type), path, "ray", i);
    if (frame) pt.frame = index_field<std::uint32_t>(read_scalar(rec + frame->offset, frame->type), path, "frame", i);
    if (sigma) pt.range_sigma = static_cast<float>(read_scalar(rec + sigma->offset, sigma->type));
  }
  return points;
}

}  // namespace omniprof
