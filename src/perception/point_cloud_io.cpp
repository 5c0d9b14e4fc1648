#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "scooter/perception/point_cloud.hpp"

namespace scooter::perception {

void savePcd(const std::filesystem::path& path, const PointCloud& cloud) {
  pcl::PointCloud<pcl::PointXYZL> out;
  out.reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    pcl::PointXYZL p;
    p.x = cloud.points_V[i].x();
    p.y = cloud.points_V[i].y();
    p.z = cloud.points_V[i].z();
    p.label = cloud.sensor.empty() ? 0 : cloud.sensor[i];
    out.push_back(p);
  }
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  if (out.empty()) {
    // PCL refuses to write an empty cloud; a header with no points is still a valid PCD (an
    // empty segment is an answer, not an error).
    std::ofstream file(path);
    file << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z label\n"
            "SIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 0\nHEIGHT 1\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n";
    if (!file) throw std::runtime_error(path.string() + ": cannot write PCD");
    return;
  }
  if (pcl::io::savePCDFileBinary(path.string(), out) != 0)
    throw std::runtime_error(path.string() + ": cannot write PCD");
}

namespace {

/// What readCheckedPcd read: the DATA format, the viewpoint and (ascii, binary) the points.
struct PcdContent {
  std::string data;  // ascii, binary or binary_compressed
  Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();
  std::vector<Eigen::Vector3f> points;  // ascii and binary: every point, finite or not
};

/// A PCD file's header lines, by key, and what reading it needs to name errors.
struct PcdHeader {
  std::filesystem::path path;
  std::map<std::string, std::vector<std::string>> values;  // key -> its words
  std::map<std::string, int> line_of;                      // key -> its line in the file
  int lines_read = 0;                                      // the file's lines up to DATA's

  bool has(const std::string& key) const { return line_of.count(key) > 0; }
  /// The key's words; none for a key not given.
  const std::vector<std::string>& words(const std::string& key) const {
    static const std::vector<std::string> kNone;
    const auto at = values.find(key);
    return at == values.end() ? kNone : at->second;
  }
  /// The key's line; 0 (no line) for a key not given.
  int lineOf(const std::string& key) const {
    const auto at = line_of.find(key);
    return at == line_of.end() ? 0 : at->second;
  }
  /// Throws the file's error at `line` (none for 0).
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw std::runtime_error(path.string() + (line > 0 ? ":" + std::to_string(line) : "") + ": " +
                             what);
  }
  /// A whole number in [lo, hi], or an error at the key's line.
  long long wholeNumber(const std::string& key, const std::string& word, long long lo,
                        long long hi) const {
    std::size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != word.size() || word.empty() || v < lo || v > hi)
      fail(lineOf(key), key + " '" + word + "' must be a whole number from " + std::to_string(lo) +
                            " to " + std::to_string(hi));
    return v;
  }
};

/// Where a point's numbers (ascii) and bytes (binary) lie in its record.
struct PcdLayout {
  long long point_bytes = 0;        // a record's bytes, all fields
  long long columns = 0;            // a record's numbers, all fields
  long long column[3] = {0, 0, 0};  // x, y, z: their number's index in the record
  long long offset[3] = {0, 0, 0};  // x, y, z: their first byte in the record
  long long bytes[3] = {0, 0, 0};   // x, y, z: their size, 4 or 8
};

