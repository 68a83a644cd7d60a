# Application case 3 — fillet weld around the end of a rib (spec/cases.md, case 3).
# World frame: z up; metres; angles in the unit their key names. Base placements are
# (x, y, z, roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll) (spec/robots.md).
id: case3
title: Fillet weld around the end of a rib

scene:
  # Floor z = 0 (spec). Reconstruction: 3 m x 3 m, 0.02 m thick, covering the rib, the
  # pedestal and every base.
  floor:
    kind: box
    size_m: [3.0, 3.0, 0.02]
    pose: {xyz_m: [0.0, -0.5, -0.01]}
  # Wall in the plane y = 0: y in [0, 0.02], x in [-0.6, 0.8], z in [0, 0.8] (spec); base D's
  # mounting surface.
  wall:
    kind: box
    size_m: [1.4, 0.02, 0.8]
    pose: {xyz_m: [0.1, 0.01, 0.4]}
  # Rib standing on the floor against the wall: x in [-0.005, 0.005], y in [-0.5, 0],
  # z in [0, 0.25] (spec). Its free end face is y = -0.5.
  rib:
    kind: box
    size_m: [0.01, 0.5, 0.25]
    pose: {xyz_m: [0.0, -0.25, 0.125]}
  # Pedestal 0.25 x 0.25 x 0.30 under base A (spec), standing on the floor, top at z = 0.3.
  # A fixture, not welded: the nozzle may not touch it.
  pedestal:
    kind: box
    workpiece: false
    size_m: [0.25, 0.25, 0.30]
    pose: {xyz_m: [0.0, -1.0, 0.15]}

bases:
  # spec/cases.md (the paper's table of base positions).
  A: {xyz_m: [0.0, -1.0, 0.3], rpy_deg: [0, 0, 90], mounted_on: pedestal}   # facing the rib's end
  B: {xyz_m: [0.3, -0.3, 0.0], rpy_deg: [0, 0, 180], mounted_on: floor}
  C: {xyz_m: [0.3, -0.8, 0.0], rpy_deg: [0, 0, 180], mounted_on: floor}
  D: {xyz_m: [0.3, 0.0, 0.5], rpy_deg: [0, 90, -90], mounted_on: wall}     # base z along -y

# One trajectory in three parts around the rib's free end, at the rib's foot. Surfaces:
# the floor (n1 = +z) and the rib face the bead runs on (n2) (spec). The bead covers the
# last 0.25 m of each side (spec: from base A a bead reaching the wall is out of reach).
# The anchors (&) let seam "1" reuse the segments of 1.1 and 1.2 exactly.
seams:
  # 1.1: along the +x face (x = +0.005) from y = -0.25 to the end y = -0.5 (travel -y).
  "1.1":
    surfaces: [floor, rib]
    segments:
      - &side_1_1 {kind: line, start_m: [0.005, -0.25, 0], end_m: [0.005, -0.5, 0], n1: [0, 0, 1], n2: [1, 0, 0]}
  # 1.2: back along the -x face (x = -0.005) from y = -0.5 to y = -0.25 (travel +y).
  "1.2":
    surfaces: [floor, rib]
    segments:
      - &side_1_2 {kind: line, start_m: [-0.005, -0.5, 0], end_m: [-0.005, -0.25, 0], n1: [0, 0, 1], n2: [-1, 0, 0]}
  # The whole trajectory: 1.1, the contour across the 0.01 m end face (normal -y; two
  # 90 deg corners 0.01 m apart, welded 15 % faster), then 1.2. The torch turns through
  # 180 deg within one 0.20 m transition around the contour (spec/welding.md, corners).
  "1":
    surfaces: [floor, rib]
    segments:
      - *side_1_1
      - {kind: line, start_m: [0.005, -0.5, 0], end_m: [-0.005, -0.5, 0], n1: [0, 0, 1], n2: [0, -1, 0], contour: true}
      - *side_1_2

# spec/welding.md defaults; ranges from the paper's "Welding Process" section.
welding:
  tilt_deg: {default: 45, min: 40, max: 50}
  drag_deg: {default: 7, min: -10, max: 15}        # positive = push
  # Reconstruction: 10..20 mm, the usual stick-out for a 1.2 mm wire (the paper gives 15).
  stick_out_m: {default: 0.015, min: 0.010, max: 0.020}
  speed_cm_min: {default: 90, min: 15, max: 90}    # 90 cm/min = 15 mm/s, the most critical
  corner_transition_m: {default: 0.20, min: 0.01, max: 0.20}
  contour_speed_factor: 1.15
  max_step_m: 0.002
  max_rotation_deg: 0.5

criterion:
  number: 3
  name: max_cartesian_speed
  description: >-
    v_max = v * 0.8 / max_i(qd_i / qd_i_max) over seam 1 (a 20 % margin on the joint
    speed limits), the contour being welded at +15 % speed.

picture: {elev_deg: 30, azim_deg: -60}
