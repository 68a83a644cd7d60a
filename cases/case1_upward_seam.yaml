# Application case 1 — upward seam, base on the ground (spec/cases.md, case 1).
# World frame: z up; metres; angles in the unit their key names. Base placements are
# (x, y, z, roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll) (spec/robots.md).
id: case1
title: Upward seam, base on the ground

# The dimensions this case had to guess (the paper's figures are lost), each with the range
# a reader of the paper could defend; the scene and the seam below use them by name.
parameters:
  # Reconstruction: the plates' height, which is the seam's length (z from 0 to it). The
  # paper only says "upward trajectory from the ground"; the criterion is the height
  # welded, so a plate lower than the arm's reach would cap it.
  plate_height_m:
    {nominal: 1.2, min: 1.0, max: 1.6,
     reason: "the plates' height (the seam's length) is not in the paper; 1.0-1.6 m are common plate sizes"}

scene:
  # The robot's mounting surface: top face z = 0, 3 m x 3 m (spec). Reconstruction: 0.02 m
  # thick, centred on the world origin (it then holds the plates and base A).
  floor:
    kind: box
    size_m: [3.0, 3.0, 0.02]
    pose: {xyz_m: [0.0, 0.0, -0.01]}
  # Plate P1 in the plane y = 0: y in [0, 0.01], x in [0, 1.0], z in [0, 1.2] (spec; the
  # height is plate_height_m).
  P1:
    kind: box
    size_m: [1.0, 0.01, plate_height_m]
    pose: {xyz_m: [0.5, 0.005, "plate_height_m / 2"]}
  # Plate P2 in the plane x = 0: x in [-0.01, 0], y in [-1.0, 0], z in [0, 1.2] (spec; the
  # height is plate_height_m).
  # P1 and P2 form an inside corner; the robot stands in its open quadrant x > 0, y < 0.
  P2:
    kind: box
    size_m: [0.01, 1.0, plate_height_m]
    pose: {xyz_m: [-0.005, -0.5, "plate_height_m / 2"]}

bases:
  # (0.5, -0.3, 0, 0, 0, pi) on the floor (spec; the paper's table of base positions).
  A: {xyz_m: [0.5, -0.3, 0.0], rpy_deg: [0, 0, 180], mounted_on: floor}

seams:
  # The corner line x = 0, y = 0 from z = 0 to z = 1.2 (plate_height_m), welded vertically
  # up (travel +z).
  # Surface 1 = P2 (normal +x), surface 2 = P1 (normal -y) (spec).
  "1":
    surfaces: [P2, P1]
    segments:
      - {kind: line, start_m: [0, 0, 0], end_m: [0, 0, plate_height_m], n1: [1, 0, 0], n2: [0, -1, 0]}

# spec/welding.md defaults; ranges from the paper's "Welding Process" section.
welding:
  tilt_deg: {default: 45, min: 40, max: 50}
  drag_deg: {default: 7, min: -10, max: 15}        # positive = push
  # Reconstruction: 10..20 mm, the usual stick-out for a 1.2 mm wire (the paper gives 15).
  stick_out_m: {default: 0.015, min: 0.010, max: 0.020}
  speed_cm_min: {default: 90, min: 15, max: 90}    # 90 cm/min = 15 mm/s, the most critical
  corner_transition_m: {default: 0.20, min: 0.02, max: 0.20}   # spec/welding.md: 0.02..0.20 m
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
