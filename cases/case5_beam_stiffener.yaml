# Application case 5 — beam T-connection with stiffener (spec/cases.md, case 5).
# World frame: z up; metres; angles in the unit their key names. Base placements are
# (x, y, z, roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll) (spec/robots.md).
id: case5
title: Beam T-connection with stiffener

scene:
  # Floor z = 0 (spec). Reconstruction: 3 m x 3 m, 0.02 m thick, under the beam and bases.
  floor:
    kind: box
    size_m: [3.0, 3.0, 0.02]
    pose: {xyz_m: [0.0, 0.0, -0.01]}
  # HEA 300 (h 0.290, b 0.300, web 0.0085, flanges 0.014) lying on the floor along y, web
  # in the plane x = 0, y in [-1, 1] (spec). The mesh (cases/make_meshes.py) is in these
  # coordinates already. Reconstruction: no root radii. Base A's mounting surface.
  beam:
    kind: mesh
    path: meshes/case5_hea300.stl
    scale: 1.0
    pose: {xyz_m: [0, 0, 0]}
  # Stiffener between the flanges on the +x side, in the plane y = 0: y in [-0.005, 0.005],
  # x in [0.00425, 0.150] (web face to flange tips), z in [0.014, 0.276] (spec).
  stiffener:
    kind: box
    size_m: [0.14575, 0.01, 0.262]
    pose: {xyz_m: [0.077125, 0.0, 0.145]}

bases:
  # spec/cases.md (the paper's table of base positions).
  A: {xyz_m: [0.0, 0.0, 0.29], rpy_deg: [0, 0, 0], mounted_on: beam}   # on the top flange
  B: {xyz_m: [0.6, -0.25, 0.0], rpy_deg: [0, 0, 180], mounted_on: floor}
  C: {xyz_m: [0.2, 0.25, 0.0], rpy_deg: [0, 0, -90], mounted_on: floor}

# Seams on the +y face of the stiffener (y = 0.005, n2 = +y), along its three welded edges,
# a U welded as 1, 2, 3 (spec). Reconstruction: surface 1 is the beam (flange or web),
# surface 2 the stiffener; at the default 45 deg tilt on square plates the order does not
# matter (w is the bisector). Each seam is evaluated alone, and "U" chains them.
seams:
  "1":   # under the top flange (z = 0.276, n1 = -z), from the flange tip to the web (travel -x)
    surfaces: [beam, stiffener]
    segments:
      - &seam1 {kind: line, start_m: [0.150, 0.005, 0.276], end_m: [0.00425, 0.005, 0.276], n1: [0, 0, -1], n2: [0, 1, 0]}
  "2":   # down the corner with the web (x = 0.00425, n1 = +x) (travel -z)
    surfaces: [beam, stiffener]
    segments:
      - &seam2 {kind: line, start_m: [0.00425, 0.005, 0.276], end_m: [0.00425, 0.005, 0.014], n1: [1, 0, 0], n2: [0, 1, 0]}
  "3":   # on the bottom flange (z = 0.014, n1 = +z), from the web to the flange tip (travel +x)
    surfaces: [beam, stiffener]
    segments:
      - &seam3 {kind: line, start_m: [0.00425, 0.005, 0.014], end_m: [0.150, 0.005, 0.014], n1: [0, 0, 1], n2: [0, 1, 0]}
  "U":   # 1, 2, 3 in one trajectory, with a corner transition at each inside corner
    surfaces: [beam, stiffener]
    segments: [*seam1, *seam2, *seam3]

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
  number: 5
  name: postures_per_seam
  description: >-
    Number of feasible postures per seam (1, 2, 3) per base; whether one base does all
    three seams; otherwise the fewest bases that do.

picture: {elev_deg: 30, azim_deg: -30}
