"""Reuleaux: which rigid motions a part's surface cannot resist.

From a mesh or a point cloud, the continuous symmetries of the surface: the motions no number of
frictionless fingers can stop and no camera watching optical flow can see (planar, spherical,
cylindrical, revolute, prismatic and helical lower pairs), with their axes, pitches, centres and
planes; and the Lie-group kinematics behind them.

Conventions (everywhere):

* A twist is ``s = (ω, v)``, ω first: a point ``p`` moves with velocity ``ω × p + v``.
* A joint with unit axis ω through ``u`` and pitch ``h`` has ``v = u × ω + (h / 2π) ω``; the pitch
  is the translation per full turn, positive for a right-handed screw.
* Poses are 4 × 4 homogeneous matrices; lengths are in the input's own units, angles in radians.

The analysis functions return the object ``reuleaux analyze --json`` prints (schema
``reuleaux/analysis-1``) as a dict, and take the command line's options as keyword arguments with
``-`` spelt ``_``: ``tolerance`` (rad, default 0.03), ``normals`` ('auto', 'face', 'smooth',
'given', 'estimate'), ``crease_angle`` (degrees, 40), ``neighbours`` (0: automatic),
``no_check`` (bool), ``patches`` (bool), ``min_patch_area`` (fraction), ``max_deviation``
(fraction of the diameter, 0.05: the symmetry group's bound), ``no_group`` (bool), ``max_elements``,
``max_bytes``, ``sensor`` ('auto', 'depth', 'independent': the noise model of a cloud's estimated
normals) and ``viewpoint`` (the depth camera's position, three numbers; implies 'depth'). The result's ``group`` is the symmetry group up to details. Bad input raises ValueError (arrays) or RuntimeError (files, with the CLI's
message); the GIL is released while the analysis runs, so threads can analyse in parallel.

Example::

    import numpy as np, reuleaux
    r = reuleaux.analyze("part.stl")
    r["symmetry"]["class"], r["symmetry"].get("axis")
    t = np.linspace(0, 2 * np.pi, 4000)
    ring = np.c_[np.cos(t), np.sin(t), 0 * t]           # a circle: points only
    reuleaux.analyze_points(ring)["symmetry"]["class"]
"""
import json as _json

from . import _reuleaux
from ._reuleaux import Chain

__all__ = ["se3_exp", "se3_log", "so3_exp", "so3_log", "adjoint", "dexp", "dexp_inverse",
           "analyze", "analyze_points", "analyze_mesh", "grasp", "joints", "Chain"]

_GRASP_OPTIONS = ("candidates", "random_sets", "seed", "min_distance", "edge_clearance", "torque_length", "refine", "exclude_faces")


def se3_exp(s):
    """exp: se(3) → SE(3). ``s`` (6,) a twist (ω, v); returns the (4, 4) pose e^[s]."""
    return _reuleaux.se3_exp(s)


def se3_log(T):
    """log: SE(3) → se(3), with |ω| ∈ [0, π]; accurate near 0 and near π. ``T`` (4, 4); returns (6,)."""
    return _reuleaux.se3_log(T)


def so3_exp(w):
    """exp: so(3) → SO(3). ``w`` (3,) a rotation vector (axis × angle); returns (3, 3)."""
    return _reuleaux.so3_exp(w)


def so3_log(R):
    """log: SO(3) → so(3): the rotation vector of ``R`` (3, 3), angle in [0, π]; returns (3,)."""
    return _reuleaux.so3_log(R)


def adjoint(T):
    """Ad(T), (6, 6), acting on twists (ω first): [[R, 0], [[t]× R, R]]."""
    return _reuleaux.adjoint(T)


def dexp(s):
    """The left Jacobian of exp at the twist ``s`` (6,): d/dε exp(s + ε) exp(s)⁻¹ = dexp(s) ε; (6, 6)."""
    return _reuleaux.dexp(s)


def dexp_inverse(s):
    """The inverse of dexp(s), (6, 6)."""
    return _reuleaux.dexp_inverse(s)


def analyze(path, **options):
    """Loads and analyses a mesh or point-cloud file; returns the CLI's JSON object as a dict.

    Failures to load or analyse raise RuntimeError with the CLI's one-line message.
    """
    return _json.loads(_reuleaux.analyze_file(str(path), options))


def analyze_points(points, normals=None, **options):
    """Analyses a point cloud: ``points`` (N, 3), ``normals`` (N, 3) or None to estimate them
    (noise-sized PCA, as the CLI does for clouds without normals). Returns the analysis dict."""
    return _json.loads(_reuleaux.analyze_points(points, normals, options))


def analyze_mesh(vertices, faces, **options):
    """Analyses a triangle mesh: ``vertices`` (V, 3) floats, ``faces`` (F, 3) vertex indices. It is
    repaired, wound outward and given crease-aware normals as a loaded file is. Returns the dict."""
    return _json.loads(_reuleaux.analyze_mesh(vertices, faces, options))


def grasp(part, fingers=7, **options):
    """A frictionless grasp of a closed mesh, certified by form closure: the object
    ``reuleaux grasp --json`` prints (found, contacts with point and pushing normal, epsilon, the
    exact certificate, ...). ``part`` is a path or a (vertices (V, 3), faces (F, 3)) pair.
    Grasp options: ``fingers`` (7–12), ``candidates``, ``random_sets``, ``seed``,
    ``min_distance``, ``edge_clearance`` (fraction of the RMS radius, 0.03), ``torque_length``, ``refine`` (bool), ``exclude_faces`` (list of face
    indices); the others are the analysis options. A part with a continuous symmetry has no
    grasp: ``found`` is False and ``defeating_twist`` the motion that escapes."""
    grasp_options = {k: options.pop(k) for k in list(options) if k in _GRASP_OPTIONS}
    grasp_options["fingers"] = fingers
    if not isinstance(part, tuple):
        part = str(part)
    return _json.loads(_reuleaux.grasp(part, grasp_options, options))


def joints(paths, **options):
    """The joints between the parts of an assembly (files, each scene node a part; meshes only):
    the object ``reuleaux joints --json`` prints (schema reuleaux/joints-1): for each pair in
    contact, the lower pair its contact surfaces leave free, its parameters, twists and range."""
    return _json.loads(_reuleaux.joints([str(p) for p in paths], options))


Chain.__doc__ = """A serial chain: joint screws in the home pose and the tool's home pose.

``Chain.from_urdf(path, base="", tip="")`` reads a URDF (or Reuleaux's chain JSON);
``.dof``; ``.fk(q)`` the (4, 4) tool pose e^{q₁S₁}⋯e^{qₙSₙ}M; ``.jacobian(q)`` the (6, n) spatial
Jacobian (ω rows first); ``.ik(pose, seed=None, tolerance=1e-5)`` damped Newton on the twist error
with restarts, from the middle of the joint limits unless a seed is given, returning
{"q", "success", "residual"}."""
