// The validation layer at the API boundary (issue 16; weldcpp/io/validate.hpp says why).
#include "weldcpp/io/validate.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <sys/stat.h>

#include "weldcpp/evaluation/evaluation.hpp"

namespace weldcpp {
namespace {

// %g: "inf", "nan", "1e+300" (std::to_string would print 300 digits).
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw std::invalid_argument(name + ": " + what);
}

}  // namespace

void require_finite(double v, const std::string& name) {
  if (!std::isfinite(v)) fail(name, "expected a finite number, got " + number(v));
}

void require_range(double v, const std::string& name, double lo, double hi, const std::string& what, bool lo_open) {
  // Written so that NaN fails every comparison and is rejected.
  const bool above_lo = lo_open ? v > lo : v >= lo;
  if (!std::isfinite(v) || !above_lo || !(v <= hi))
    fail(name, "expected " + what + " in " + (lo_open ? "(" : "[") + number(lo) + ", " + number(hi) + "], got " +
                   number(v));
}

void require_length(double v, const std::string& name) {
  require_range(v, name, 0.0, kMaxLength, "a length in metres", /*lo_open=*/true);
}

void require_finite(const double* v, long n, const std::string& name) {
  for (long i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) fail(name + "[" + std::to_string(i) + "]", "expected a finite number, got " + number(v[i]));
}

void require_regular_file(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(path, "cannot open " + what + " (missing or unreadable)");
  if (!S_ISREG(st.st_mode))
    fail(path, "the " + what + " is not a regular file (a device, FIFO, socket or folder)");
  if (!(double(st.st_size) <= kMaxFileBytes))
    fail(path, "the " + what + " is " + number(double(st.st_size)) + " bytes, above the limit of " +
                   number(kMaxFileBytes));
}

namespace {

// "name" or "name[index]": built only for an error (a batch of poses allocates nothing).
std::string indexed(const std::string& name, long index) {
  return index < 0 ? name : name + "[" + std::to_string(index) + "]";
}

// Why `pose` is not a rigid motion (finite, a rotation), or "" (short: no allocation when
// it is one).
std::string rigid_problem(const Pose& pose) {
  const Eigen::Matrix3d R = pose.linear();
  if (!pose.matrix().allFinite()) return "expected finite values, got NaN or inf";
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = R.determinant();
  if (!(orth <= kRotationTolerance) || !(std::abs(det - 1.0) <= kRotationTolerance))
    return "expected a rotation matrix (orthonormal, det +1, within " + number(kRotationTolerance) +
           ") in the top-left 3x3, got max |R^T R - I| = " + number(orth) + ", det = " + number(det);
  return {};
}

// rigid_problem, and the translation within kMaxLength.
std::string pose_problem(const Pose& pose) {
  std::string problem = rigid_problem(pose);
  if (!problem.empty()) return problem;
  const double reach = pose.translation().cwiseAbs().maxCoeff();
  if (!(reach <= kMaxLength))
    return "expected a translation within " + number(kMaxLength) + " m, got " + number(reach);
  return {};
}

}  // namespace

Pose checked_pose(const double* m, const std::string& name, long index) {
  for (int i = 0; i < 16; ++i)
    if (!std::isfinite(m[i]))
      fail(indexed(name, index), "expected finite values, got " + number(m[i]) + " at [" + std::to_string(i / 4) +
                                     ", " + std::to_string(i % 4) + "]");
  if (m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0)
    fail(indexed(name, index), "expected the last row to be exactly (0, 0, 0, 1), got (" + number(m[12]) + ", " +
                                   number(m[13]) + ", " + number(m[14]) + ", " + number(m[15]) + ")");
  Pose p = Pose::Identity();
  p.linear() = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(m).topLeftCorner<3, 3>();
  p.translation() = Eigen::Vector3d(m[3], m[7], m[11]);
  require_pose(p, name, index);
  return p;
}

void require_pose(const Pose& pose, const std::string& name, long index) {
  const std::string problem = pose_problem(pose);
  if (!problem.empty()) fail(indexed(name, index), problem);
}

void require_rigid(const Pose& pose, const char* name) {
  const std::string problem = rigid_problem(pose);
  if (!problem.empty()) fail(name, problem);
}

void require_request(const CheckRequest& request) {
  // check() calls this per sample and must not allocate (cpp/tests/test_no_alloc.cpp): the
  // message's strings are built only when the margin is out of range.
  const double m = request.margin;
  if (std::isfinite(m) && m >= 0.0 && m <= kMaxLength) return;
  require_range(m, "margin", 0.0, kMaxLength, "a distance in metres");
}

void require_request(const EvaluationRequest& request) {
  require_request(request.collision);
  require_range(request.singularity_margin_deg, "singularity_margin_deg", 0.0, 90.0, "an angle in degrees");
  require_range(request.jump_tol_rad * 180.0 / M_PI, "jump_tol_deg", 0.0, 360.0, "an angle in degrees",
                /*lo_open=*/true);
  require_range(request.spin_step_deg, "spin_step_deg", kMinSpinStepDeg, 180.0, "an angle in degrees");
  if (request.threads > kMaxThreads)
    fail("threads", "expected a count in [0, " + std::to_string(kMaxThreads) + "] (0: one per core), got " +
                        std::to_string(request.threads));
}

void require_free_spin_size(size_t samples, double spin_step_deg) {
  // As evaluate_path_free_spin sizes its grid: ceil(360 / step) spins plus the front and
  // behind ones, up to 8 IK solutions each.
  const double states = double(samples) * (std::ceil(360.0 / spin_step_deg - 1e-9) + 2.0) * 8.0;
  if (!(states <= kMaxSpinStates))
    fail("poses", "the free spin over " + std::to_string(samples) + " samples every " + number(spin_step_deg) +
                      " degrees needs " + number(states) + " states, above the limit of " + number(kMaxSpinStates) +
                      "; sample the seam more coarsely (max_step_m) or raise spin_step_deg");
}

void require_path(const std::vector<Pose>& poses, const std::vector<double>& times) {
  if (poses.empty()) fail("poses", "expected at least one pose, got an empty path");
  if (times.size() != poses.size())
    fail("times", "expected " + std::to_string(poses.size()) + " values (one per pose), got " +
                      std::to_string(times.size()));
  const std::string name = "poses";
  for (size_t i = 0; i < poses.size(); ++i) require_pose(poses[i], name, long(i));
  require_finite(times.data(), long(times.size()), "times");
  for (size_t i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1]))
      fail("times", "expected strictly increasing values, got times[" + std::to_string(i) + "] = " +
                        number(times[i]) + " <= times[" + std::to_string(i - 1) + "] = " + number(times[i - 1]));
    if (!(times[i] - times[i - 1] >= kMinTimeStep))
      fail("times", "expected steps of at least " + number(kMinTimeStep) + " s, got times[" + std::to_string(i) +
                        "] - times[" + std::to_string(i - 1) + "] = " + number(times[i] - times[i - 1]));
  }
}

}  // namespace weldcpp
