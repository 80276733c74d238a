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
``reuleaux/analysis-1``) as a ``Result``: a dict, whose keys can also be read as attributes, where
numbers come back as numpy arrays (``r.symmetry.axis.direction``, ``r.symmetry.twists``,
``r.spectrum``); and take the command line's options as keyword arguments with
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
import numbers as _numbers
import os as _os

from . import _reuleaux
from ._reuleaux import Chain

__version__ = _reuleaux.__version__

__all__ = ["se3_exp", "se3_log", "so3_exp", "so3_log", "adjoint", "dexp", "dexp_inverse",
           "analyze", "analyze_points", "analyze_mesh", "grasp", "joints", "symmetries", "visibility", "bop",
           "Chain", "Result", "__version__"]

_GRASP_OPTIONS = ("candidates", "random_sets", "seed", "min_distance", "edge_clearance", "torque_length", "refine",
                  "exclude_faces", "exclude_box", "contacts")
_NORMAL_MODES = ("auto", "face", "smooth", "given", "estimate")

try:
    import numpy as _np
except ImportError:  # the package works without numpy; arrays then stay lists
    _np = None


def _numeric(value):
    """Whether ``value`` is a non-empty list of numbers, or of such lists of one length (a vector,
    a matrix): what ``Result`` gives as a numpy array."""
    if not isinstance(value, list) or not value:
        return False
    if all(isinstance(x, _numbers.Real) and not isinstance(x, bool) for x in value):
        return True
    return all(isinstance(x, list) and len(x) == len(value[0]) and _numeric(x) for x in value)


class Result(dict):
    """A result object: the JSON the CLI prints, as a dict (``r["symmetry"]["class"]`` works as it
    always did), whose keys can also be read as attributes (``r.symmetry.residual`` for
    ``r["symmetry"]["residual"]``). Read as an attribute, a list of numbers, or a list of such
    lists, is a numpy array (``r.symmetry.axis.direction`` has shape (3,), ``r.symmetry.twists``
    (k, 6), ``r.spectrum`` (6,)); read by key it is the list. Keys that are Python keywords
    (``class``) are read by key."""

    __slots__ = ()

    def __getattr__(self, name):
        try:
            value = self[name]
        except KeyError:
            raise AttributeError(f"this result has no {name!r} (its keys: {', '.join(self)})") from None
        if _np is not None and _numeric(value):
            return _np.asarray(value, dtype=float)
        return value

    def __dir__(self):
        return list(self) + list(super().__dir__())


def _result(text):
    return _json.loads(text, object_hook=Result)


def _is_path(part):
    return isinstance(part, (str, bytes)) or hasattr(part, "__fspath__")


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
    """Loads and analyses a mesh or point-cloud file (a str or os.PathLike); returns the CLI's JSON
    object as a ``Result``. Given a list or tuple of paths, returns a list of results, in order.

    Failures to load or analyse raise RuntimeError with the CLI's one-line message, which names
    the file.
    """
    if isinstance(path, (list, tuple)):
        return [analyze(p, **options) for p in path]
    if not _is_path(path):
        raise TypeError(f"path: expected a file path or a list of them, got {type(path).__name__} "
                        "(arrays go to analyze_points or analyze_mesh)")
    return _result(_reuleaux.analyze_file(_os.fsdecode(path), options))


def analyze_points(points, normals=None, **options):
    """Analyses a point cloud: ``points`` (N, 3); ``normals`` (N, 3), or None to estimate them
    (noise-sized PCA, as the CLI does for clouds without normals), or one of the normal modes
    ('estimate', 'given', 'auto', ...) as a string. Returns the analysis ``Result``."""
    if isinstance(normals, str):
        if normals not in _NORMAL_MODES:
            raise ValueError(f"normals: expected an (N, 3) array, None, or one of {', '.join(map(repr, _NORMAL_MODES))}; got {normals!r}")
        options["normals"] = normals
        normals = None
    return _result(_reuleaux.analyze_points(points, normals, options))


def analyze_mesh(vertices, faces, **options):
    """Analyses a triangle mesh: ``vertices`` (V, 3) floats, ``faces`` (F, 3) vertex indices. It is
    repaired, wound outward and given crease-aware normals as a loaded file is. Returns the ``Result``."""
    return _result(_reuleaux.analyze_mesh(vertices, faces, options))


def symmetries(part, **options):
    """The part's symmetry group up to details, as ``reuleaux symmetries --json`` prints it
    (schema reuleaux/symmetries-1): the continuous pair and the finite group of rotations beside
    it, each element with its deviation and what breaks it. ``part`` is a path, a
    (vertices, faces) pair or an (N, 3) array of points; ``max_deviation`` (fraction of the
    diameter, 0.05) bounds what counts; the other options are the analysis options."""
    return _result(_reuleaux.symmetries(_part(part), options))


