// Shared numeric types and the library's error type.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace tsk {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Quat = Eigen::Quaterniond;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;

// Every failure the library reports. `what()` is a complete sentence for the user: it names the
// file (and JSON pointer, vertex or triangle where there is one), what is wrong, and what to do.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// A file could not be read or written at all (missing, not a regular file, no permission, disk
// full, an output that would replace an input): the command could not run. The CLI exits 2 for
// these and 1 for every other Error (the input was read and is wrong).
class FileError : public Error {
 public:
  explicit FileError(const std::string& message) : Error(message) {}
};

}  // namespace tsk
