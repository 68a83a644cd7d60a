"""The published data of the four real cobots that urdf/make_urdf.py writes as URDF.

Every number below is the manufacturer's, transcribed from the file and lines cited next to
it (repository @ commit); the collision capsules were measured on the manufacturers'
collision meshes (see COLLISION). Nothing here is copied from a mesh. Units: m, kg, kg m^2,
rad, rad/s, N m. A joint is (name, parent, child, xyz, rpy, axis, lower, upper, velocity,
effort), as in the manufacturer's URDF/xacro; an inertial is (mass, com, rpy, (ixx, ixy, ixz,
iyy, iyz, izz)) in the link's own frame, as the URDF <inertial> writes it.
"""

from __future__ import annotations

import math

PI = math.pi
DEG = math.radians  # the UR and FANUC files give angles in degrees (!degrees / radians())

UR_REPO = "UniversalRobots/Universal_Robots_ROS2_Description @ 2221ec0f"
FANUC_REPO = "FANUC-CORPORATION/fanuc_description @ 250d3fa4"
DOOSAN_REPO = "DoosanRobotics/doosan-robot2 @ ec924254"


def cylinder_inertia(mass: float, radius: float, length: float):
    """ur_common.xacro's cylinder_inertial (L14-22), used by UR for the base, whose tensor
    physical_parameters.yaml does not list: ixx = iyy = m (3 r^2 + l^2) 0.0833333, izz = m r^2 / 2."""
    transverse = mass * (3 * radius**2 + length**2) * 0.0833333
    return (transverse, 0.0, 0.0, transverse, 0.0, mass * radius**2 / 2)


def _ur_joints(shoulder_z, forearm_x, wrist_1_xz, wrist_2_yz, wrist_3_yz, velocity, effort):
    """UR's six revolute joints: origins from config/<model>/default_kinematics.yaml (K
    L2-37, read in urdf/inc/ur_common.xacro L92-133, placed by urdf/ur_macro.xacro L274-337),
    the segments' nonzero numbers given here, every rpy K's (the same for both models), axis
    z; limits from config/<model>/joint_limits.yaml (JL L11-80), whose angles are `!degrees`.
    The elbow's +-180 deg is the file's: JL L38-47 say it is "artificially" limited to half
    its real range for MoveIt/OMPL (the real range is not published)."""
    half_pi = 1.570796327  # K's upper_arm and wrist_2 roll, as written
    k = [((0, 0, shoulder_z), (0, 0, 0)),
         ((0, 0, 0), (half_pi, 0, 0)),
         ((forearm_x, 0, 0), (0, 0, 0)),
         ((wrist_1_xz[0], 0, wrist_1_xz[1]), (0, 0, 0)),
         ((0, *wrist_2_yz), (half_pi, 0, 0)),
         ((0, *wrist_3_yz), (1.570796326589793, 3.141592653589793, 3.141592653589793))]
    names = [("shoulder_pan_joint", "base_link_inertia", "shoulder_link"),
             ("shoulder_lift_joint", "shoulder_link", "upper_arm_link"),
             ("elbow_joint", "upper_arm_link", "forearm_link"),
             ("wrist_1_joint", "forearm_link", "wrist_1_link"),
             ("wrist_2_joint", "wrist_1_link", "wrist_2_link"),
             ("wrist_3_joint", "wrist_2_link", "wrist_3_link")]
    spans = [DEG(360), DEG(360), DEG(180), DEG(360), DEG(360), DEG(360)]
    return [(n, p, c, xyz, rpy, (0, 0, 1), -s, s, v, e)
            for (n, p, c), (xyz, rpy), s, v, e in zip(names, k, spans, velocity, effort)]


UR_HEADER = (
    "Chain: urdf/ur_macro.xacro (M) L264-337 with config/{model}/default_kinematics.yaml (K)\n"
    "L2-37, written with K's numbers as they are (1.570796327, the ~2e-11 m z terms): the fixed\n"
    "base_link -> base_link_inertia has rpy (0, 0, pi) (M L264-272). Limits: config/{model}/\n"
    "joint_limits.yaml L11-80 (`!degrees`); the elbow's +-180 deg is the file's \"artificial\"\n"
    "half range (L38-47; the real range is not published). Inertials: physical_parameters.yaml\n"
    "(PP) masses L8-14, centres of mass L28-52, rpy L54-{rpy_end} (placed by M L110-244);\n"
    "the base tensor is ur_common.xacro's cylinder_inertial (L14-22) of PP L22-25's base\n"
    "cylinder. Our `flange` is UR's tool0 (= wrist_3_link, M L376-387): z out of the flange\n"
    "(UR's own `flange` link has x out; it is not written here)."
)

