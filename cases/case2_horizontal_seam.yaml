# Application case 2 — horizontal seam, base on a wall (spec/cases.md, case 2).
# World frame: z up; metres; angles in the unit their key names. Base placements are
# (x, y, z, roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll) (spec/robots.md).
id: case2
title: Horizontal seam, base on a wall

# The dimensions this case had to guess (the paper's figures are lost), each with the range
# a reader of the paper could defend; the scene and the seam below use them by name. Base A
# (0, 0, 0.8) is the paper's; where the seam lies relative to it is ours.
parameters:
  # Reconstruction: the seam 0.40 m below base A (z = 0.8 - drop_m), on the top of plate H.
  drop_m:
    {nominal: 0.40, min: 0.25, max: 0.60,
     reason: "the seam's drop below the wall-mounted base is not in the paper; 0.25-0.60 m keeps it within the arms' reach below the base"}
  # Reconstruction: plate H's depth from the wall (x in [0, plate_depth_m]).
  # Not a parameter (yet): the seam's stand-off from the wall. The seam is the corner of H
  # and the wall W that base A is bolted on, so a seam in front of that wall needs a second
  # vertical plate, a scene object this case does not have today (it would change the
  # nominal scene, and which object a collision names).
  plate_depth_m:
    {nominal: 0.40, min: 0.20, max: 0.60,
     reason: "the horizontal plate's depth from the wall is not in the paper; 0.2-0.6 m, the arm's links pass over its edge"}

scene:
  # Wall W, the robot's mounting surface: x in [-0.02, 0], y in [-2, 2], z in [0, 2] (spec).
  W:
    kind: box
    size_m: [0.02, 4.0, 2.0]
    pose: {xyz_m: [-0.01, 0.0, 1.0]}
  # Floor z = 0 (spec). Reconstruction: 3 m deep in front of the wall, as long as the wall,
  # 0.02 m thick.
  floor:
    kind: box
    size_m: [3.0, 4.0, 0.02]
    pose: {xyz_m: [1.5, 0.0, -0.01]}
  # Horizontal plate H, top face z = 0.40: x in [0, 0.40], y in [-1.5, 1.5], z in [0.39, 0.40]
  # (spec; the top at 0.8 - drop_m, the depth plate_depth_m). Its supports are not modelled
  # (the spec has none).
  H:
    kind: box
    size_m: [plate_depth_m, 3.0, 0.01]
    pose: {xyz_m: ["plate_depth_m / 2", 0.0, "0.8 - drop_m - 0.005"]}

bases:
  # (0, 0, 0.8, 0, pi/2, 0): on the wall, 0.4 m above the seam, base z along +x (spec).
  A: {xyz_m: [0.0, 0.0, 0.8], rpy_deg: [0, 90, 0], mounted_on: W}

seams:
  # The corner between W and the top of H: x = 0, z = 0.40 (0.8 - drop_m), y from -1.5 to
  # +1.5, travel +y.
  # Surface 1 = H (normal +z), surface 2 = W (normal +x) (spec).
  "1":
    surfaces: [H, W]
    segments:
      - {kind: line, start_m: [0, -1.5, "0.8 - drop_m"], end_m: [0, 1.5, "0.8 - drop_m"], n1: [0, 0, 1], n2: [1, 0, 0]}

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
  number: 2
  name: max_weldable_length
  description: >-
    d = (y(t_n) - y(t_0)) / (2 L_arm) over the longest contiguous feasible part of the
    seam (the length between singularity limits).

picture: {elev_deg: 20, azim_deg: -20}
