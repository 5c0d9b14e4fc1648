#include "local_frame.hpp"

#include <pcl/features/normal_3d.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Eigenvalues>

#include <algorithm>

namespace scooter::grasping {

Cloud::Ptr toPcl(const std::vector<Eigen::Vector3f>& points) {
  Cloud::Ptr out(new Cloud);
  out->reserve(points.size());
  for (const auto& p : points) out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return out;
}

std::vector<Eigen::Vector3f> normals(const perception::PointCloud& segment, Cloud::Ptr cloud,
                                     Cloud::Ptr surface, const DetectorParams& params) {
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>(false));
  estimation.setInputCloud(cloud);
  estimation.setSearchSurface(surface);  // all the segment's points, not only the thinned ones
  estimation.setSearchMethod(tree);
  estimation.setRadiusSearch(params.normal_radius_m);
  pcl::PointCloud<pcl::Normal> out;
  estimation.compute(out);
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const auto& p : segment.points_V) centroid += p;
  centroid /= static_cast<float>(std::max<size_t>(1, segment.size()));
  std::vector<Eigen::Vector3f> n(segment.size(), Eigen::Vector3f::Zero());
  for (size_t i = 0; i < segment.size(); ++i) {
    Eigen::Vector3f v(out[i].normal_x, out[i].normal_y, out[i].normal_z);
    if (!v.allFinite() || v.norm() < 0.5f) continue;
    const Eigen::Vector3f& p = segment.points_V[i];
    Eigen::Vector3f toward;
    if (params.normals == DetectorParams::Normals::kOutwardFromCentroid) {
      toward = p - centroid;
    } else {
      const size_t s = segment.sensor.empty() ? 0 : segment.sensor[i];
      const Eigen::Vector3f view =
          s < segment.viewpoints_V.size() ? segment.viewpoints_V[s] : Eigen::Vector3f::Zero();
      toward = view - p;
    }
    n[i] = v.dot(toward) < 0 ? -v : v;
  }
  return n;
}

std::optional<LocalFrame> localFrame(const std::vector<Eigen::Vector3f>& n,
                                     const std::vector<int>& neighbours) {
  Eigen::Matrix3f M = Eigen::Matrix3f::Zero();
  Eigen::Vector3f mean_normal = Eigen::Vector3f::Zero();
  for (int j : neighbours) {
    M += n[j] * n[j].transpose();
    mean_normal += n[j];
  }
  if (mean_normal.norm() < 1e-3f) return std::nullopt;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(M);
  LocalFrame frame;
  frame.axis = eig.eigenvectors().col(0).normalized();
  frame.normal = eig.eigenvectors().col(2).normalized();
  if (frame.normal.dot(mean_normal) < 0) frame.normal = -frame.normal;
  frame.binormal = frame.axis.cross(frame.normal).normalized();
  return frame;
}

}  // namespace scooter::grasping