/// The header's lines up to DATA, each a known key given once, the required keys among them.
PcdHeader readPcdHeader(std::istream& in, const std::filesystem::path& path) {
  PcdHeader header;
  header.path = path;
  std::string text;
  int number = 0;
  while (std::getline(in, text)) {
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty() || text[0] == '#') continue;
    std::istringstream words(text);
    std::string key;
    words >> key;
    static const std::set<std::string> kKeys = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                                "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    if (!kKeys.count(key))
      header.fail(number, "not a PCD header line ('" + key.substr(0, 40) + "')");
    if (header.line_of.count(key)) header.fail(number, key + " given twice");
    header.line_of[key] = number;
    for (std::string w; words >> w;) header.values[key].push_back(w);
    if (key == "DATA") break;
    if (number > 100) break;
  }
  header.lines_read = number;
  for (const char* k : {"FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "POINTS", "DATA"})
    if (!header.has(k))
      header.fail(0, std::string("not a PCD file (its header has no ") + k + " line)");
  return header;
}

/// Checks every field's SIZE, TYPE and COUNT; the record's bytes and numbers (axes not located).
PcdLayout checkPcdFields(const PcdHeader& header) {
  const auto& fields = header.words("FIELDS");
  const std::size_t n = fields.size();
  if (n == 0 || n > 64) header.fail(header.lineOf("FIELDS"), "FIELDS must name 1 to 64 fields");
  for (const char* k : {"SIZE", "TYPE", "COUNT"})
    if (header.words(k).size() != n)
      header.fail(header.lineOf(k), std::string(k) + " has " +
                                        std::to_string(header.words(k).size()) + " values for " +
                                        std::to_string(n) + " fields");
  const auto& sizes = header.words("SIZE");
  PcdLayout layout;
  for (std::size_t f = 0; f < n; ++f) {
    const long long size = header.wholeNumber("SIZE", sizes[f], 1, 8);
    if (size != 1 && size != 2 && size != 4 && size != 8)
      header.fail(header.lineOf("SIZE"),
                  "SIZE " + sizes[f] + " of field " + fields[f] + " must be 1, 2, 4 or 8");
    const std::string& type = header.words("TYPE")[f];
    if (type != "I" && type != "U" && type != "F")
      header.fail(header.lineOf("TYPE"),
                  "TYPE '" + type + "' of field " + fields[f] + " must be I, U or F");
    if (type == "F" && size != 4 && size != 8)
      header.fail(header.lineOf("SIZE"),
                  "field " + fields[f] + " is F (float) of SIZE " + sizes[f] + "; must be 4 or 8");
    const long long count = header.wholeNumber("COUNT", header.words("COUNT")[f], 1, 4096);
    layout.point_bytes += size * count;
    layout.columns += count;
  }
  return layout;
}

/// x, y and z among the checked fields (TYPE F, COUNT 1 each): their column, offset and size.
void locatePcdAxes(const PcdHeader& header, PcdLayout* layout) {
  const auto& fields = header.words("FIELDS");
  const auto& sizes = header.words("SIZE");
  const auto& counts = header.words("COUNT");
  for (int a = 0; a < 3; ++a) {
    const std::string axis(1, "xyz"[a]);
    const auto at = std::find(fields.begin(), fields.end(), axis);
    if (at == fields.end()) header.fail(header.lineOf("FIELDS"), "PCD has no x, y, z fields");
    const std::size_t f = static_cast<std::size_t>(at - fields.begin());
    if (counts[f] != "1")
      header.fail(header.lineOf("COUNT"), "field " + axis + " must have COUNT 1");
    if (header.words("TYPE")[f] != "F")
      header.fail(header.lineOf("TYPE"),
                  "field " + axis + " must be TYPE F (a float of 4 or 8 bytes)");
    for (std::size_t e = 0; e < f; ++e) {
      layout->column[a] += std::stoll(counts[e]);
      layout->offset[a] += std::stoll(sizes[e]) * std::stoll(counts[e]);
    }
    layout->bytes[a] = std::stoll(sizes[f]);
  }
}

/// Checks WIDTH, HEIGHT and POINTS (POINTS = WIDTH x HEIGHT, at most 8 GB of records): POINTS.
long long checkPcdPointCount(const PcdHeader& header, long long point_bytes) {
  constexpr long long kMaxPoints = 200'000'000;  // 200 M points: far past any sensor's cloud
  if (header.words("WIDTH").size() != 1)
    header.fail(header.lineOf("WIDTH"), "WIDTH must be one number");
  const long long width = header.wholeNumber("WIDTH", header.words("WIDTH")[0], 0, kMaxPoints);
  long long height = 1;
  if (header.has("HEIGHT")) {
    if (header.words("HEIGHT").size() != 1)
      header.fail(header.lineOf("HEIGHT"), "HEIGHT must be one number");
    height = header.wholeNumber("HEIGHT", header.words("HEIGHT")[0], 1, kMaxPoints);
  }
  if (header.words("POINTS").size() != 1)
    header.fail(header.lineOf("POINTS"), "POINTS must be one number");
  const long long points = header.wholeNumber("POINTS", header.words("POINTS")[0], 0, kMaxPoints);
  if (width * height != points)
    header.fail(header.lineOf("POINTS"), "POINTS " + std::to_string(points) +
                                             " is not WIDTH x HEIGHT (" + std::to_string(width) +
                                             " x " + std::to_string(height) + ")");
  if (points * point_bytes > 8'000'000'000LL)
    header.fail(header.lineOf("POINTS"), "POINTS x the fields' sizes is " +
                                             std::to_string(points * point_bytes) +
                                             " bytes; more than 8 GB");
  return points;
}

/// The VIEWPOINT's position (7 finite numbers, the position within 1000 km), or zero without one.
Eigen::Vector3f readPcdViewpoint(const PcdHeader& header) {
  Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();
  if (!header.has("VIEWPOINT")) return viewpoint;
  const auto& words = header.words("VIEWPOINT");
  const int line = header.lineOf("VIEWPOINT");
  if (words.size() != 7) header.fail(line, "VIEWPOINT must be 7 numbers (tx ty tz qw qx qy qz)");
  for (const auto& w : words) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(w, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != w.size() || !std::isfinite(v))
      header.fail(line, "VIEWPOINT '" + w + "' is not a finite number");
  }
  for (int a = 0; a < 3; ++a) {
    const double v = std::stod(words[a]);
    if (std::abs(v) > 1e6)
      header.fail(line,
                  "VIEWPOINT '" + words[a] + "' is more than 1000 km from the cloud's origin");
    viewpoint[a] = static_cast<float>(v);
  }
  return viewpoint;
}

/// The binary data: exactly `points` records after the header; every x, y, z.
std::vector<Eigen::Vector3f> readPcdBinaryPoints(std::istream& in, const PcdHeader& header,
                                                 const PcdLayout& layout, long long points) {
  const int data_line = header.lineOf("DATA");
  const long long point_bytes = layout.point_bytes;
  const auto header_end = static_cast<long long>(in.tellg());
  const auto file_bytes = static_cast<long long>(std::filesystem::file_size(header.path));
  if (header_end < 0 || file_bytes - header_end != points * point_bytes)
    header.fail(data_line, "binary data of " +
                               std::to_string(file_bytes - std::max(0LL, header_end)) +
                               " bytes; POINTS x the fields' sizes is " +
                               std::to_string(points * point_bytes));
  std::vector<char> record(static_cast<std::size_t>(point_bytes));
  std::vector<Eigen::Vector3f> out;
  out.reserve(static_cast<std::size_t>(points));
  for (long long i = 0; i < points; ++i) {
    if (!in.read(record.data(), point_bytes)) header.fail(data_line, "binary data ends early");
    Eigen::Vector3f p;
    for (int a = 0; a < 3; ++a) {
      if (layout.bytes[a] == 4) {
        float v;
        std::memcpy(&v, record.data() + layout.offset[a], 4);
        p[a] = v;
      } else {
        double v;
        std::memcpy(&v, record.data() + layout.offset[a], 8);
        p[a] = std::abs(v) <= 3e38 ? static_cast<float>(v) : NAN;  // past a float: dropped
      }
    }
    out.push_back(p);
  }
  return out;
}

/// The ascii data: `points` lines (blank ones aside) of `columns` numbers each; every x, y, z.
std::vector<Eigen::Vector3f> readPcdAsciiPoints(std::istream& in, const PcdHeader& header,
                                                const PcdLayout& layout, long long points) {
  std::vector<Eigen::Vector3f> out;
  std::string text;
  int number = header.lines_read;
  long long read = 0;
  while (std::getline(in, text)) {
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.find_first_not_of(" \t") == std::string::npos) continue;
    if (++read > points)
      header.fail(number, "more data lines than POINTS (" + std::to_string(points) + ")");
    std::istringstream words(text);
    long long got = 0;
    Eigen::Vector3f p = Eigen::Vector3f::Zero();
    for (std::string w; words >> w; ++got) {
      // strtod, not stod: "nan", "inf" and numbers past a double's range are numbers here.
      char* end = nullptr;
      const double v = std::strtod(w.c_str(), &end);
      if (end != w.c_str() + w.size())
        header.fail(number, "'" + w.substr(0, 40) + "' is not a number");
      for (int a = 0; a < 3; ++a)  // past a float's range: not finite, dropped
        if (got == layout.column[a]) p[a] = std::abs(v) <= 3e38 ? static_cast<float>(v) : NAN;
    }
    if (got != layout.columns)
      header.fail(number, std::to_string(got) + " values; the header's fields need " +
                              std::to_string(layout.columns));
    out.push_back(p);
  }
  if (read != points)
    header.fail(number,
                std::to_string(read) + " data lines; POINTS says " + std::to_string(points));
  return out;
}

