"""
weldcpp C++ core: robot kinematics and statics on KDL, collisions on FCL (see the weldcpp package).
"""
import collections.abc
import typing

import numpy
import numpy.typing

__all__: list[str] = ['RULES', 'CheckResult', 'CollisionPair', 'IkResult', 'Robot', 'Scene', 'evaluate_path', 'load_mesh', 'posture_name']
class Robot:
    """
    A 6R welding robot loaded from a URDF file: forward kinematics, Jacobian and static
    torques computed with KDL. Joint angles in radians, lengths in metres.
    """
    @staticmethod
    def from_urdf(path: typing.Any, tool: str = 'weld_tip') -> Robot:
        """
        Load a robot from a URDF file.
        
        Parameters
        ----------
        path : str or os.PathLike
            The URDF file. The chain from its root link to ``tool`` must have six revolute
            (or continuous) joints with ``<limit velocity= effort=>``.
        tool : str
            The link whose frame is the tool frame (default ``weld_tip``, the wire tip).
        
        Raises
        ------
        ValueError
            If the file is missing or malformed, the tool is unknown, or the chain is not 6R.
        """
    @staticmethod
    def from_urdf_string(xml: str, tool: str = 'weld_tip') -> Robot:
        """
        Load a robot from URDF text (see from_urdf).
        """
    def dh(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Standard-DH parameters read from the URDF's joint axes, in the convention robot makers
        publish: DH frame 0 is joint 1's parent link when its z lies along axis 1 (UR's
        base_link_inertia), and each x_i is chosen so that |offset| <= pi/2 (so a_i may be negative,
        as in UR's tables). Frame 6 is the link "flange" when it lies on axis 6.
        
        Returns
        -------
        ndarray, shape (6, 4)
            Rows i = 1..6 of (d, a, alpha, offset), with theta_i = q_i + offset. The tool pose is
            dh_frame0() @ prod_i Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i) @ dh_frame6_to_tool().
        """
    def dh_frame0(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        DH frame 0 of dh()'s rows in the URDF base frame, shape (4, 4).
        """
    def dh_frame6_to_tool(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The tool frame in DH frame 6 of dh()'s rows, shape (4, 4).
        """
    def fk(self, q: numpy.typing.ArrayLike, base_pose: numpy.typing.ArrayLike = None) -> numpy.typing.NDArray[numpy.float64]:
        """
        Pose of the tool frame.
        
        Parameters
        ----------
        q : array_like, shape (6,) or (N, 6)
        base_pose : array_like, shape (4, 4), optional
            The base placement in the world; without it the pose is in the base frame.
        
        Returns
        -------
        ndarray, shape (4, 4) or (N, 4, 4)
        """
    def gravity_torques(self, q: numpy.typing.ArrayLike, base_pose: numpy.typing.ArrayLike = None) -> numpy.typing.NDArray[numpy.float64]:
        """
        Static holding torques in N·m: the torque each motor applies to hold the arm still under
        gravity (0, 0, -9.81) m/s^2 in the world (docs/robots.md).
        
        Parameters
        ----------
        q : array_like, shape (6,) or (N, 6)
        base_pose : array_like, shape (4, 4), optional
            The base placement in the world (floor, wall or ceiling); default: the identity.
        
        Returns
        -------
        ndarray, shape (6,) or (N, 6)
        """
    def ik(self, pose: numpy.typing.ArrayLike) -> IkResult:
        """
        Every IK solution of a tool pose (closed form, or the general solver for other arms).
        
        Parameters
        ----------
        pose : array_like, shape (4, 4)
            The pose of the tool frame in the base frame.
        
        Returns
        -------
        IkResult
            ``.q`` (k, 6), ``.labels`` (k,), ``.singular`` (k,); k = 0 when unreachable.
        """
    def ik_batch(self, poses: numpy.typing.ArrayLike) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.bool]]:
        """
        IK of many tool poses, with the GIL released.
        
        Parameters
        ----------
        poses : array_like, shape (N, 4, 4)
        
        Returns
        -------
        q : ndarray, shape (N, S, 6)
            S = ik_max_solutions (8 for the closed forms, 16 for general arms). Slot k holds the
            solution with posture label k (closed forms: see posture_name; general arms: the k-th in
            the pose's canonical order), NaN where absent.
        valid : ndarray of bool, shape (N, S)
        """
    def ik_general(self, pose: numpy.typing.ArrayLike) -> IkResult:
        """
        Every IK solution of a tool pose by the general solver, whatever the arm (for a closed-form
        arm, a second answer to compare with ``ik``). Labels are canonical indices ('P0', ...).
        
        Parameters
        ----------
        pose : array_like, shape (4, 4)
            The pose of the tool frame in the base frame.
        
        Returns
        -------
        IkResult
        """
    def ik_numeric(self, pose: numpy.typing.ArrayLike, seeds: numpy.typing.ArrayLike, max_iterations: typing.SupportsInt | typing.SupportsIndex = 500) -> numpy.typing.NDArray[numpy.float64]:
        """
        Numeric multi-start IK on KDL: a benchmark peer and test oracle, not the product's IK.
        
        KDL's ``ChainIkSolverPos_LMA`` (Levenberg-Marquardt, task-space weights all 1, so metres
        and radians weigh alike) on the robot's KDL chain, from each seed in turn, as a MoveIt
        user would run a numeric solver from random seeds. KDL zeroes rotation errors below
        ``KDL::epsilon`` (1e-6), so each result within 1e-3 of the pose gets up to 4 Gauss-Newton
        steps (KDL's Jacobian, an exact rotation error). Only results that KDL's forward kinematics
        then puts within 1e-9 m and 1e-9 rad of the pose are kept; they are wrapped to (-pi, pi]
        and merged when every joint is within 1e-6 rad. Use ``ik`` for the closed-form
        or general solver, which returns every solution.
        
        Parameters
        ----------
        pose : array_like, shape (4, 4)
            The pose of the tool frame in the base frame (as for ``ik``).
        seeds : array_like, shape (S, 6)
            Start configurations, one LMA run each.
        max_iterations : int, default 500
            LMA's iteration limit per seed (KDL's default).
        
        Returns
        -------
        ndarray, shape (k, 6)
            The distinct solutions, in the order first found; k = 0 when no seed converged.
        """
    def inverse_dynamics(self, q: numpy.typing.ArrayLike, qd: numpy.typing.ArrayLike, qdd: numpy.typing.ArrayLike, base_pose: numpy.typing.ArrayLike = None) -> numpy.typing.NDArray[numpy.float64]:
        """
        Dynamic joint torques in N·m (inverse dynamics, KDL's recursive Newton-Euler solver): the
        torque each motor applies for the arm at q to move with speeds qd and accelerations qdd
        under gravity (0, 0, -9.81) m/s^2 in the world. The bodies are those of gravity_torques
        (the spec's masses and centres of mass, the hose point mass) with the URDF's inertia
        tensors; with qd = qdd = 0 it equals gravity_torques.
        
        Parameters
        ----------
        q : array_like, shape (6,) or (N, 6)
            Joint angles in rad.
        qd, qdd : array_like, the shape of q
            Joint speeds in rad/s and accelerations in rad/s^2.
        base_pose : array_like, shape (4, 4), optional
            The base placement in the world (floor, wall or ceiling); default: the identity.
        
        Returns
        -------
        ndarray, shape (6,) or (N, 6)
        """
    def is_singular(self, q: numpy.typing.ArrayLike, margin_deg: typing.SupportsFloat | typing.SupportsIndex = 6.0) -> typing.Any:
        """
        True where a configuration is within margin_deg of a singular family (spec: 6 degrees).
        """
    def jacobian(self, q: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
        """
        Geometric Jacobian at the tool frame's origin, in the base frame.
        
        Returns
        -------
        ndarray, shape (6, 6) or (N, 6, 6)
            Rows 0-2: linear velocity; rows 3-5: angular velocity.
        """
    def link_poses(self, q: numpy.typing.ArrayLike, base_pose: numpy.typing.ArrayLike = None) -> dict:
        """
        Pose of every link (including the fixed torch, nozzle, camera and tool frames).
        
        Returns
        -------
        dict[str, ndarray]
            Link name -> (4, 4) pose, or (N, 4, 4) for q of shape (N, 6), in the base frame or,
            with ``base_pose``, in the world.
        """
    def singularity(self, q: numpy.typing.ArrayLike) -> typing.Any:
        """
        Distance to each singular family in degrees: {'shoulder', 'elbow', 'wrist', 'jacobian'}
        (floats for q of shape (6,), arrays for (N, 6)). The shoulder family's equivalent angle is
        the angle between axis 1 and the wrist point seen from the shoulder, in the arm's plane.
        'jacobian' is a general arm's one family: acos(1 - sigma^2) for the smallest singular value
        sigma of the Jacobian with its linear rows divided by L_arm (90 for the closed forms, whose
        three families are 90 for a general arm). cpp/include/weldcpp/ik/ik.hpp documents each family.
        """
    @property
    def base_link(self) -> str:
        ...
    @property
    def collision_geometry(self) -> dict:
        """
        The URDF's <collision> elements of every link, as urdfdom read them (the shapes the
        collision rule checks): link name -> list of dicts with ``type`` ("box", "cylinder",
        "sphere" or "mesh"), ``size`` (box: edge lengths; cylinder: radius, length along the
        local z; sphere: radius), ``mesh_path`` and ``scale`` (meshes) and ``origin`` (4, 4), the
        shape's pose in the link frame. Links without collision geometry map to [].
        """
    @property
    def ik_family(self) -> str:
        """
        The IK family detected from the URDF's joint axes: 'spherical_wrist', 'parallel_axes' (closed forms) or 'general'.
        """
    @property
    def ik_max_solutions(self) -> int:
        """
        How many IK solutions a pose can have here: 8 (closed forms) or 16 (general arms); ik_batch's slots.
        """
    @property
    def ik_method(self) -> str:
        """
        The method the IK uses: 'closed_form_spherical_wrist', 'closed_form_parallel_axes', 'search_1d_joint4', 'search_1d_joint6', 'polynomial_raghavan_roth' or 'search_2d_joints56'.
        """
    @property
    def ik_method_reason(self) -> str:
        """
        Why that method: the axis pattern found in the URDF.
        """
    @property
    def joint_names(self) -> list[str]:
        ...
    @property
    def l_arm(self) -> float:
        """
        The arm length L_arm in metres that normalises the criteria (docs/robots.md). A general arm's singularity measure scales the Jacobian by the L_arm it had when the IK was first used.
        """
    @l_arm.setter
    def l_arm(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def link_names(self) -> list[str]:
        """
        Names of every link, in the order of link_poses.
        """
    @property
    def name(self) -> str:
        ...
    @property
    def position_lower(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Joint position lower limits in rad, (6,): a revolute joint's <limit lower=>, -inf for a
        continuous joint (docs/feasibility.md: rule 0 of feasibility).
        """
    @property
    def position_upper(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Joint position upper limits in rad, (6,): a revolute joint's <limit upper=>, +inf for a
        continuous joint.
        """
    @property
    def speed_limits(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Joint speed limits in rad/s, (6,).
        """
    @property
    def tool(self) -> str:
        ...
    @property
    def torque_limits(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Joint torque limits in N·m, (6,).
        """
class IkResult:
    """
    All IK solutions of one pose.
    """
    def __len__(self) -> int:
        ...
    @property
    def labels(self) -> list[str]:
        """
        (k,) posture names: 'S+E-W+' (closed forms) or 'P3' (general arms: index in the canonical order)
        """
    @property
    def q(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (k, 6) joint angles in (-pi, pi]
        """
    @property
    def singular(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        (k,) True where branches coincide (closed forms) or within about 1e-3 rad of a singularity (general)
        """
class CollisionPair:
    """
    Two bodies closer than the margin: names and signed distance (m).
    """
    def __iter__(self) -> collections.abc.Iterator:
        ...
    @property
    def a(self) -> str:
        """
        The robot link.
        """
    @property
    def b(self) -> str:
        """
        The other robot link (self collision) or the scene object.
        """
    @property
    def distance(self) -> float:
        """
        Signed distance in metres: <= 0 touching or penetrating (0 for a crossed mesh surface).
        """
    @property
    def self_collision(self) -> bool:
        ...
class CheckResult:
    """
    Result of Scene.check.
    """
    def __bool__(self) -> bool:
        ...
    @property
    def min_distance(self) -> float:
        """
        Smallest distance found: exact with exact=True, else the smallest offending distance or inf.
        """
    @property
    def nearest(self) -> CollisionPair | None:
        """
        The pair of min_distance, or None.
        """
    @property
    def ok(self) -> bool:
        """
        True when nothing is within the margin.
        """
    @property
    def pairs(self) -> list[CollisionPair]:
        """
        Offending pairs (the first one, or all with report='all').
        """
class Scene:
    """
    The robot's environment: named CAD meshes and primitives, each placed in the world
    (metres, z up). Build it once; check any number of joint configurations and base
    placements against it (meshes are loaded and their hierarchies built once).
    
    Collisions are checked with a margin (default 0.01 m, docs/feasibility.md) between every body
    of the robot (links, torch, camera) and the scene, and between the robot's own bodies,
    except the allowed pairs: adjacent links (links joined by fixed joints are one body), the
    base against the object named by ``mount``, and the nozzle against ``workpiece`` objects.
    """
    def __contains__(self, arg0: str) -> bool:
        ...
    def __init__(self) -> None:
        ...
    def __len__(self) -> int:
        ...
    def add_box(self, name: str, size: numpy.typing.ArrayLike, pose: numpy.typing.ArrayLike, *, workpiece: bool = True) -> None:
        """
        Add a box of edge lengths ``size`` (3,), centred at ``pose`` (4, 4) (a slab makes a floor or plate).
        """
    def add_cylinder(self, name: str, radius: typing.SupportsFloat | typing.SupportsIndex, length: typing.SupportsFloat | typing.SupportsIndex, pose: numpy.typing.ArrayLike, *, workpiece: bool = True) -> None:
        """
        Add a solid cylinder along the local z axis of ``pose``, centred on it.
        """
    def add_mesh(self, name: str, path: typing.Any, pose: numpy.typing.ArrayLike = None, scale: numpy.typing.ArrayLike = 1.0, *, workpiece: bool = True) -> None:
        """
        Add a mesh file (STL ASCII/binary, OBJ, PLY, glTF/GLB, Collada, ...) loaded with assimp.
        
        Parameters
        ----------
        name : str
            Unique name of the object (reported in collision pairs).
        path : str or os.PathLike
        pose : array_like, shape (4, 4), optional
            Placement of the file's frame in the world; default the identity.
        scale : float or array_like, shape (3,)
            Multiplies the coordinates (e.g. 0.001 for an STL in millimetres). Collada files
            already carry their unit (``<unit meter=>``) and up axis, which are applied first.
        workpiece : bool
            A part being welded, which the nozzle may touch (default True). Set False for
            fixtures and obstacles.
        
        Raises
        ------
        ValueError
            Missing, unreadable, unsupported or corrupt file, no triangles, duplicate name.
        """
    def add_sphere(self, name: str, radius: typing.SupportsFloat | typing.SupportsIndex, pose: numpy.typing.ArrayLike, *, workpiece: bool = True) -> None:
        """
        Add a sphere centred at ``pose``.
        """
    def check(self, robot: Robot, q: numpy.typing.ArrayLike, base_pose: numpy.typing.ArrayLike = None, margin: typing.SupportsFloat | typing.SupportsIndex = 0.01, *, mount: str | None = None, report: str = 'first', exact: bool = False) -> CheckResult:
        """
        Is any body of the robot within ``margin`` of the scene or of another of its bodies?
        
        Parameters
        ----------
        robot : Robot
        q : array_like, shape (6,)
            Joint angles in radians.
        base_pose : array_like, shape (4, 4), optional
            The base placement in the world; default the identity.
        margin : float
            Metres (docs/feasibility.md: 0.01). A pair closer than this is a collision.
        mount : str, optional
            The scene object the base is mounted on: the base may touch it.
        report : {'first', 'all'}
            Stop at the first offending pair, or list all of them.
        exact : bool
            Also compute the exact minimum distance over every checked pair (``min_distance``
            and ``nearest``), at a higher cost.
        
        Returns
        -------
        CheckResult
            ``ok``, ``pairs`` (CollisionPair: ``a``, ``b``, ``distance``), ``min_distance``,
            ``nearest``.
        """
    def check_batch(self, robot: Robot, q: numpy.typing.ArrayLike, base_pose: numpy.typing.ArrayLike = None, margin: typing.SupportsFloat | typing.SupportsIndex = 0.01, *, mount: str | None = None) -> numpy.typing.NDArray[numpy.bool]:
        """
        Scene.check for many configurations, with the GIL released.
        
        Parameters
        ----------
        robot : Robot
        q : array_like, shape (N, 6)
        base_pose : array_like, shape (4, 4) or (N, 4, 4), optional
            One base placement for every row, or one per row.
        margin : float
        mount : str, optional
        
        Returns
        -------
        ndarray of bool, shape (N,)
            True where nothing is within the margin.
        """
    @property
    def object_names(self) -> list[str]:
        """
        Names of the objects, in the order they were added.
        """
def evaluate_path(robot: Robot, poses: numpy.typing.ArrayLike, times: numpy.typing.ArrayLike, base_pose: numpy.typing.ArrayLike, scene: Scene = None, *, mount: str | None = None, margin: typing.SupportsFloat | typing.SupportsIndex = 0.01, singularity_margin_deg: typing.SupportsFloat | typing.SupportsIndex = 6.0, free_spin: bool = False, spin_step_deg: typing.SupportsFloat | typing.SupportsIndex = 10.0, spin_objective: str = 'longest_run', all_rules: bool = True, whole_seam: bool = False, jump_tol_deg: typing.SupportsFloat | typing.SupportsIndex = 10.0, threads: typing.SupportsInt | typing.SupportsIndex = 0, torque_model: str = 'static', reference_collisions: bool = False, verdicts_only: bool = False) -> list:
    """
    Track every IK posture of the first pose along a sampled path and check each sample
    (docs/feasibility.md: rule 0, joint position limits; then reach, collision,
    singularity, joint speed, torque).
    
    Parameters
    ----------
    robot : Robot
    poses : array_like, shape (N, 4, 4)
        World poses of the robot's tool frame along the path.
    times : array_like, shape (N,)
        Strictly increasing times in seconds.
    base_pose : array_like, shape (4, 4)
        The base placement in the world.
    scene : Scene, optional
        The collision scene; without it collisions are not checked.
    mount : str, optional
        The scene object the base is mounted on (allowed to touch the base).
    margin, singularity_margin_deg : float
        docs/feasibility.md: 0.01 m and 6 degrees.
    free_spin : bool
        Choose the spin about the wire per sample (camera not kept): candidates every
        spin_step_deg plus the exact front and behind spins.
    spin_objective : {"longest_run", "lowest_speed_ratio"}
        What the free spin optimises after the longest run: the least joint motion with
        every rule kept (speed included), or, for criterion 3, the lowest peak joint speed
        ratio with rules 0, 1, 2, 3 and 5 kept (speed is not a failure there).
    all_rules : bool
        Check every rule at every sample (else skip collision where a cheaper rule failed).
    whole_seam : bool
        Screening for a search: postures (and free-spin runs) start at the first sample and
        each is checked up to its first failure of rules 0, 1, 2, 3 or 5; later samples are left
        unchecked (flagged reach, q NaN). Only "does a posture weld the whole seam" is exact.
    jump_tol_deg : float
        A tracked joint moving more than this between two samples is a branch change.
    threads : int
        Threads for the postures (0: one per core; 1 inside parallel processes).
    torque_model : {"static", "dynamic"}
        The torques rule 5 checks: the static holding torques (the paper's rule, the
        default) or the dynamic ones along the path (inverse dynamics with the tracked
        speeds and accelerations). Both are computed and reported either way.
    reference_collisions : bool
        Tests only: the plain margin check, every pair queried by FCL's distance with no
        shortcut (the fast path's bounds are checked against it), and the free spin's plain
        search, every state's holding torques by KDL's RNE. Slow.
    verdicts_only : bool
        Verdicts and the ranking's figures only (placement sweeps): a collision's pair may be
        reported with an upper bound of its distance, tau is computed only where rules 0-3
        hold (NaN, rule 5 unflagged elsewhere, unless nothing is feasible), and tau_dyn is
        NaN (its figures 0) unless torque_model is "dynamic". Feasibility, intervals, qd,
        the figures and the first failing rule of each sample that is judged are unchanged.
    
    Returns
    -------
    list of dict
        One per starting posture: label, q, qd, qdd (accelerations, central second
        differences), tau (static), tau_dyn (dynamic) (N, 6), spin (N,) or None, rules (N,)
        bit flags (RULES), speed_joint, torque_joint, family, limit_joint (N,; -1 where that
        rule holds; limit_joint: the joint furthest outside its position limits), cuspidal (N,)
        bool (a branch change, rule reach, of a general-solver arm away from every singular
        family; never for the closed-form families), pair_a, pair_b,
        pair_distance, feasible_fraction, interval (first, last) or None, and the figures
        qd_mean_pct, tau_mean_pct, qd_max_pct, qd_max_joint, tau_max_pct, tau_max_joint,
        tau_dyn_mean_pct, tau_dyn_max_pct, tau_dyn_max_joint, and the largest
        |tau_dyn - tau|: tau_diff_max_nm (N·m), tau_diff_max_pct (% of the joint's limit)
        and tau_diff_max_joint (the joint of the % maximum), over the same samples.
    """
def load_mesh(path: typing.Any, scale: typing.Any = 1.0) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.int32], bool]:
    """
    Load a CAD mesh file the way Scene.add_mesh does (assimp).
    
    Returns
    -------
    vertices : ndarray, shape (V, 3), metres
    triangles : ndarray of int, shape (T, 3)
    closed : bool
        Every edge is shared by two triangles (the mesh bounds a volume).
    
    Raises
    ------
    ValueError
        Missing, unreadable, unsupported or corrupt file, or no triangles.
    """
def posture_name(label: typing.SupportsInt | typing.SupportsIndex) -> str:
    """
    Name of a posture label 0..7 (bit 0 shoulder, bit 1 elbow, bit 2 wrist): e.g. 'S+E-W+'.
    """
RULES: dict = {'joint limit': 32, 'reach': 1, 'collision': 2, 'singularity': 4, 'speed': 8, 'torque': 16}
