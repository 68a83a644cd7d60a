# A synthetic case for the sensitivity tests (issue 27): case 1's two plates and base A,
# with the upward seam from z = seam_start_m to z = seam_end_m, inside the part of case 1's
# seam that the UR-like arm's posture S-E+W- welds whole from base A (s = 0.152-0.885 m,
# `weldcpp check case1 --robot ur_like`). Its criterion is then known in closed form:
# h = (seam_end_m - seam_start_m) / L_arm, L_arm = 0.735 m.
id: synthetic
title: Upward seam of parametric length (sensitivity tests)
parameters:
  seam_start_m: {nominal: 0.30, min: 0.25, max: 0.35, reason: "test: where the seam starts"}
  seam_end_m: {nominal: 0.70, min: 0.60, max: 0.80, reason: "test: where the seam ends"}
scene:
  floor:
    kind: box
    size_m: [3.0, 3.0, 0.02]
    pose: {xyz_m: [0.0, 0.0, -0.01]}
  P1:
    kind: box
    size_m: [1.0, 0.01, 1.2]
    pose: {xyz_m: [0.5, 0.005, 0.6]}
  P2:
    kind: box
    size_m: [0.01, 1.0, 1.2]
    pose: {xyz_m: [-0.005, -0.5, 0.6]}
bases:
  A: {xyz_m: [0.5, -0.3, 0.0], rpy_deg: [0, 0, 180], mounted_on: floor}
seams:
  "1":
    surfaces: [P2, P1]
    segments:
      - {kind: line, start_m: [0, 0, seam_start_m], end_m: [0, 0, seam_end_m], n1: [1, 0, 0], n2: [0, -1, 0]}
welding:
  tilt_deg: {default: 45, min: 40, max: 50}
  drag_deg: {default: 7, min: -10, max: 15}
  stick_out_m: {default: 0.015, min: 0.010, max: 0.020}
  speed_cm_min: {default: 90, min: 15, max: 90}
  corner_transition_m: {default: 0.20, min: 0.02, max: 0.20}
  contour_speed_factor: 1.15
  max_step_m: 0.002
  max_rotation_deg: 0.5

criterion:
  number: 1
  name: max_weldable_height
  description: >-
    h = (z(t_n) - z(t_0)) / L_arm over the longest contiguous feasible part of the seam,
    with the torch inclination kept; also report z at both ends.

picture: {elev_deg: 25, azim_deg: -50}
