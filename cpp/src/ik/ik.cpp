// IkSolver: family detection from the DH parameters, and the shared parts of the solve.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ik/ik_common.hpp"
#include "ik/ik_general.hpp"
#include "weldcpp/ik/ik.hpp"
#include "weldcpp/io/validate.hpp"

namespace weldcpp {
namespace {

constexpr double kTol = 1e-9;

bool zero(double v) { return std::abs(v) < kTol; }
bool right_angle(double alpha) { return zero(std::abs(std::sin(alpha)) - 1.0); }
bool parallel(double alpha) { return zero(std::sin(alpha)) && std::cos(alpha) > 0; }


}  // namespace

std::string IkSolver::method() const {
  switch (family_) {
    case IkFamily::SphericalWrist:
      return "closed_form_spherical_wrist";
    case IkFamily::ParallelAxes:
      return "closed_form_parallel_axes";
    default:
      return general_->method_name();
  }
}

std::string IkSolver::method_reason() const { return closed_form_reason_; }

std::string IkSolver::posture_name(PostureLabel label) const {
  if (family_ != IkFamily::General) return weldcpp::posture_name(label);
  return "P" + std::to_string(int(label));
}

std::string posture_name(PostureLabel label) {
  std::string s = "S+E+W+";
  if (label & 1) s[1] = '-';
  if (label & 2) s[3] = '-';
  if (label & 4) s[5] = '-';
  return s;
}

IkSolver::IkSolver(const Robot& robot) : dh_(extract_dh(robot)) {
  const auto& r = dh_.rows;
  // Both families: a perpendicular shoulder, a 2-axis wrist of right angles, a_4 = a_5 = 0.
  std::ostringstream why;
  auto need = [&](bool ok, const char* what) {
    if (!ok) why << (why.tellp() > 0 ? ", " : "") << what;
    return ok;
  };
  const bool common = need(right_angle(r[0].alpha), "alpha_1 = +-pi/2") &
                      need(right_angle(r[3].alpha), "alpha_4 = +-pi/2") &
                      need(right_angle(r[4].alpha), "alpha_5 = +-pi/2") & need(zero(r[3].a), "a_4 = 0") &
                      need(zero(r[4].a), "a_5 = 0") & need(r[1].a > kTol, "a_2 > 0");
  std::ostringstream spherical_why, parallel_why;
  const bool spherical = parallel(r[1].alpha) && right_angle(r[2].alpha) && zero(r[4].d) &&
                         std::hypot(r[2].a, r[3].d) > kTol;
  if (!parallel(r[1].alpha)) spherical_why << "alpha_2 = 0; ";
  if (!right_angle(r[2].alpha)) spherical_why << "alpha_3 = +-pi/2; ";
  if (!zero(r[4].d)) spherical_why << "d_5 = 0; ";
  const bool parallel_axes = parallel(r[1].alpha) && parallel(r[2].alpha) && r[2].a > kTol;
  if (!parallel(r[1].alpha)) parallel_why << "alpha_2 = 0; ";
  if (!parallel(r[2].alpha)) parallel_why << "alpha_3 = 0; ";
  if (!(r[2].a > kTol)) parallel_why << "a_3 > 0; ";
  length_ = robot.l_arm() > 0 ? robot.l_arm() : 1.0;
  general_ = std::make_shared<const ik_general::GeneralIk>(dh_, length_);
  if (common && spherical) {
    family_ = IkFamily::SphericalWrist;
    closed_form_reason_ = "axes 4, 5 and 6 meet at one point (a spherical wrist): Pieper's closed form";
  } else if (common && parallel_axes) {
    family_ = IkFamily::ParallelAxes;
    closed_form_reason_ = "axes 2, 3 and 4 are parallel: the closed form of three parallel axes";
  } else {
    // spec/robots.md "Every 6R arm": no closed form, the general solver. Why neither closed
    // form applies is part of the reason given.
    family_ = IkFamily::General;
    std::ostringstream msg;
    msg << "no closed form (";
    if (!common) msg << "both closed forms need " << why.str() << "; ";
    std::string sw = spherical_why.str(), pa = parallel_why.str();
    msg << "a spherical wrist needs " << (sw.empty() ? std::string("the shared conditions") : sw.substr(0, sw.size() - 2))
        << "; three parallel axes need "
        << (pa.empty() ? std::string("the shared conditions") : pa.substr(0, pa.size() - 2)) << "); " << general_->why();
    closed_form_reason_ = msg.str();
  }
  frame0_from_base_ = dh_.base_to_frame0.inverse();
  tool_to_frame6_ = dh_.frame6_to_tool.inverse();
  m6_inverse_ = dh_transform(r[5], 0.0).inverse();
  m1_inverse_ = dh_transform(r[0], 0.0).inverse();
  m5_inverse_ = dh_transform(r[4], 0.0).inverse();
  rx_minus_alpha6_ = Eigen::AngleAxisd(-r[5].alpha, Eigen::Vector3d::UnitX()).toRotationMatrix();
  undo_row4_ = Eigen::AngleAxisd(-r[3].alpha, Eigen::Vector3d::UnitX()) * Eigen::Translation3d(0, 0, -r[3].d);
  for (int i = 0; i < kDof; ++i) cos_alpha_[size_t(i)] = std::cos(r[i].alpha), sin_alpha_[size_t(i)] = std::sin(r[i].alpha);
  elbow_phi_ = std::atan2(-std::sin(r[2].alpha) * r[3].d, r[2].a);
  // Joint j + 1 turns about z of DH frame j through its origin; the wrist point is the
  // origin of frame 5, rows j + 1 to 5 on from there (wrist_point_levers in ik.hpp).
  for (int j = 1; j < 5; ++j)
    for (int row = j; row < 5; ++row) wrist_point_levers_[size_t(j)] += std::hypot(r[row].a, r[row].d);
}

void IkSolver::solve(const Pose& tool_in_base, IkSolutions& out) const {
  out.count = 0;
  require_rigid(tool_in_base, "tool_in_base");  // the C++ entry point (issue 16); no allocation if rigid
  const Pose T06 = frame0_from_base_ * tool_in_base * tool_to_frame6_;
  if (family_ == IkFamily::SphericalWrist)
    solve_spherical_wrist(T06, out);
  else if (family_ == IkFamily::ParallelAxes)
    solve_parallel_axes(T06, out);
  else
    solve_general_t06(frame0_from_base_ * tool_in_base, out);
}

void IkSolver::solve_general(const Pose& tool_in_base, IkSolutions& out) const {
  out.count = 0;
  require_rigid(tool_in_base, "tool_in_base");
  solve_general_t06(frame0_from_base_ * tool_in_base, out);
}

void IkSolver::solve_general_t06(const Pose& tool_in_frame0, IkSolutions& out) const {
  ik_general::GeneralSolutions g;
  general_->solve(tool_in_frame0, g);
  // spec/robots.md: a general arm's postures are named by their index in a canonical order,
  // the joint vectors (q, wrapped to (-pi, pi]) sorted lexicographically.
  out.count = 0;
  for (int k = 0; k < g.count; ++k) {
    IkSolution& s = out.solutions[size_t(k)];
    for (int i = 0; i < kDof; ++i) s.q[i] = ik_detail::wrap_angle(g.t[size_t(k)][size_t(i)] - dh_.rows[size_t(i)].offset);
    s.singular = g.singular[size_t(k)];
    ++out.count;
  }
  auto less = [](const IkSolution& a, const IkSolution& b) {
    for (int i = 0; i < kDof; ++i)
      if (a.q[i] != b.q[i]) return a.q[i] < b.q[i];
    return false;
  };
  std::sort(out.solutions.begin(), out.solutions.begin() + out.count, less);
  for (int k = 0; k < out.count; ++k) out.solutions[size_t(k)].label = PostureLabel(k);
}

void IkSolver::add(IkSolutions& out, const double (&theta)[6], PostureLabel label, bool singular) const {
  IkSolution& s = out.solutions[out.count];
  for (int i = 0; i < kDof; ++i) s.q[i] = ik_detail::wrap_angle(theta[i] - dh_.rows[i].offset);
  if (!s.q.allFinite()) return;
  // Branches can only coincide at a degenerate pose, where the branch quantity (shoulder
  // offset, elbow sine, wrist sine) was snapped to zero; there they are returned once.
  if (singular) {
    for (int k = 0; k < out.count; ++k) {
      Vector6d d = out.solutions[k].q - s.q;
      for (int i = 0; i < kDof; ++i) d[i] = ik_detail::wrap_angle(d[i]);
      if (d.cwiseAbs().maxCoeff() < 1e-9) {
        out.solutions[k].singular = true;
        return;
      }
    }
  }
  s.label = label;
  s.singular = singular;
  ++out.count;
}

}  // namespace weldcpp
