// PCD reading and writing (see pcd.hpp). Binary layout: POINTS records of sum(SIZE*COUNT) bytes,
// fields in FIELDS order, little-endian, right after the "DATA binary\n" line.
#include "io/files/pcd.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "io/files/file_error.hpp"
#include "io/files/text_number.hpp"

namespace frlio::io {
namespace {

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
  size_t offset = 0;  // byte offset inside a binary record / token index inside an ascii line
  size_t token = 0;
};

struct PcdHeader {
  std::vector<PcdField> fields;
  uint64_t points = 0;
  std::string data;
  size_t record_bytes = 0;
  size_t record_tokens = 0;
};

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

uint64_t parse_count(const std::string& path, size_t line_no, const std::string& key,
                     const std::string& text) {
  const auto value = detail::parse_double(text);
  if (!value || *value < 0 || *value != static_cast<double>(static_cast<uint64_t>(*value)) ||
      *value > 4e9) {
    throw FileError(path + ":" + std::to_string(line_no) + ": bad " + key + " value '" + text +
                    "'");
  }
  return static_cast<uint64_t>(*value);
}

bool valid_type(char type, int size) {
  if (type == 'F') return size == 4 || size == 8;
  if (type == 'I' || type == 'U') return size == 1 || size == 2 || size == 4 || size == 8;
  return false;
}

template <typename T>
double load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

// One little-endian field value (type/size validated by valid_type).
double read_binary_value(const uint8_t* p, char type, int size) {
  if (type == 'F') return size == 4 ? load<float>(p) : load<double>(p);
  if (type == 'I') {
    switch (size) {
      case 1:
        return load<int8_t>(p);
      case 2:
        return load<int16_t>(p);
      case 4:
        return load<int32_t>(p);
      default:
        return load<int64_t>(p);
    }
  }
  switch (size) {
    case 1:
      return load<uint8_t>(p);
    case 2:
      return load<uint16_t>(p);
    case 4:
      return load<uint32_t>(p);
    default:
      return load<uint64_t>(p);
  }
}

// Reads header lines up to and including DATA; leaves `in` positioned at the first data byte.
PcdHeader read_header(const std::string& path, std::istream& in, size_t& line_no) {
  PcdHeader header;
  std::vector<std::string> names;
  std::vector<std::string> sizes, types, counts;
  uint64_t width = 0, height = 1;
  bool have_points = false;
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    const auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    const std::vector<std::string> rest(w.begin() + 1, w.end());
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      names = rest;
    } else if (key == "SIZE") {
      sizes = rest;
    } else if (key == "TYPE") {
      types = rest;
    } else if (key == "COUNT") {
      counts = rest;
    } else if (key == "WIDTH" && rest.size() == 1) {
      width = parse_count(path, line_no, key, rest[0]);
    } else if (key == "HEIGHT" && rest.size() == 1) {
      height = parse_count(path, line_no, key, rest[0]);
    } else if (key == "POINTS" && rest.size() == 1) {
      header.points = parse_count(path, line_no, key, rest[0]);
      have_points = true;
    } else if (key == "DATA" && rest.size() == 1) {
      header.data = rest[0];
      break;
    } else {
      throw FileError(path + ":" + std::to_string(line_no) +
                      ": unknown or malformed header line '" + line + "'");
    }
  }
  const std::string where = path + ":" + std::to_string(line_no) + ": ";
  if (header.data.empty()) throw FileError(path + ": no DATA line in the PCD header");
  if (names.empty()) throw FileError(where + "no FIELDS in the PCD header");
  if (sizes.size() != names.size() || types.size() != names.size() ||
      (!counts.empty() && counts.size() != names.size())) {
    throw FileError(where + "FIELDS/SIZE/TYPE/COUNT have different lengths");
  }
  if (!have_points) header.points = width * height;
  if (header.points != width * height) {
    throw FileError(where + "POINTS " + std::to_string(header.points) + " != WIDTH*HEIGHT " +
                    std::to_string(width * height));
  }
  for (size_t i = 0; i < names.size(); ++i) {
    PcdField field;
    field.name = names[i];
    field.size = static_cast<int>(parse_count(path, line_no, "SIZE", sizes[i]));
    field.type = types[i].size() == 1 ? types[i][0] : '?';
    field.count =
        counts.empty() ? 1 : static_cast<int>(parse_count(path, line_no, "COUNT", counts[i]));
    if (!valid_type(field.type, field.size) || field.count < 1 || field.count > 4096) {
      throw FileError(where + "field '" + field.name + "' has unsupported TYPE/SIZE/COUNT " +
                      types[i] + "/" + sizes[i]);
    }
    field.offset = header.record_bytes;
    field.token = header.record_tokens;
    header.record_bytes += static_cast<size_t>(field.size) * field.count;
    header.record_tokens += field.count;
    header.fields.push_back(field);
  }
  return header;
}