REAL = {
    "ur5e": {
        "title": "Universal Robots UR5e",
        "morphology": "ur_like",
        "l_arm": 0.425 + 0.3922,  # |a2| + |a3| of the DH table (UR's a2 = -0.425, a3 = -0.3922)
        "source": f"{UR_REPO}, config/ur5e/*.yaml, urdf/ur_macro.xacro",
        "header": UR_HEADER.replace("{model}", "ur5e").replace("{rpy_end}", "80") + "\n"
        "UR5e tensors: this commit's \"cylinder approximation\" (PP L81-124). A later copy of the\n"
        "file (@ 3426d674, CHANGELOG 3.1.0: \"Update inertia matrix for UR3e and UR5e from\n"
        "measurements\") has the same masses and centres of mass with measured tensors; we keep\n"
        "the cited commit's, since the static torques (masses, centres of mass) are the same.",
        "fixed_base": ("base_link_inertia", (0, 0, 0), (0, 0, PI)),
        "joints": _ur_joints(
            0.1625, -0.425, (-0.3922, 0.1333), (-0.0997, -2.044881182297852e-11),
            (0.09959999999999999, -2.042830148012698e-11),
            velocity=[DEG(180)] * 6,
            effort=[150.0, 150.0, 150.0, 28.0, 28.0, 28.0]),
        "inertials": {
            "base_link_inertia": (4.0, (0, 0, 0), (0, 0, 0), cylinder_inertia(4.0, 0.06, 0.05)),
            "shoulder_link": (3.761, (0, -0.00193, -0.02561), (0, 0, 0), (0.0102675, 0, 0, 0.0102675, 0, 0.00666)),
            "upper_arm_link": (8.058, (-0.2125, 0, 0.11336), (0, 1.570796326794897, 0),
                               (0.1338858, 0, 0, 0.1338858, 0, 0.0151074)),
            "forearm_link": (2.846, (-0.2422, 0, 0.0265), (0, 1.570796326794897, 0),
                             (0.0312094, 0, 0, 0.0312094, 0, 0.004095)),
            "wrist_1_link": (1.37, (0, -0.01634, -0.0018), (0, 0, 0), (0.0025599, 0, 0, 0.0025599, 0, 0.0021942)),
            "wrist_2_link": (1.3, (0, 0.01634, -0.0018), (0, 0, 0), (0.0025599, 0, 0, 0.0025599, 0, 0.0021942)),
            "wrist_3_link": (0.365, (0, 0, -0.001159), (0, 0, 0), (9.8904e-05, 0, 0, 9.8904e-05, 0, 1.32117e-04)),
        },
        "flange": ("wrist_3_link", (0, 0, 0), (0, 0, 0)),
        "hose": ("upper_arm_link", (-0.425, 0, 0)),  # the elbow_joint origin in upper_arm_link
    },
    "ur10e": {
        "title": "Universal Robots UR10e",
        "morphology": "ur_like",
        "l_arm": 0.6127 + 0.57155,  # |a2| + |a3|
        "source": f"{UR_REPO}, config/ur10e/*.yaml, urdf/ur_macro.xacro",
        "header": UR_HEADER.replace("{model}", "ur10e").replace("{rpy_end}", "79") + "\n"
        "UR10e tensors: UR's full tensors of this commit (PP L80-122).",
        "fixed_base": ("base_link_inertia", (0, 0, 0), (0, 0, PI)),
        "joints": _ur_joints(
            0.1807, -0.6127, (-0.57155, 0.17415), (-0.11985, -2.458164590756244e-11),
            (0.11655, -2.390480459346185e-11),
            velocity=[DEG(120), DEG(120), DEG(180), DEG(180), DEG(180), DEG(180)],
            effort=[330.0, 330.0, 150.0, 54.0, 54.0, 54.0]),
        "inertials": {
            "base_link_inertia": (4.0, (0, 0, 0), (0, 0, 0), cylinder_inertia(4.0, 0.075, 0.038)),
            "shoulder_link": (7.369, (0.021, -0.027, 0.0), (1.570796326794897, 0, 0),
                              (0.03408, 0.00002, -0.00425, 0.03529, 0.00008, 0.02156)),
            "upper_arm_link": (13.051, (-0.2327, 0.0, 0.158), (0, 0, 0),
                               (0.02814, 0.00005, -0.01561, 0.77068, 0.00002, 0.76943)),
            "forearm_link": (3.989, (-0.33155, 0.0, 0.068), (0, 0, 0),
                             (0.01014, 0.00008, 0.00916, 0.30928, 0.0, 0.30646)),
            "wrist_1_link": (2.1, (0.0, -0.018, 0.007), (1.570796326794897, 0, 0),
                             (0.00296, -0.00001, 0.0, 0.00222, -0.00024, 0.00258)),
            "wrist_2_link": (1.98, (0.0, 0.018, -0.007), (-1.570796326794897, 0, 0),
                             (0.00296, -0.00001, 0.0, 0.00222, -0.00024, 0.00258)),
            "wrist_3_link": (0.615, (0.0, 0.0, -0.026), (0, 0, 0), (0.00040, 0.0, 0.0, 0.00041, 0.0, 0.00034)),
        },
        "flange": ("wrist_3_link", (0, 0, 0), (0, 0, 0)),
        "hose": ("upper_arm_link", (-0.6127, 0, 0)),
    },
    "crx10ia_l": {
        "title": "FANUC CRX-10iA/L",
        "morphology": "wrist_offset",
        "l_arm": 0.710 + 0.540,  # |a2| + |d4| of the DH table
        "source": f"{FANUC_REPO}, fanuc_crx_description/urdf/crx10ia_l_urdf_macro.xacro",
        "header": (
            "Chain: fanuc_crx_description/urdf/crx10ia_l_urdf_macro.xacro (X) joints L293-362, all\n"
            "rpy 0; limits X L30-56 (degrees, converted with radians() as X does; no document is\n"
            "cited for them; J3's +-270 deg is as written for the /L). Inertials: X L77-289 (no\n"
            "inertial rpy). Our `flange` is X's fanuc_flange (L388-390): J6_link + (0.160, 0, 0)\n"
            "(X's flange, L380-382) turned by rpy (pi, -pi/2, 0), so that z points out of the flange."
        ),
        "joints": [
            ("J1", "base_link", "J1_link", (0, 0, 0.245), (0, 0, 0), (0, 0, 1), -DEG(179.9), DEG(179.9), DEG(120), 400.0),
            ("J2", "J1_link", "J2_link", (0, 0, 0), (0, 0, 0), (0, 1, 0), -DEG(179.9), DEG(179.9), DEG(120), 400.0),
            ("J3", "J2_link", "J3_link", (0, 0, 0.710), (0, 0, 0), (0, -1, 0), -DEG(270), DEG(270), DEG(180), 200.0),
            ("J4", "J3_link", "J4_link", (0, 0, 0), (0, 0, 0), (-1, 0, 0), -DEG(190), DEG(190), DEG(180), 60.0),
            ("J5", "J4_link", "J5_link", (0.540, 0, 0), (0, 0, 0), (0, -1, 0), -DEG(179.9), DEG(179.9), DEG(180), 60.0),
            ("J6", "J5_link", "J6_link", (0, -0.150, 0), (0, 0, 0), (-1, 0, 0), -DEG(225), DEG(225), DEG(180), 60.0),
        ],
        "inertials": {
            "base_link": (4.517, (-0.01099, 0.00068, 0.06387), (0, 0, 0),
                          (0.012030117, -0.000225344, 0.001122373, 0.016142165, -0.000086473, 0.019880412)),
            "J1_link": (10.673, (-0.00058, -0.04577, -0.03713), (0, 0, 0),
                        (0.107483279, -0.003187604, 0.001474912, 0.066223333, -0.019080999, 0.07617368)),
            "J2_link": (11.472, (-0.00005, -0.18506, 0.33295), (0, 0, 0),
                        (1.254548468, -0.000000339, -0.000116455, 1.22471305, 0.072788114, 0.062673661)),
            "J3_link": (4.162, (0.0352, -0.01088, 0.00006), (0, 0, 0),
                        (0.007588888, 0.001725574, -0.000011685, 0.019835773, 0.000026918, 0.018316462)),
            "J4_link": (3.969, (0.3726, -0.00262, -0.00013), (0, 0, 0),
                        (0.004604385, -0.003895767, 0.000048747, 0.080457951, 0.000002764, 0.08116905)),
            "J5_link": (2.509, (0.0225, -0.11714, 0.0013), (0, 0, 0),
                        (0.006138756, -0.001800644, -0.000021155, 0.004453218, -0.000288577, 0.00771992)),
            "J6_link": (1.305, (0.11455, 0.00041, 0.0001), (0, 0, 0),
                        (0.001477627, 0.000009863, 0.000000933, 0.001399425, 0.000000404, 0.001451937)),
        },
        "flange": ("J6_link", (0.160, 0, 0), (PI, -PI / 2, 0)),
        "hose": ("J2_link", (0, 0, 0.710)),  # the J3 origin in J2_link
    },
    "doosan_m1013": {
        "title": "Doosan Robotics M1013",
        "morphology": "puma_like",
        "l_arm": 0.62 + 0.559,  # |a2| + |d4|
        "source": f"{DOOSAN_REPO}, dsr_description2/xacro/macro.m1013.white.xacro",
        "header": (
            "Chain: dsr_description2/xacro/macro.m1013.white.xacro (X) joints L31-221, axes z.\n"
            "X writes pi/2 as 1.571; we write pi/2 exactly: 1.571 is 2.04e-4 rad off and moves\n"
            "link_6 by up to 0.36 mm from the geometry of the ideal (DH) arm, which is what the\n"
            "M1013 is built to. Limits: X's <limit> lines (L36, 66, 120, 150, 191, 221), as written;\n"
            "no document is cited for them. The effort limits 346, 346, 163, 50, 50, 50 N m are the\n"
            "xacro's; the repository's MuJoCo model (dsr_description2/mujoco_models/m1013/m1013.xml)\n"
            "gives 346, 346, 300, 300, 200, 100 N m instead: which is the rating is not published.\n"
            "Inertials: X L10-230 (no inertial rpy). X has no flange frame; our `flange` is link_6\n"
            "(as dsr_description2/urdf/m1013_isaac_sim.urdf L239-244's tool0), z along axis 6."
        ),
        "joints": [
            ("joint_1", "base_link", "link_1", (0, 0, 0.1525), (0, 0, 0), (0, 0, 1), -6.2832, 6.2832, 2.0944, 346.0),
            ("joint_2", "link_1", "link_2", (0, 0.0345, 0), (0, -PI / 2, -PI / 2), (0, 0, 1), -6.2832, 6.2832, 2.0944, 346.0),
            ("joint_3", "link_2", "link_3", (0.62, 0, 0), (0, 0, PI / 2), (0, 0, 1), -2.7925, 2.7925, 3.1416, 163.0),
            ("joint_4", "link_3", "link_4", (0, -0.559, 0), (PI / 2, 0, 0), (0, 0, 1), -6.2832, 6.2832, 3.927, 50.0),
            ("joint_5", "link_4", "link_5", (0, 0, 0), (-PI / 2, 0, 0), (0, 0, 1), -6.2832, 6.2832, 3.927, 50.0),
            ("joint_6", "link_5", "link_6", (0, -0.121, 0), (PI / 2, 0, 0), (0, 0, 1), -6.2832, 6.2832, 3.927, 50.0),
        ],
        "inertials": {
            "base_link": (4.12, (-3.4e-05, -0.004815, 0.048482), (0, 0, 0),
                          (0.016331, -6.4837e-06, 2.0048e-06, 0.014945, -0.00051686, 0.022577)),
            "link_1": (7.8, (0.000119, 0.0428, -0.006383), (0, 0, 0),
                       (0.04506, 4.1126e-05, -5.2533e-05, 0.029679, -0.0019959, 0.047056)),
            "link_2": (10.83, (0.25973, -5.3e-05, 0.15782), (0, 0, 0),
                       (0.037586, -0.00036999, -0.0069927, 0.84943, 4.0201e-05, 0.85021)),
            "link_3": (3.68, (-1.5e-05, -0.006702, 0.044608), (0, 0, 0),
                       (0.018748, 7.8071e-06, -5.0324e-06, 0.018972, -0.00099342, 0.011502)),
            "link_4": (3.82, (7.1e-05, 0.091879, -0.18252), (0, 0, 0),
                       (0.19063, -1.8037e-05, -3.8576e-05, 0.17268, -0.052996, 0.030386)),
            "link_5": (2.82, (-0.000273, 0.003651, 0.032088), (0, 0, 0),
                       (0.015583, 2.135e-05, -5.1895e-06, 0.011519, 0.00042553, 0.0088671)),
            "link_6": (1.16, (-0.000292, 7e-06, -0.0539), (0, 0, 0),
                       (0.0048282, 4.1298e-06, 6.9879e-06, 0.0059519, 4.252e-06, 0.0061263)),
        },
        "flange": ("link_6", (0, 0, 0), (0, 0, 0)),
        "hose": ("link_2", (0.62, 0, 0)),  # the joint_3 origin in link_2
    },
}