def bop(part, **options):
    """The BOP benchmark's ``models_info.json`` entry of one model (diameter, bounding box, and
    its continuous and discrete symmetries as BOP writes them), as ``reuleaux bop`` writes for a
    folder. ``part`` as for ``symmetries``. A folder (str or os.PathLike naming a directory) gives
    the whole ``models_info`` dict, keyed by the model id of each ``obj_NNNNNN`` file."""
    if _is_path(part) and _os.path.isdir(part):
        out = {}
        models = []
        for name in _os.listdir(part):
            stem, ext = _os.path.splitext(name)
            if stem.startswith("obj_") and stem[4:].isdigit() and ext.lower() in (".ply", ".stl", ".obj", ".off"):
                models.append((int(stem[4:]), name))
        for number, name in sorted(models):  # by model id, as the program writes them
            out[str(number)] = bop(_os.path.join(part, name), **options)
        if not out:
            raise RuntimeError(f"{_os.fsdecode(part)}: no obj_NNNNNN.{{ply,stl,obj,off}} models")
        return out
    return _result(_reuleaux.bop_info(_part(part), options))


def visibility(part, views=(), target=None, fov=0.0, plan=0, candidates=100, distance=0.0, **options):
    """Which motions cameras at given poses cannot see, as ``reuleaux visibility --json`` prints it
    (schema reuleaux/visibility-1). ``part``: a path or a (vertices, faces) pair (a mesh, whose
    visible surface is found by ray casting), or a point cloud (already one view). ``views``: camera
    eyes (x, y, z), looking at ``target`` or the part's centroid, or (x, y, z, qw, qx, qy, qz)
    looking along their +z; ``fov``: the cone of view's full angle in degrees (0: the half-space in
    front); ``plan``: choose this many views among ``candidates`` eyes at ``distance`` (0: 3 × the
    bounding radius) so that together they see every motion."""
    return _result(_reuleaux.visibility(_part(part), list(views), target, float(fov), int(plan), int(candidates), float(distance), options))


def _part(part):
    """A part argument as the compiled module takes it: a path, a (vertices, faces) tuple, or points."""
    if _is_path(part):
        return _os.fsdecode(part)
    if isinstance(part, (list, tuple)) and len(part) == 2 and not _is_path(part[0]):
        return (part[0], part[1])
    return part


def grasp(part, faces=None, fingers=7, **options):
    """A frictionless grasp of a closed mesh, certified by form closure: the object
    ``reuleaux grasp --json`` prints (found, contacts with point and pushing normal, epsilon, the
    exact certificate, ...). ``part`` is a path, a (vertices (V, 3), faces (F, 3)) pair, or the
    vertices with ``faces`` beside them: ``grasp(V, F)``.
    Grasp options: ``fingers`` (7–12), ``candidates``, ``random_sets``, ``seed``,
    ``min_distance``, ``edge_clearance`` (fraction of the RMS radius, 0.03), ``torque_length``,
    ``refine`` (bool), ``exclude_faces`` (list of face indices), ``exclude_box`` (x0, y0, z0, x1,
    y1, z1, or a list of such boxes: no finger on faces whose centroid is inside), ``contacts`` (a
    (K, 6) array of x, y, z, nx, ny, nz, normals pointing into the part: rate these instead of
    synthesising); the others are the analysis options. A part with a continuous symmetry has no
    grasp: ``found`` is False and ``defeating_twist`` the motion that escapes."""
    if isinstance(faces, _numbers.Integral) and not isinstance(faces, bool):  # grasp(path, 8): the fingers
        faces, fingers = None, faces
    if faces is not None:
        part = (part, faces)
    grasp_options = {k: options.pop(k) for k in list(options) if k in _GRASP_OPTIONS}
    grasp_options["fingers"] = fingers
    return _result(_reuleaux.grasp(_part(part), grasp_options, options))


def joints(parts, **options):
    """The joints between the parts of an assembly: the object ``reuleaux joints --json`` prints
    (schema reuleaux/joints-1): for each pair in contact, the lower pair its contact surfaces leave
    free, its parameters, twists, ranges and clearances. ``parts``: files (each scene node of a
    file a part) and (vertices, faces) pairs, in any mix; meshes only."""
    if _is_path(parts):
        raise TypeError("parts: expected a list of files or (vertices, faces) pairs, got one path (an assembly file goes in a list: [path])")
    return _result(_reuleaux.joints([_part(p) for p in parts], options))


Chain.__doc__ = """A serial chain: joint screws in the home pose and the tool's home pose.

``Chain.from_urdf(path, base="", tip="")`` reads a URDF (or Reuleaux's chain JSON);
``.dof``; ``.fk(q)`` the (4, 4) tool pose e^{q₁S₁}⋯e^{qₙSₙ}M; ``.jacobian(q)`` the (6, n) spatial
Jacobian (ω rows first); ``.ik(pose, seed=None, tolerance=1e-5, method="newton")`` from the middle
of the joint limits unless a seed is given: "newton" damped Newton on the twist error with
restarts, "ode" the screw path integrated then polished, "ipopt" the exact solution nearest the
seed; returns {"q", "success", "residual", "method"}. ``.joint_names``, ``.joint_types``,
``.limits`` (n, 2) (±inf where unlimited), ``.screws`` (n, 6) in the home pose, ``.home`` (4, 4)."""
