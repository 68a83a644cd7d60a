# Application case 5 — beam T-connection with stiffener (spec/cases.md, case 5).
# World frame: z up; metres; angles in the unit their key names. Base placements are
# (x, y, z, roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll) (spec/robots.md).
id: case5
title: Beam T-connection with stiffener

# The dimensions this case had to guess (the paper's figures are lost), each with the range
# a reader of the paper could defend; the stiffener and the seams below use them by name.
# The HEA 300 is a standard section (EN 10365), not a guess.
parameters:
  # Reconstruction: a 10 mm stiffener (its faces at y = +-stiff_t_m / 2, the seams on +y).
  stiff_t_m:
    {nominal: 0.010, min: 0.008, max: 0.015,
     reason: "the stiffener's thickness is not in the paper; 8-15 mm, about the HEA 300's web to its flange"}
  # Reconstruction: the stiffener reaches the flange tips (x = 0.150); seams 1 and 3 start
  # or end there.
  stiff_tip_x_m:
    {nominal: 0.150, min: 0.130, max: 0.150,
     reason: "where the stiffener ends is not in the paper; flush with the flange tips or up to 20 mm inside them"}
  # Reconstruction: 45 deg snipes of 0.035 m legs at the web. The seams stop at them. Below
  # 0.027 m (the root radius) the snipe would not clear the root fillet's tangent points.
  snipe_m:
    {nominal: 0.035, min: 0.030, max: 0.050,
     reason: "the snipes' size is not in the paper; 30-50 mm legs clear the 27 mm root radius with room for the weld"}

scene:
  # Floor z = 0 (spec). Reconstruction: 3 m x 3 m, 0.02 m thick, under the beam and bases.
  floor:
    kind: box
    size_m: [3.0, 3.0, 0.02]
    pose: {xyz_m: [0.0, 0.0, -0.01]}
  # HEA 300 (EN 10365: h 0.290, b 0.300, web 0.0085, flanges 0.014, root radius 0.027
  # between web and flanges) lying on the floor along y, web in the plane x = 0,
  # y in [-1, 1] (spec). The mesh (cases/make_meshes.py) is in these coordinates already;
  # reconstruction: each root fillet as 10 chords, within 0.083 mm of the circle.
  # Base A's mounting surface.
  beam:
    kind: mesh
    path: meshes/case5_hea300.stl
    scale: 1.0
    pose: {xyz_m: [0, 0, 0]}
  # Stiffener between the flanges on the +x side, in the plane y = 0: y in [-0.005, 0.005],
  # x in [0.00425, 0.150] (web face to flange tips), z in [0.014, 0.276] (flange to
  # flange), its two inner corners at the web sniped by 45 deg cuts of 0.035 m legs (spec).
  # An extrusion of its outline in (x, z) along y, in world coordinates (a box cannot be
  # sniped): the loader writes it as a mesh, the same as cases/make_meshes.py's
  # meshes/case5_stiffener.stl at the nominal values. The snipes clear the 0.027 root radii:
  # 13.6 mm from the arc along the corner's bisector, 5.7 mm at the fillet's nearest
  # (tangent) points (make_meshes.py has the arithmetic).
  stiffener:
    kind: extrusion
    along: y
    span_m: ["-stiff_t_m / 2", "stiff_t_m / 2"]
    outline_m:   # (x, z), counter-clockwise: the two snipes at the web (x = 0.00425), then the tip
      - [0.00425, "0.014 + snipe_m"]
      - ["0.00425 + snipe_m", 0.014]
      - [stiff_tip_x_m, 0.014]
      - [stiff_tip_x_m, 0.276]
      - ["0.00425 + snipe_m", 0.276]
      - [0.00425, "0.276 - snipe_m"]

bases:
  # spec/cases.md (the paper's table of base positions), except C's x (below).
  A: {xyz_m: [0.0, 0.0, 0.29], rpy_deg: [0, 0, 0], mounted_on: beam}   # on the top flange
  B: {xyz_m: [0.6, -0.25, 0.0], rpy_deg: [0, 0, 180], mounted_on: floor}
  # The paper's x = 0.20 puts the 0.11 m base (radius 0.055) 5 mm into the bottom flange's
  # tip (x = 0.150); x = 0.22 leaves 0.015 m, clear of it by the 1 cm collision margin
  # (spec/cases.md).
  C: {xyz_m: [0.22, 0.25, 0.0], rpy_deg: [0, 0, -90], mounted_on: floor}

# Seams on the +y face of the stiffener (y = 0.005 = stiff_t_m / 2, n2 = +y), along its
# three welded edges (from the tip x = stiff_tip_x_m, to the snipes at 0.00425 + snipe_m),
# stopping at the snipes; a welder does them as 1, 2, 3, each a pass of its own (spec). No
# chained "U" seam: the snipes interrupt it (spec). Reconstruction: surface 1 is the beam
# (flange or web), surface 2 the stiffener; at the default 45 deg tilt on square plates the
# order does not matter (w is the bisector).
seams:
  "1":   # under the top flange (z = 0.276, n1 = -z), from the flange tip to the top snipe (travel -x)
    surfaces: [beam, stiffener]
    segments:
      - {kind: line, start_m: [stiff_tip_x_m, "stiff_t_m / 2", 0.276], end_m: ["0.00425 + snipe_m", "stiff_t_m / 2", 0.276],
         n1: [0, 0, -1], n2: [0, 1, 0]}
  "2":   # down the web (x = 0.00425, n1 = +x), between the snipes: z 0.276 - 0.035 to 0.014 + 0.035 (travel -z)
    surfaces: [beam, stiffener]
    segments:
      - {kind: line, start_m: [0.00425, "stiff_t_m / 2", "0.276 - snipe_m"], end_m: [0.00425, "stiff_t_m / 2", "0.014 + snipe_m"],
         n1: [1, 0, 0], n2: [0, 1, 0]}
  "3":   # on the bottom flange (z = 0.014, n1 = +z), from the bottom snipe to the flange tip (travel +x)
    surfaces: [beam, stiffener]
    segments:
      - {kind: line, start_m: ["0.00425 + snipe_m", "stiff_t_m / 2", 0.014], end_m: [stiff_tip_x_m, "stiff_t_m / 2", 0.014],
         n1: [0, 0, 1], n2: [0, 1, 0]}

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
  number: 5
  name: postures_per_seam
  description: >-
    Number of feasible postures per seam (1, 2, 3) per base; whether one base does all
    three seams; otherwise the fewest bases that do.

picture: {elev_deg: 30, azim_deg: -30}
