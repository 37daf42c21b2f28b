#include "core/geometry.hpp"

#include <Eigen/Eigenvalues>

namespace geograsp {

Moments moments(const std::vector<Vec3>& points, const std::vector<std::uint32_t>* indices) {
  Moments m;
  const std::size_t n = indices ? indices->size() : points.size();
  if (n == 0) return m;
  // Two passes: the mean first, then the centred second moments (stable for
  // clouds far from the origin).
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) sum += points[indices ? (*indices)[i] : i].cast<double>();
  m.mean = sum / double(n);
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = points[indices ? (*indices)[i] : i].cast<double>() - m.mean;
    c.noalias() += d * d.transpose();
  }
  m.covariance = c / double(n);
  m.count = n;
  return m;
}

Eigen3 eigen_decompose(const Eigen::Matrix3d& covariance) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  return {solver.eigenvalues(), solver.eigenvectors()};
}

}  // namespace geograsp