# Collision shapes, in each link's own frame: ("capsule", p0, p1, r, source) or ("cylinder",
# p0, p1, r, source) (flat-ended). Our measurement on the manufacturers' collision meshes at
# the commits above (no mesh is copied here): each mesh was scaled and placed with its
# <collision><origin> into the link frame; a capsule = the segment p0-p1 swept by r, its axis
# parallel to a link axis, r and offset fitted (Nelder-Mead) so that every mesh vertex lies
# inside (100 % enclosed; capsule volume about 1.5-2x the mesh's). The root link carries the
# flat-ended cylinder instead (axis z; r = the minimum enclosing circle of the projected hull;
# ends = the mesh's extent): it is the base footprint placement/mount.py reads and fits a disc
# base better. make_urdf writes a capsule as a <cylinder> p0->p1 of radius r plus a <sphere>
# at each end (one sphere where p0 = p1: the tightest capsule is a sphere).
UR5E_MESH = "meshes/ur5e/collision/"
UR10E_MESH = "meshes/ur10e/collision/"
CRX_MESH = "fanuc_crx_description/meshes/crx10ia_l/collision/"
M1013_MESH = "dsr_description2/meshes/m1013_collision/"
COLLISION = {
    "ur5e": {
        # base.stl lies on base_link_inertia; its cylinder is on the z axis, which base_link's
        # rpy (0, 0, pi) maps onto itself, so it is the same in base_link. Its radius is the
        # mesh's (the footprint); its height is not the mesh's 0.0991 m but the base cylinder
        # UR gives in physical_parameters.yaml L22-25 (UR5e 0.05 m, UR10e 0.038 m): at the
        # mesh's height the base stays within the 0.01 m margin of the upper arm's capsule
        # (a body that is not adjacent) at every posture (the upper arm's shoulder housing
        # overhangs the base rim by design; docs/robots.md gives the check).
        "base_link": [("cylinder", (0, 0, 0), (0, 0, 0.05), 0.0756, UR5E_MESH + "base.stl (radius; height PP L22-25)")],
        "shoulder_link": [("capsule", (0, -0.0155, -0.0028), (0, 0, -0.0028), 0.0843, UR5E_MESH + "shoulder.stl")],
        "upper_arm_link": [("capsule", (-0.4245, 0, 0.1288), (-0.0122, 0, 0.1288), 0.0897, UR5E_MESH + "upperarm.stl")],
        "forearm_link": [("capsule", (-0.3889, 0, 0.0170), (0.0008, 0, 0.0170), 0.0722, UR5E_MESH + "forearm.stl")],
        "wrist_1_link": [("capsule", (0, -0.0012, -0.0226), (0, -0.0012, -0.0007), 0.0642, UR5E_MESH + "wrist1.stl")],
        "wrist_2_link": [("capsule", (0, -0.0077, -0.0031), (0, 0.0123, -0.0031), 0.0571, UR5E_MESH + "wrist2.stl")],
        "wrist_3_link": [("capsule", (0, -0.0020, -0.0274), (0, 0.0007, -0.0274), 0.0421, UR5E_MESH + "wrist3.stl")],
    },
    "ur10e": {
        "base_link": [("cylinder", (0, 0, 0), (0, 0, 0.038), 0.0951, UR10E_MESH + "base.stl (radius; height PP L22-25)")],
        "shoulder_link": [("capsule", (0, -0.0137, -0.0006), (0, 0, -0.0006), 0.1105, UR10E_MESH + "shoulder.stl")],
        "upper_arm_link": [("capsule", (-0.5911, 0, 0.1754), (0.0003, 0, 0.1754), 0.1101, UR10E_MESH + "upperarm.stl")],
        "forearm_link": [("capsule", (-0.5643, 0, 0.0504), (0.0009, 0, 0.0504), 0.0754, UR10E_MESH + "forearm.stl")],
        "wrist_1_link": [("capsule", (0, -0.0260, -0.0134), (0, 0.0007, -0.0134), 0.0710, UR10E_MESH + "wrist1.stl")],
        "wrist_2_link": [("capsule", (0, -0.0027, -0.0075), (0, 0.0291, -0.0075), 0.0643, UR10E_MESH + "wrist2.stl")],
        "wrist_3_link": [("capsule", (0, -0.0029, -0.0290), (0, 0.0008, -0.0290), 0.0496, UR10E_MESH + "wrist3.stl")],
    },
    "crx10ia_l": {
        "base_link": [("cylinder", (-0.0114, 0, 0), (-0.0114, 0, 0.0850), 0.1064, CRX_MESH + "base.stl")],
        "J1_link": [("capsule", (0, -0.0303, -0.1037), (0, -0.0303, 0), 0.1188, CRX_MESH + "j1.stl")],
        "J2_link": [("capsule", (0, -0.1776, 0.0041), (0, -0.1776, 0.7100), 0.1209, CRX_MESH + "j2.stl")],
        "J3_link": [("capsule", (0, -0.0193, 0), (0.1055, -0.0193, 0), 0.0861, CRX_MESH + "j3.stl")],
        "J4_link": [("capsule", (0.1808, -0.0117, 0), (0.5408, -0.0117, 0), 0.0696, CRX_MESH + "j4.stl")],
        "J5_link": [("capsule", (0, -0.1291, 0), (0.0575, -0.1291, 0), 0.0789, CRX_MESH + "j5.stl")],
        "J6_link": [("capsule", (0.1259, -0.0029, 0), (0.1259, 0.0113, 0), 0.0524, CRX_MESH + "j6.stl")],
    },
    "doosan_m1013": {
        # MF1013_0_0 also holds a 0.2 m cable/connector tail (out to y = -0.349); the base
        # footprint is its largest closed part, the body ("body only" fit).
        "base_link": [("cylinder", (0, 0, 0), (0, 0, 0.0558), 0.1221, M1013_MESH + "MF1013_0_0.dae (body only)")],
        "link_1": [("capsule", (0, 0.0117, -0.0170), (0, 0.0117, 0.0088), 0.1182, M1013_MESH + "MF1013_1_0.dae")],
        # link_2 has three collision files: one shape per file (one capsule round all three
        # would be 3.2x the mesh volume). MF1013_2_0, the shoulder housing round joint 2's axis
        # (link_2's z), is not its fitted capsule (a 0.1265 m sphere, which reaches within the
        # margin of the base at every posture) but a cylinder on that axis spanning the file's
        # extent along it (AABB z 0.0683 to 0.2879 m) of the file's half-width across it (AABB
        # y +-0.0810, x from -0.0803; beyond x = 0.081 the file joins the tube that MF1013_2_1's
        # capsule covers). Unlike the fits it is not checked to enclose every vertex.
        "link_2": [
            ("cylinder", (0, 0, 0.0683), (0, 0, 0.2879), 0.0810, M1013_MESH + "MF1013_2_0.dae (AABB, on joint 2's axis)"),
            ("capsule", (0.1276, -0.0007, 0.1626), (0.5242, -0.0007, 0.1626), 0.0503, M1013_MESH + "MF1013_2_1.dae"),
            ("capsule", (0.6076, 0, 0.1645), (0.6092, 0, 0.1645), 0.1124, M1013_MESH + "MF1013_2_2.dae"),
        ],
        "link_3": [("capsule", (0, -0.0170, 0.0147), (0, 0.0042, 0.0147), 0.0932, M1013_MESH + "MF1013_3_0.dae")],
        # link_4: the slanted forearm shell MF1013_4_0 with a free (tilted) axis, since an
        # axis-parallel capsule round it is 16.6x its volume (tilted: 3.41x), and the wrist
        # housing MF1013_4_1.
        "link_4": [
            ("capsule", (0, -0.0021, -0.4452), (0, 0.1372, -0.0688), 0.0598, M1013_MESH + "MF1013_4_0.dae (tilted axis)"),
            ("capsule", (0, 0.1234, -0.0104), (0, 0.1704, -0.0104), 0.0748, M1013_MESH + "MF1013_4_1.dae"),
        ],
        "link_5": [("capsule", (0, 0, 0.0127), (0, 0.0162, 0.0127), 0.0833, M1013_MESH + "MF1013_5_0.dae")],
        "link_6": [("capsule", (0, 0, -0.0348), (0, 0, -0.0348), 0.0509, M1013_MESH + "MF1013_6_0.dae")],
    },
}
