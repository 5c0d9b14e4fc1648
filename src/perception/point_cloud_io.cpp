#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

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

/// PCL's reader crashes on some malformed files: check the header's shape first (PCD v0.7: the
/// keys FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, POINTS, DATA, with x, y and z among the fields).
void checkHeader(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::set<std::string> keys;
  bool xyz[3] = {false, false, false};
  for (int n = 0; n < 40 && std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    keys.insert(key);
    if (key == "FIELDS")
      for (std::string f; words >> f;)
        for (int a = 0; a < 3; ++a) xyz[a] |= f == std::string(1, "xyz"[a]);
    if (key == "DATA") break;
  }
  for (const char* k : {"FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "POINTS", "DATA"})
    if (!keys.count(k))
      throw std::runtime_error(path.string() + ": not a PCD file (its header has no " + k +
                               " line)");
  if (!(xyz[0] && xyz[1] && xyz[2]))
    throw std::runtime_error(path.string() + ": PCD has no x, y, z fields");
}

}  // namespace

PointCloud loadPcd(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error(path.string() + ": PCD file does not exist");
  checkHeader(path);
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  pcl::PCDReader reader;
  if (reader.read(path.string(), blob, origin, orientation, version) != 0)
    throw std::runtime_error(path.string() + ": not a readable PCD file");
  bool has_xyz[3] = {false, false, false};
  for (const auto& f : blob.fields)
    for (int a = 0; a < 3; ++a)
      if (f.name == std::string(1, "xyz"[a])) has_xyz[a] = true;
  if (!(has_xyz[0] && has_xyz[1] && has_xyz[2]))
    throw std::runtime_error(path.string() + ": PCD has no x, y, z fields");
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::fromPCLPointCloud2(blob, xyz);
  PointCloud cloud;
  cloud.viewpoints_V.push_back(origin.head<3>());
  for (const auto& p : xyz) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    cloud.points_V.emplace_back(p.x, p.y, p.z);
    cloud.sensor.push_back(0);
  }
  return cloud;
}

}  // namespace scooter::perception
