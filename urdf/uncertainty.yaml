# The robot model's uncertain parameters (issue 27; docs/sensitivity.md "Uncertain
# parameters"): what we had to reconstruct or guess about each robot, with the range a
# reader of its sources could defend. weldcpp.robot_uncertainty applies a value to a
# robot's URDF before urdfdom reads it. One block per robot group (the <weldcpp group=...>
# element of each URDF: "paper" for the paper's arms, "real" for the manufacturers'
# cobots; a user's URDF without the element takes "real"), the same names in every block.
paper:
  link_radius_scale:
    nominal: 1.0
    range: [0.8, 1.1]
    reason: "the paper's 3D link models are lost; our capsule radii are reconstructions"
  torch_radius_scale:
    nominal: 1.0
    range: [0.75, 1.25]
    reason: "the paper's torch model is lost; the tube and nozzle radii are guessed"
  camera_offset_m:
    nominal: 0.0
    range: [-0.03, 0.03]
    reason: "where the camera sits along the torch is not given"
  payload_mass_scale:
    nominal: 1.0
    range: [0.8, 1.2]
    reason: "the torch (in the table's body 6) and the 2 kg hose are estimates"
real:
  link_radius_scale:
    nominal: 1.0
    range: [0.8, 1.1]
    reason: "our capsules are fitted round the vendors' meshes, not measured"
  torch_radius_scale:
    nominal: 1.0
    range: [0.75, 1.25]
    reason: "the cobot torch is a generic one, not a vendor's model"
  camera_offset_m:
    nominal: 0.0
    range: [-0.03, 0.03]
    reason: "where the camera sits along the torch depends on its bracket"
  payload_mass_scale:
    nominal: 1.0
    range: [0.8, 1.2]
    reason: "the 1.5 kg torch with bracket and the 2 kg hose are estimates"