/// binary_compressed: x, y and z must be 4-byte floats, the only ones PCL's conversion maps.
void checkPcdCompressedAxes(const PcdHeader& header, const PcdLayout& layout) {
  for (int a = 0; a < 3; ++a)
    if (layout.bytes[a] != 4)
      header.fail(header.lineOf("SIZE"), std::string("field ") + "xyz"[a] +
                                             " of a binary_compressed PCD must be a 4-byte float");
  // PCL checks the compressed block's sizes itself; the uncompressed size is bounded above.
}

/// PCL's reader crashes, throws std::bad_alloc or silently reads garbage on malformed files:
/// the header (PCD v0.7) and the data's size and shape are checked first, each error naming the
/// file and line. Fields: FIELDS names, SIZE 1|2|4|8 each, TYPE I|U|F each (F: 4 or 8 bytes),
/// COUNT >= 1 each, WIDTH >= 0, HEIGHT >= 1, POINTS = WIDTH x HEIGHT, DATA ascii|binary|
/// binary_compressed, x, y and z among the fields. ascii: POINTS lines of numbers, each with as
/// many as the counts add up to; binary: exactly POINTS records after the header. x, y, z: TYPE F
/// (4 or 8 bytes), COUNT 1.
///
/// ascii and binary data are read here too, from the checked layout: PCL 1.13's PCDReader
/// segfaults on a valid binary file whose data holds the bytes of a header line ("\nFIELDS",
/// "\nTYPE": tests/fuzz/corpus/pcd/pcl_reads_data_as_header.pcd, found by scripts/fuzz pcd).
/// binary_compressed goes to PCL (its LZF decompression).
PcdContent readCheckedPcd(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const PcdHeader header = readPcdHeader(in, path);
  PcdLayout layout = checkPcdFields(header);
  locatePcdAxes(header, &layout);
  const long long points = checkPcdPointCount(header, layout.point_bytes);
  PcdContent content;
  content.viewpoint = readPcdViewpoint(header);
  if (header.words("DATA").size() != 1)
    header.fail(header.lineOf("DATA"), "DATA must be ascii, binary or binary_compressed");
  content.data = header.words("DATA")[0];
  if (content.data == "binary") {
    content.points = readPcdBinaryPoints(in, header, layout, points);
  } else if (content.data == "binary_compressed") {
    checkPcdCompressedAxes(header, layout);
  } else if (content.data == "ascii") {
    content.points = readPcdAsciiPoints(in, header, layout, points);
  } else {
    header.fail(header.lineOf("DATA"), "DATA '" + content.data.substr(0, 40) +
                                           "' must be ascii, binary or binary_compressed");
  }
  return content;
}

}  // namespace

PointCloud loadPcd(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error(path.string() + ": PCD file does not exist");
  PcdContent content = readCheckedPcd(path);
  PointCloud cloud;
  cloud.viewpoints_V.push_back(content.viewpoint);
  auto keep = [&](const Eigen::Vector3f& p) {
    if (!p.allFinite()) return;
    cloud.points_V.push_back(p);
    cloud.sensor.push_back(0);
  };
  if (content.data != "binary_compressed") {
    for (const auto& p : content.points) keep(p);
    return cloud;
  }
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  pcl::PCDReader reader;
  if (reader.read(path.string(), blob, origin, orientation, version) != 0)
    throw std::runtime_error(path.string() + ": not a readable PCD file");
  // No points: PCL's conversion would take the address of an empty vector's first element
  // (undefined behaviour, found by scripts/sanitize).
  if (static_cast<std::uint64_t>(blob.width) * blob.height == 0) return cloud;
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::fromPCLPointCloud2(blob, xyz);
  for (const auto& p : xyz) keep(Eigen::Vector3f(p.x, p.y, p.z));
  return cloud;
}

}  // namespace scooter::perception
