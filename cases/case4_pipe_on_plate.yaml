# Application case 4 — pipe on plate (spec/cases.md, case 4).
# World frame: z up; metres; angles in the unit their key names. Base placements are
# (x, y, z, roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll) (spec/robots.md).
id: case4
title: Pipe on plate

# The dimensions this case had to guess (the paper's figures are lost), each with the range
# a reader of the paper could defend; the scene and the seams below use them by name. The
# tube's diameter (0.3 m) and the bases are the paper's.
parameters:
  # Reconstruction: the tube's axis 0.6 m above the floor (the floor at z = -0.6, the
  # plate standing on it from there).
  tube_height_m:
    {nominal: 0.6, min: 0.4, max: 1.0,
     reason: "the tube's height above the floor is not in the paper; 0.4-1.0 m, a tube on a bench to one on a fixture"}
  # Reconstruction: the quarters split exactly at the bottom, the sides and the top. A
  # welder starts the lower quarters a little past the bottom (bottom_start_deg: 1.1 starts
  # that far on the right of the bottom, 1.3 on the left, so the two beads overlap) and
  # splits the sides where the torch is comfortable (side_split_deg: 1.1 and 1.3 end that
  # far above the horizontal, 1.2 and 1.4 start there). 1.3 and 1.4 stay the mirrors of
  # 1.1 and 1.2 through x = 0 (the paper's symmetry).
  bottom_start_deg:
    {nominal: 0, min: -10, max: 10,
     reason: "where the uphill passes start is not in the paper; +-10 deg (26 mm) of overlap or gap at the bottom"}
  side_split_deg:
    {nominal: 0, min: -15, max: 15,
     reason: "where a quarter ends is not in the paper; +-15 deg about the horizontal, a welder's quarter is approximate"}

scene:
  # Vertical plate in the plane y = 0: y in [0, 0.02], x in [-0.6, 0.6], z in [-0.6, 0.8]
  # (spec; the bottom on the floor at -tube_height_m); base B's mounting surface.
  plate:
    kind: box
    size_m: [1.2, 0.02, "0.8 + tube_height_m"]
    pose: {xyz_m: [0.0, 0.01, "(0.8 - tube_height_m) / 2"]}
  # Tube of outer diameter 0.30 m, wall 0.008 m, along the y axis through (0, y, 0), from
  # y = -0.8 to y = 0 (spec); base A's mounting surface. The mesh (cases/make_meshes.py)
  # has its axis along its local z, centred: roll 90 deg turns it onto y.
  tube:
    kind: mesh
    path: meshes/case4_tube.stl
    scale: 1.0
    pose: {xyz_m: [0.0, -0.4, 0.0], rpy_deg: [90, 0, 0]}
  # Floor at z = -0.6 (spec; -tube_height_m). Reconstruction: 3 m x 3 m, 0.02 m thick, in
  # front of the plate.
  floor:
    kind: box
    size_m: [3.0, 3.0, 0.02]
    pose: {xyz_m: [0.0, -1.5, "-tube_height_m - 0.01"]}

bases:
  # spec/cases.md (the paper's table of base positions).
  A: {xyz_m: [0.0, -0.5, 0.15], rpy_deg: [0, 0, 90], mounted_on: tube}    # on top of the tube, facing the plate
  B: {xyz_m: [0.0, 0.0, 0.5], rpy_deg: [0, 90, -90], mounted_on: plate}   # on the plate above the tube

# The circle of radius 0.15 where the tube meets the plate (y = 0), in four quarters welded
# uphill in the order 1.1, 1.2, 1.3, 1.4. Seen from A looking at the plate (+y), left is -x.
# Surface 1 = the tube (radial normal, given at the start and turning with the arc),
# surface 2 = the plate (normal -y) (spec). Sweeps are right-handed about the axis +y:
# +90 deg takes the bottom (0, 0, -0.15) to the left (-0.15, 0, 0) and that to the top.
# With the parameters (b = bottom_start_deg, s = side_split_deg): 1.1 starts at angle -b
# from the bottom, at (0.15 sin b, 0, -0.15 cos b) with n1 radial, and sweeps 90 + s + b to
# (-0.15 cos s, 0, 0.15 sin s), where 1.2 starts and sweeps 90 - s to the top; 1.3 and 1.4
# are their mirrors (x and the sweeps negated).
seams:
  "1.1":   # bottom to left
    surfaces: [tube, plate]
    segments:
      - {kind: arc, center_m: [0, 0, 0], axis: [0, 1, 0], sweep_deg: "90 + side_split_deg + bottom_start_deg",
         start_m: ["0.15 * sin(radians(bottom_start_deg))", 0, "-0.15 * cos(radians(bottom_start_deg))"],
         n1: ["sin(radians(bottom_start_deg))", 0, "-cos(radians(bottom_start_deg))"], n2: [0, -1, 0]}
  "1.2":   # left to top
    surfaces: [tube, plate]
    segments:
      - {kind: arc, center_m: [0, 0, 0], axis: [0, 1, 0], sweep_deg: "90 - side_split_deg",
         start_m: ["-0.15 * cos(radians(side_split_deg))", 0, "0.15 * sin(radians(side_split_deg))"],
         n1: ["-cos(radians(side_split_deg))", 0, "sin(radians(side_split_deg))"], n2: [0, -1, 0]}
  "1.3":   # bottom to right (mirror of 1.1 through x = 0)
    surfaces: [tube, plate]
    segments:
      - {kind: arc, center_m: [0, 0, 0], axis: [0, 1, 0], sweep_deg: "-(90 + side_split_deg + bottom_start_deg)",
         start_m: ["-0.15 * sin(radians(bottom_start_deg))", 0, "-0.15 * cos(radians(bottom_start_deg))"],
         n1: ["-sin(radians(bottom_start_deg))", 0, "-cos(radians(bottom_start_deg))"], n2: [0, -1, 0]}
  "1.4":   # right to top (mirror of 1.2 through x = 0)
    surfaces: [tube, plate]
    segments:
      - {kind: arc, center_m: [0, 0, 0], axis: [0, 1, 0], sweep_deg: "-(90 - side_split_deg)",
         start_m: ["0.15 * cos(radians(side_split_deg))", 0, "0.15 * sin(radians(side_split_deg))"],
         n1: ["cos(radians(side_split_deg))", 0, "sin(radians(side_split_deg))"], n2: [0, -1, 0]}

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
  number: 4
  name: feasible_quarters
  description: >-
    Number of the four quarter seams feasible from one base, with the camera kept in line
    and with a free spin.

picture: {elev_deg: 20, azim_deg: -70}
