#pragma once
// The validation layer at the C++ API boundary (issue 16). Every binding and every C++
// entry point (evaluate_path, evaluate_path_free_spin, check, the scene's add_*) checks
// its input here, before any work or worker thread starts, so that bad input ends in one
// std::invalid_argument (Python: ValueError) that names the argument and what was
// expected ("margin: expected a finite distance >= 0 in metres, got inf"), never in a
// crash, a hang or a rule silently switched off (a NaN margin compares false).
#include <string>
#include <vector>

#include "weldcpp/types.hpp"

namespace weldcpp {

struct CheckRequest;
struct EvaluationRequest;

// A rotation part R is accepted when max |R^T R - I| <= kRotationTolerance and
// |det R - 1| <= kRotationTolerance (issue 16: within 1e-9); the last row of a 4x4 pose
// must be exactly (0, 0, 0, 1). Poses built in double precision from unit quaternions or
// axis-angle pass by nine orders of magnitude.
constexpr double kRotationTolerance = 1e-9;

// Assumption (issue 16): no length or coordinate of a welding cell exceeds 1e6 m. Values
// far beyond it overflow inside FCL's and Eigen's arithmetic (a box of 1e300 m squares to
// inf; FCL then prints and returns garbage), so they are rejected at the boundary.
constexpr double kMaxLength = 1e6;

// Assumption (issue 16): the free spin's candidate spins are at least 0.1 degree apart
// (spec/welding.md uses 10). A finer grid only multiplies the DP's states.
constexpr double kMinSpinStepDeg = 0.1;
// The free spin's DP keeps about 100 bytes per (sample, spin, solution) state: at most
// 4e7 states (~4 GB) per call; a longer path or a finer step is refused before allocating.
constexpr double kMaxSpinStates = 4e7;

// Assumption (issue 16): a mesh or URDF file is at most 1 GiB (the bundled meshes are
// below 1 MB); larger, or not a regular file (a FIFO blocks forever, /dev/zero never
// ends), it is refused before it is opened.
constexpr double kMaxFileBytes = 1024.0 * 1024 * 1024;

// Assumption (issue 16): joint speeds and accelerations given to inverse_dynamics are at
// most 1e6 rad/s (rad/s^2): the RNE's products of 1e300 overflow to NaN torques.
constexpr double kMaxJointRate = 1e6;

// The largest thread count a request may ask for (0: one per core).
constexpr unsigned kMaxThreads = 1024;

// Assumption (issue 16): a path's samples are at least 1 ns apart (spec/welding.md: 2 mm at
// 90 cm/min is 0.13 s; a controller's cycle is 0.1 ms or more). Closer, the joint speeds
// and accelerations (differences over the time step) overflow: times 5e-324 apart gave
// "qd: expected finite joint angles", which names neither `times` nor the step.
constexpr double kMinTimeStep = 1e-9;

// "name: expected a finite number, got nan" unless v is finite.
void require_finite(double v, const std::string& name);
// v finite and lo <= v <= hi (lo < v when lo_open); `what` says what the value is
// ("a distance in metres"). The error names the argument, the range and the value.
void require_range(double v, const std::string& name, double lo, double hi, const std::string& what,
                   bool lo_open = false);
// A length in (0, kMaxLength] metres.
void require_length(double v, const std::string& name);
// Every value finite; the error names the first bad index ("q[3]").
void require_finite(const double* v, long n, const std::string& name);

// `path` names a regular file (after symlinks) of at most kMaxFileBytes; `what` says
// which file it is ("mesh file"). The error starts with the path.
void require_regular_file(const std::string& path, const std::string& what);

// A row-major 4x4 pose: finite, last row exactly (0, 0, 0, 1), rotation part orthonormal
// with det +1 within kRotationTolerance, translation within kMaxLength. Returns it as a Pose.
// With index >= 0 the error names "name[index]" (one pose of a batch).
Pose checked_pose(const double* row_major_4x4, const std::string& name, long index = -1);
// The same checks on a Pose a C++ caller built (its last row is exact by construction).
void require_pose(const Pose& pose, const std::string& name, long index = -1);
// Finite, and the rotation part orthonormal with det +1 within kRotationTolerance; any
// finite translation (IkSolver::solve: a far pose is unreachable, not an error). Allocates
// nothing when the pose passes (a per-sample call).
void require_rigid(const Pose& pose, const char* name);

// A collision request: margin finite in [0, kMaxLength] metres.
void require_request(const CheckRequest& request);
// An evaluation request: its collision request, singularity margin in [0, 90] degrees,
// jump tolerance in (0, 2 pi] rad, spin step in [kMinSpinStepDeg, 180] degrees, threads
// <= kMaxThreads.
void require_request(const EvaluationRequest& request);
// The free spin's DP for `samples` samples at `spin_step_deg` fits in kMaxSpinStates.
void require_free_spin_size(size_t samples, double spin_step_deg);
// A path: at least one pose, each a checked pose, one finite time per pose, each at least
// kMinTimeStep after the one before.
void require_path(const std::vector<Pose>& poses, const std::vector<double>& times);

}  // namespace weldcpp
