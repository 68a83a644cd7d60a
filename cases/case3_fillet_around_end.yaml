# Application case 3 — fillet weld around the end of a rib (spec/cases.md, case 3).
# World frame: z up; metres; angles in the unit their key names. Base placements are
# (x, y, z, roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll) (spec/robots.md).
id: case3
title: Fillet weld around the end of a rib

# The dimensions this case had to guess (the paper's figures are lost), each with the range
# a reader of the paper could defend; the scene and the seams below use them by name.
parameters:
  # Reconstruction: a 20 mm rib. Its rounded end's radius is half of it, so the rib's faces
  # (x = +-rib_t_m / 2), its rounded end and the seam around it all move with it.
  rib_t_m:
    {nominal: 0.02, min: 0.01, max: 0.04,
     reason: "the rib's thickness is not in the paper; 10-40 mm plates are what a fillet around the end is welded on"}
  # Reconstruction: the bead covers the last 0.24 m of each side, from y = -0.25.
  seam_start_y_m:
    {nominal: -0.25, min: -0.40, max: -0.15,
     reason: "where the bead starts on each side is not in the paper; from base A a bead nearer the wall is out of reach, one shorter than 0.09 m hardly a side"}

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
  # Rib plate 0.02 m thick (rib_t_m) standing on the floor against the wall (spec):
  # x in [-0.01, 0.01], z in [0, 0.25], from the wall (y = 0) to y = -0.49, where its
  # rounded end begins.
  # Reconstruction: the straight part as a box and the rounded end as a cylinder (exact
  # distances for the collision check, and no facets for the bead to run off).
  rib:
    kind: box
    size_m: [rib_t_m, 0.49, 0.25]
    pose: {xyz_m: [0.0, -0.245, 0.125]}
  # The rib's rounded end (spec): the half-cylinder of radius 0.01 (half the thickness,
  # rib_t_m / 2, as spec/welding.md "contour" has it) about the vertical line x = 0,
  # y = -0.49, so the tip is at y = -0.50 (-(0.49 + rib_t_m / 2)). Reconstruction: a whole
  # cylinder, 0.25 long along z, centred at (0, -0.49, 0.125); its other half lies inside
  # the box, so the union is the spec's rib.
  rib_end:
    kind: cylinder
    radius_m: "rib_t_m / 2"
    length_m: 0.25
    pose: {xyz_m: [0.0, -0.49, 0.125]}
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

# One trajectory in three parts around the rib's free end, at the rib's foot (spec).
# Surfaces: the floor (n1 = +z) and the rib face the bead runs on (n2; on the rounded end
# the outward radial normal). The bead covers the last 0.24 m of each flat side, from
# y = -0.25 (seam_start_y_m; spec: from base A a bead reaching the wall is out of reach) to y = -0.49
# where the rounded end begins. The anchors (&) let seam "1" reuse 1.1 and 1.2 exactly.
seams:
  # 1.1: along the +x face (x = +0.01 = rib_t_m / 2) from y = -0.25 to y = -0.49 (travel -y);
  # e1 = n2 = +x.
  "1.1":
    surfaces: [floor, rib]
    segments:
      - &side_1_1 {kind: line, start_m: ["rib_t_m / 2", seam_start_y_m, 0], end_m: ["rib_t_m / 2", -0.49, 0],
                   n1: [0, 0, 1], n2: [1, 0, 0]}
  # 1.2: back along the -x face (x = -0.01 = -rib_t_m / 2) from y = -0.49 to y = -0.25
  # (travel +y); n2 = -x.
  "1.2":
    surfaces: [floor, rib]
    segments:
      - &side_1_2 {kind: line, start_m: ["-rib_t_m / 2", -0.49, 0], end_m: ["-rib_t_m / 2", seam_start_y_m, 0],
                   n1: [0, 0, 1], n2: [-1, 0, 0]}
  # The whole trajectory (spec/welding.md "contour"): 1.1, the 180 deg arc of radius 0.01
  # (rib_t_m / 2) about the vertical through (0, -0.49, 0) around the rounded end, then 1.2, one chain.
  # The arc's start tangent is axis x radial = +z x +x = +y, so the sweep is -180 deg: the
  # travel starts along -y (continuing 1.1), passes the tip (0, -0.50, 0) at -90 deg and
  # ends at (-0.01, -0.49, 0) travelling +y (continuing 1.2). n1 = +z and n2 = +x (the
  # radial normal at the start) turn with the arc, so n2 is -y at the tip and -x at the
  # end: the rule frames meet those of 1.1 and 1.2 exactly, there is no corner and no
  # slerp; with welding.end_transition_m = 0 the torch turns about z at v / r, by default
  # its lean turns over the end transition (below). contour: welded 15 % faster (spec).
  # Surface 2 is the rib: the box on the sides, its rounded end (rib_end) on the arc.
  "1":
    surfaces: [floor, rib]
    segments:
      - *side_1_1
      - {kind: arc, center_m: [0.0, -0.49, 0], axis: [0, 0, 1], start_m: ["rib_t_m / 2", -0.49, 0], sweep_deg: -180,
         n1: [0, 0, 1], n2: [1, 0, 0], contour: true}
      - *side_1_2

# spec/welding.md defaults; ranges from the paper's "Welding Process" section.
welding:
  tilt_deg: {default: 45, min: 40, max: 50}
  drag_deg: {default: 7, min: -10, max: 15}        # positive = push
  # Reconstruction: 10..20 mm, the usual stick-out for a 1.2 mm wire (the paper gives 15).
  stick_out_m: {default: 0.015, min: 0.010, max: 0.020}
  speed_cm_min: {default: 90, min: 15, max: 90}    # 90 cm/min = 15 mm/s, the most critical
  # spec/welding.md: a corner transition of 0.02 to 0.20 m (none occurs in this case: the
  # contour is an arc, not a corner).
  corner_transition_m: {default: 0.20, min: 0.02, max: 0.20}
  # spec/welding.md "contour": the torch's lean turns round the rib's end at a constant rate
  # over this much seam, centred on the arc's middle (0.20 m: pi / 0.20 rad per metre, the
  # window reaching 0.084 m into each side); 0 keeps the arc's rule frames (1 / r).
  end_transition_m: {default: 0.20, min: 0, max: 0.20}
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