const PcdField* find_field(const PcdHeader& header, const std::string& name) {
  for (const auto& f : header.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

}  // namespace

void write_pcd(const std::string& path, const PcdCloud& cloud, PcdFormat format) {
  const bool with_intensity = !cloud.intensity.empty();
  if (with_intensity && cloud.intensity.size() != cloud.points.size()) {
    throw std::invalid_argument("write_pcd(" + path + "): intensity has " +
                                std::to_string(cloud.intensity.size()) + " values for " +
                                std::to_string(cloud.points.size()) + " points");
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw FileError(path + ": cannot open for writing: " + std::strerror(errno));
  const size_t n = cloud.points.size();
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
      << (with_intensity ? "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                         : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n")
      << "WIDTH " << n << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA "
      << (format == PcdFormat::kBinary ? "binary" : "ascii") << "\n";
  if (format == PcdFormat::kBinary) {
    const size_t fields = with_intensity ? 4 : 3;
    std::vector<float> buffer;
    buffer.reserve(fields * std::min<size_t>(n, 65536));
    for (size_t i = 0; i < n; ++i) {
      buffer.insert(buffer.end(), cloud.points[i].data(), cloud.points[i].data() + 3);
      if (with_intensity) buffer.push_back(cloud.intensity[i]);
      if (buffer.size() >= fields * 65536 || i + 1 == n) {
        out.write(reinterpret_cast<const char*>(buffer.data()),
                  static_cast<std::streamsize>(buffer.size() * sizeof(float)));
        buffer.clear();
      }
    }
  } else {
    char line[128];
    for (size_t i = 0; i < n; ++i) {
      const auto& p = cloud.points[i];
      int len = with_intensity
                    ? std::snprintf(line, sizeof(line), "%.9g %.9g %.9g %.9g\n", p.x(), p.y(),
                                    p.z(), cloud.intensity[i])
                    : std::snprintf(line, sizeof(line), "%.9g %.9g %.9g\n", p.x(), p.y(), p.z());
      out.write(line, len);
    }
  }
  out.flush();
  if (!out) throw FileError(path + ": write failed (disk full?)");
}

PcdCloud read_pcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path + ": cannot open for reading: " + std::strerror(errno));
  size_t line_no = 0;
  const PcdHeader header = read_header(path, in, line_no);
  const PcdField* fx = find_field(header, "x");
  const PcdField* fy = find_field(header, "y");
  const PcdField* fz = find_field(header, "z");
  const PcdField* fi = find_field(header, "intensity");
  if (fx == nullptr || fy == nullptr || fz == nullptr) {
    throw FileError(path + ": PCD has no x/y/z fields");
  }
  PcdCloud cloud;
  if (header.data == "binary") {
    const std::streamoff data_start = in.tellg();
    in.seekg(0, std::ios::end);
    const std::streamoff file_end = in.tellg();
    in.seekg(data_start);
    const uint64_t available = static_cast<uint64_t>(file_end - data_start);
    const uint64_t needed = header.points * header.record_bytes;
    if (header.record_bytes > 0 && header.points > available / header.record_bytes) {
      throw FileError(path + " @" + std::to_string(data_start) + ": binary data holds " +
                      std::to_string(available) + " bytes, header promises " +
                      std::to_string(needed) + " (" + std::to_string(header.points) + " points x " +
                      std::to_string(header.record_bytes) + " bytes): truncated file");
    }
    cloud.points.resize(header.points);
    if (fi != nullptr) cloud.intensity.resize(header.points);
    std::vector<uint8_t> chunk;
    constexpr uint64_t kChunkPoints = 65536;
    for (uint64_t first = 0; first < header.points; first += kChunkPoints) {
      const uint64_t count = std::min(kChunkPoints, header.points - first);
      chunk.resize(count * header.record_bytes);
      in.read(reinterpret_cast<char*>(chunk.data()), static_cast<std::streamsize>(chunk.size()));
      if (!in) {
        throw FileError(path + " @" + std::to_string(data_start + first * header.record_bytes) +
                        ": read failed");
      }
      for (uint64_t k = 0; k < count; ++k) {
        const uint8_t* record = chunk.data() + k * header.record_bytes;
        cloud.points[first + k] = Eigen::Vector3f(
            static_cast<float>(read_binary_value(record + fx->offset, fx->type, fx->size)),
            static_cast<float>(read_binary_value(record + fy->offset, fy->type, fy->size)),
            static_cast<float>(read_binary_value(record + fz->offset, fz->type, fz->size)));
        if (fi != nullptr) {
          cloud.intensity[first + k] =
              static_cast<float>(read_binary_value(record + fi->offset, fi->type, fi->size));
        }
      }
    }
  } else if (header.data == "ascii") {
    // Allocation grows with the lines actually present, not with the header's claim.
    cloud.points.reserve(std::min<uint64_t>(header.points, 1u << 20));
    std::string line;
    std::vector<std::string_view> tokens(header.record_tokens);
    while (cloud.points.size() < header.points && std::getline(in, line)) {
      ++line_no;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const int count = detail::split_tokens(line, tokens.data(), static_cast<int>(tokens.size()));
      if (static_cast<size_t>(count) != header.record_tokens) {
        throw FileError(path + ":" + std::to_string(line_no) + ": expected " +
                        std::to_string(header.record_tokens) + " values, found " +
                        std::to_string(count));
      }
      const auto value = [&](const PcdField* f) {
        const auto v = detail::parse_double(tokens[f->token]);
        if (!v) {
          throw FileError(path + ":" + std::to_string(line_no) + ": bad value '" +
                          std::string(tokens[f->token]) + "' for field " + f->name);
        }
        return static_cast<float>(*v);
      };
      cloud.points.emplace_back(value(fx), value(fy), value(fz));
      if (fi != nullptr) cloud.intensity.push_back(value(fi));
    }
    if (cloud.points.size() != header.points) {
      throw FileError(path + ":" + std::to_string(line_no) + ": header promises " +
                      std::to_string(header.points) + " points, file holds " +
                      std::to_string(cloud.points.size()));
    }
  } else {
    throw FileError(path + ":" + std::to_string(line_no) + ": DATA " + header.data +
                    " is not supported (only ascii and binary)");
  }
  return cloud;
}

}  // namespace frlio::io
