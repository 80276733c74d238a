"""The Python package against independent truth: scipy's matrix exponential, finite differences,
the command line's own JSON, analytic surfaces sampled here, and the CLI's forward kinematics.

Run by CTest with PYTHONPATH=build/python and REULEAUX_BIN=build/bin/reuleaux."""
import json
import os
import subprocess
import threading

import numpy as np
import pytest
import scipy.linalg

import reuleaux

BIN = os.environ.get("REULEAUX_BIN", "build/bin/reuleaux")
SOURCE = os.environ.get("REULEAUX_SOURCE_DIR", ".")
rng = np.random.default_rng(20261215)


def hat(s):
    w, v = s[:3], s[3:]
    m = np.zeros((4, 4))
    m[:3, :3] = [[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]
    m[:3, 3] = v
    return m


def random_twist(max_angle=np.pi):
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    return np.r_[axis * rng.uniform(0, max_angle), rng.normal(size=3)]


# ---- Lie group core ----

def test_se3_exp_is_the_matrix_exponential():
    for _ in range(200):
        s = random_twist() * rng.uniform(0.1, 3)
        assert np.allclose(reuleaux.se3_exp(s), scipy.linalg.expm(hat(s)), atol=1e-12, rtol=0)


def test_so3_exp_is_the_matrix_exponential():
    for _ in range(200):
        w = rng.normal(size=3) * 2
        assert np.allclose(reuleaux.so3_exp(w), scipy.linalg.expm(hat(np.r_[w, 0, 0, 0])[:3, :3]), atol=1e-12, rtol=0)


@pytest.mark.parametrize("angles", [(1e-12, 1e-4), (1e-4, 3.0), (np.pi - 1e-4, np.pi - 1e-9)])
def test_log_inverts_exp(angles):
    for _ in range(300):
        s = np.r_[random_twist()[:3] / 1, rng.normal(size=3)]
        s[:3] *= rng.uniform(*angles) / np.linalg.norm(s[:3])
        assert np.allclose(reuleaux.se3_log(reuleaux.se3_exp(s)), s, atol=1e-9, rtol=0)
        assert np.allclose(reuleaux.so3_log(reuleaux.so3_exp(s[:3])), s[:3], atol=1e-9, rtol=0)
        T = reuleaux.se3_exp(s)
        assert np.allclose(reuleaux.se3_exp(reuleaux.se3_log(T)), T, atol=1e-12, rtol=0)


def test_adjoint_conjugates_twists():
    for _ in range(100):
        T, s = reuleaux.se3_exp(random_twist()), random_twist()
        moved = T @ hat(s) @ np.linalg.inv(T)
        expected = np.r_[moved[2, 1], moved[0, 2], moved[1, 0], moved[:3, 3]]
        assert np.allclose(reuleaux.adjoint(T) @ s, expected, atol=1e-12)


def test_dexp_against_finite_differences():
    h = 1e-6
    for _ in range(50):
        s = random_twist(3.0)
        J = np.empty((6, 6))
        for i in range(6):
            e = np.zeros(6)
            e[i] = h
            # exp(s + δ) exp(s)⁻¹ = exp(dexp(s) δ + O(δ²)): central differences of its log.
            plus = reuleaux.se3_log(reuleaux.se3_exp(s + e) @ np.linalg.inv(reuleaux.se3_exp(s)))
            minus = reuleaux.se3_log(reuleaux.se3_exp(s - e) @ np.linalg.inv(reuleaux.se3_exp(s)))
            J[:, i] = (plus - minus) / (2 * h)
        assert np.allclose(reuleaux.dexp(s), J, atol=1e-7)
        assert np.allclose(reuleaux.dexp_inverse(s) @ reuleaux.dexp(s), np.eye(6), atol=1e-10)


def test_lie_functions_reject_bad_shapes():
    with pytest.raises(ValueError, match=r"\(6,\)"):
        reuleaux.se3_exp(np.zeros(5))
    with pytest.raises(ValueError, match=r"\(4, 4\)"):
        reuleaux.se3_log(np.eye(3))
    with pytest.raises(ValueError, match="finite"):
        reuleaux.so3_exp(np.array([np.nan, 0, 0]))


# ---- the pipeline ----

def cli_json(*args):
    return json.loads(subprocess.run([BIN, "analyze", "--json", *args], check=True, capture_output=True, text=True).stdout)


def without_timing(r):
    return {k: v for k, v in r.items() if k != "timing_ms"}


@pytest.mark.parametrize("name", ["generated/thread.obj", "generated/torus_noisy.pcd", "generated/box.off",
                                  "generated/plane_points.ply", "third_party/trimesh/models/capsule.obj"])
def test_analyze_is_the_cli_json(name):
    path = os.path.join(SOURCE, "meshes", name)
    if not os.path.exists(path):
        pytest.skip(path + " is not bundled")
    assert without_timing(reuleaux.analyze(path)) == without_timing(cli_json(path))
    assert without_timing(reuleaux.analyze(path, tolerance=0.05, patches=True)) == \
        without_timing(cli_json(path, "--tolerance", "0.05", "--patches"))


def test_analyze_reads_step_exactly_with_the_cli_options():
    path = os.path.join(SOURCE, "meshes", "cad", "thread.step")
    r = reuleaux.analyze(path, no_group=True)
    assert without_timing(r) == without_timing(cli_json(path, "--no-group"))
    assert r["symmetry"]["class"] == "helical" and abs(r["symmetry"]["pitch"] - 2) < 1e-9  # built with pitch 2 mm
    inches = reuleaux.analyze(path, no_group=True, unit="in", deflection=0.05)
    assert inches["input"]["unit"] == "in"
    assert abs(inches["symmetry"]["pitch"] - 2 / 25.4) < 1e-9
    with pytest.raises(ValueError):
        reuleaux.analyze(path, unit="furlong")


def sphere(n, noise=0.0):
    p = rng.normal(size=(n, 3))
    p /= np.linalg.norm(p, axis=1)[:, None]
    return p * 2 + [1, -2, 3] + rng.normal(scale=noise, size=(n, 3)), p


def tube(n):
    t, z = rng.uniform(0, 2 * np.pi, n), rng.uniform(-1, 1, n)
    return np.c_[np.cos(t), np.sin(t), z], np.c_[np.cos(t), np.sin(t), 0 * t]


def helicoid(n, c=0.15):
    """x = u cos t, y = u sin t, z = c t: a screw surface of pitch 2πc; normals analytic."""
    u, t = rng.uniform(0.3, 1.0, n), rng.uniform(0, 4 * np.pi, n)
    p = np.c_[u * np.cos(t), u * np.sin(t), c * t]
    du, dt = np.c_[np.cos(t), np.sin(t), 0 * t], np.c_[-u * np.sin(t), u * np.cos(t), c + 0 * t]
    nrm = np.cross(du, dt)
    return p, nrm / np.linalg.norm(nrm, axis=1)[:, None]


@pytest.mark.parametrize("given", [True, False])
def test_analyze_points_on_analytic_surfaces(given):
    p, n = sphere(20000)
    r = reuleaux.analyze_points(p, n if given else None)
    assert r["symmetry"]["class"] == "spherical"
    assert np.allclose(r["symmetry"]["center"], [1, -2, 3], atol=0.01)
    p, n = tube(20000)
    r = reuleaux.analyze_points(p, n if given else None)
    assert r["symmetry"]["class"] == "cylindrical"
    assert abs(abs(r["symmetry"]["axis"]["direction"][2]) - 1) < 1e-3
    p, n = helicoid(20000)
    r = reuleaux.analyze_points(p, n if given else None)
    assert r["symmetry"]["class"] == "helical"
    assert abs(abs(r["symmetry"]["pitch"]) - 2 * np.pi * 0.15) < 0.01 * 2 * np.pi * 0.15
    assert r["input"]["normals"] == ("given" if given else "estimated")
    if not given:  # the noise model is stated, and a depth camera's is the one asked for
        assert r["input"]["noise"]["model"] == "independent"
        d = reuleaux.analyze_points(p, viewpoint=(0, 0, 10))
        assert d["input"]["noise"]["model"] == "depth camera"
        assert d["input"]["noise"]["viewpoint"] == [0, 0, 10]


def test_analyze_mesh_is_the_file_analysis():
    # An icosahedron-free check: the bundled OFF box read here by hand, analysed from arrays.
    path = os.path.join(SOURCE, "meshes", "generated", "box.off")
    lines = [l.split() for l in open(path) if l.strip() and not l.startswith("#")]
    nv, nf = int(lines[1][0]), int(lines[1][1])
    v = np.array(lines[2:2 + nv], dtype=float)
    f = np.array([l[1:4] for l in lines[2 + nv:2 + nv + nf]], dtype=np.int64)
    r, cli = reuleaux.analyze_mesh(v, f), cli_json(path)
    assert r["symmetry"] == cli["symmetry"]
    assert np.allclose(r["spectrum"], cli["spectrum"], atol=1e-12)


def test_bad_arrays_raise_clean_errors():
    good = sphere(100)[0]
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        reuleaux.analyze_points(np.zeros((10, 2)))
    with pytest.raises(ValueError, match="empty"):
        reuleaux.analyze_points(np.zeros((0, 3)))
    bad = good.copy()
    bad[7, 1] = np.nan
    with pytest.raises(ValueError, match="row 7"):
        reuleaux.analyze_points(bad)
    with pytest.raises(ValueError, match="normals"):
        reuleaux.analyze_points(good, np.ones((99, 3)))
    with pytest.raises(ValueError, match="vertex 9"):
        reuleaux.analyze_mesh(np.zeros((3, 3)), np.array([[0, 1, 9]]))
    with pytest.raises(TypeError, match="unexpected option 'tolerence'"):
        reuleaux.analyze_points(good, tolerence=0.1)
    with pytest.raises(ValueError, match="normals: expected 'auto'"):
        reuleaux.analyze(os.path.join(SOURCE, "meshes", "generated", "box.off"), normals="guess")
    with pytest.raises(ValueError, match="sensor: expected 'auto', 'depth' or 'independent'"):
        reuleaux.analyze_points(good, sensor="kinect")
    with pytest.raises(ValueError, match="viewpoint: expected"):
        reuleaux.analyze_points(good, viewpoint=(0, 1))
    with pytest.raises(ValueError, match="tolerance"):
        reuleaux.analyze_points(good, tolerance=-1)
    with pytest.raises(RuntimeError, match="no such file"):
        reuleaux.analyze("/nonexistent/part.stl")
    with pytest.raises(RuntimeError):  # every point identical: the loader's own message
        reuleaux.analyze_points(np.ones((50, 3)))


def test_analyses_run_in_parallel_threads():
    # The GIL is released during the analysis: threads finish with the same answers.
    p, n = tube(20000)
    results = [None] * 4

    def work(i):
        results[i] = reuleaux.analyze_points(p, n)["symmetry"]["class"]

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    [t.start() for t in threads]
    [t.join() for t in threads]
    assert results == ["cylindrical"] * 4


# ---- chains ----

def test_chain_fk_and_jacobian_against_the_cli():
    urdf = os.path.join(SOURCE, "tests", "data", "ur5.urdf")
    chain = reuleaux.Chain.from_urdf(urdf)
    assert chain.dof == 6
    for _ in range(5):
        q = rng.uniform(-3, 3, 6)
        cli = json.loads(subprocess.run([BIN, "fk", urdf, "--q", ",".join("%.17g" % x for x in q), "--json"], check=True,
                                        capture_output=True, text=True).stdout)
        assert np.allclose(chain.fk(q), np.array(cli["pose"]), atol=1e-12)
        assert np.allclose(chain.jacobian(q), np.array(cli["jacobian_space"]), atol=1e-12)


def test_chain_ik_reaches_poses_it_can_reach():
    chain = reuleaux.Chain.from_urdf(os.path.join(SOURCE, "tests", "data", "iiwa14.urdf"))
    for _ in range(10):
        q = rng.uniform(-1.5, 1.5, chain.dof)
        goal = chain.fk(q)
        r = chain.ik(goal)
        assert r["success"]
        assert np.allclose(chain.fk(r["q"]), goal, atol=1e-4)
    with pytest.raises(ValueError, match=r"\(7,\)"):
        chain.fk(np.zeros(6))
    with pytest.raises(RuntimeError):
        reuleaux.Chain.from_urdf("/nonexistent.urdf")


# ---- grasps and joints: the CLI's objects ----

def cli(*args):
    return json.loads(subprocess.run([BIN, *args], capture_output=True, text=True).stdout)


def test_grasp_is_the_cli_json():
    box = os.path.join(SOURCE, "meshes", "generated", "box.off")
    r = reuleaux.grasp(box, fingers=7, refine=False)
    assert r == cli("grasp", box, "--json", "--no-refine")
    assert r["found"] and len(r["contacts"]) == 7 and r["epsilon"] > 0
    # The same box from arrays.
    lines = [l.split() for l in open(box) if l.strip() and not l.startswith("#")]
    nv, nf = int(lines[1][0]), int(lines[1][1])
    v, f = np.array(lines[2:2 + nv], dtype=float), np.array([l[1:4] for l in lines[2 + nv:2 + nv + nf]], dtype=np.int64)
    assert reuleaux.grasp((v, f), refine=False)["epsilon"] == pytest.approx(r["epsilon"], rel=1e-9)
    # A surface of revolution has no grasp: the motion that escapes is named.
    cyl = os.path.join(SOURCE, "meshes", "generated", "capped_cylinder.obj")
    r = reuleaux.grasp(cyl, refine=False)
    assert not r["found"] and len(r["defeating_twist"]) == 6
    with pytest.raises(ValueError, match="fingers"):
        reuleaux.grasp(box, fingers=3)
    with pytest.raises(TypeError, match="unexpected"):
        reuleaux.grasp(box, finger_count=7)
    with pytest.raises(RuntimeError, match="point cloud"):
        reuleaux.grasp(os.path.join(SOURCE, "meshes", "generated", "box_noisy.pcd"))


def test_joints_is_the_cli_json():
    stacked = os.path.join(SOURCE, "tests", "data", "stacked_boxes.3mf")
    r = reuleaux.joints([stacked])
    assert r == cli("joints", stacked, "--json")
    assert r["joints"] and r["joints"][0]["class"] == "planar"
    with pytest.raises(RuntimeError, match="two parts"):
        reuleaux.joints([os.path.join(SOURCE, "meshes", "generated", "box.off")])


# ---- arguments as a user writes them (issue #38) ----

def untimed(x):
    """A result without its timings (keys timing_ms, *_ms), which differ from run to run."""
    if isinstance(x, dict):
        return {k: untimed(v) for k, v in x.items() if k != "timing_ms" and not k.endswith("_ms")}
    if isinstance(x, list):
        return [untimed(v) for v in x]
    return x


def cube(offset=(0.0, 0.0, 0.0), size=1.0):
    """A closed cube's vertices and outward-wound faces, built here."""
    v = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=float) * size + np.asarray(offset)
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    return v, np.array([t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))], dtype=np.int64)


def sphere_points(n=3000):
    p = rng.normal(size=(n, 3))
    return p / np.linalg.norm(p, axis=1)[:, None]


def test_arguments_as_a_user_writes_them():
    p = sphere_points()
    # The documented normals mode as the second argument, not an array.
    assert untimed(reuleaux.analyze_points(p, normals="estimate")) == untimed(reuleaux.analyze_points(p))
    assert reuleaux.analyze_points(p, "estimate")["symmetry"]["class"] == "spherical"
    with pytest.raises(ValueError, match="normals: expected an \\(N, 3\\) array, None, or one of"):
        reuleaux.analyze_points(p, normals="estimated")
    # grasp(V, F) as analyze_mesh takes them; grasp(path, 8) is eight fingers.
    v, f = cube()
    by_pair = reuleaux.grasp((v, f), refine=False)
    assert untimed(reuleaux.grasp(v, f, refine=False)) == untimed(by_pair) and by_pair["found"]
    box = os.path.join(SOURCE, "meshes", "generated", "box.off")
    assert len(reuleaux.grasp(box, 8, refine=False)["contacts"]) == 8
    # joints of arrays: a cube standing on another touches it over a face, a planar pair.
    r = reuleaux.joints([cube(), cube((0.25, 0.25, 1.0), 0.5)])
    assert [j["class"] for j in r["joints"]] == ["planar"]
    assert [p["file"] for p in r["parts"]] == ["parts[0]", "parts[1]"]
    with pytest.raises(TypeError, match="one path"):
        reuleaux.joints(box)
    with pytest.raises(TypeError, match=r"parts\[1\]: expected a file path, a \(vertices, faces\) pair"):
        reuleaux.joints([box, 42])
    # analyze of several files is a list of results, in order; an array is not a path.
    cyl = os.path.join(SOURCE, "meshes", "generated", "capped_cylinder.obj")
    assert untimed(reuleaux.analyze([box, cyl])) == untimed([reuleaux.analyze(box), reuleaux.analyze(cyl)])
    with pytest.raises(TypeError, match="analyze_points"):
        reuleaux.analyze(p)
    with pytest.raises(RuntimeError, match="nowhere.stl: no such file"):
        reuleaux.analyze([box, "nowhere.stl"])


def test_option_ranges_are_the_programs_in_python_words():
    box = os.path.join(SOURCE, "meshes", "generated", "box.off")
    with pytest.raises(ValueError, match=r"min_patch_area: expected a fraction of the area in \[0, 0.5\]"):
        reuleaux.analyze(box, min_patch_area=2.0)
    with pytest.raises(ValueError, match=r"max_deviation: expected a fraction of the diameter"):
        reuleaux.symmetries(box, max_deviation=-1)
    for flag, value in (("--min-patch-area", "2.0"), ("--max-deviation", "-1")):  # the program refuses them too
        assert subprocess.run([BIN, "analyze", box, flag, value], capture_output=True).returncode != 0
    with pytest.raises(RuntimeError, match=r"\(argument max_elements\)"):
        reuleaux.analyze(box, max_elements=10)


def test_lie_functions_refuse_what_is_not_a_rigid_motion():
    for bad in (2 * np.eye(4), np.diag([1.0, 1.0, 1.0, 2.0])):
        with pytest.raises(ValueError, match="T: "):
            reuleaux.se3_log(bad)
        with pytest.raises(ValueError, match="T: "):
            reuleaux.adjoint(bad)
    shear = np.eye(3)
    shear[0, 1] = 0.1
    with pytest.raises(ValueError, match="R: not a rotation"):
        reuleaux.so3_log(shear)
    with pytest.raises(ValueError, match="determinant"):
        reuleaux.so3_log(np.diag([1.0, 1.0, -1.0]))  # a reflection
    # Rotations off orthonormal by rounding only are still taken.
    R = scipy.linalg.expm(hat(np.r_[0.3, -0.2, 0.5, 0, 0, 0]))[:3, :3] + 1e-9
    assert np.allclose(reuleaux.so3_exp(reuleaux.so3_log(R)), R, atol=1e-8)


def test_version_is_the_programs():
    out = subprocess.run([BIN, "--version"], capture_output=True, text=True).stdout.split()
    assert reuleaux.__version__ == out[-1] and reuleaux.__version__.count(".") == 2


def test_results_are_dicts_with_numpy_attributes():
    cyl = os.path.join(SOURCE, "meshes", "generated", "capped_cylinder.obj")
    r = reuleaux.analyze(cyl)
    assert untimed(r) == untimed(cli("analyze", cyl, "--json"))  # still the CLI's object, key for key
    d = r.symmetry.axis.direction
    assert isinstance(d, np.ndarray) and d.shape == (3,)
    assert np.array_equal(d, np.array(r["symmetry"]["axis"]["direction"]))
    assert isinstance(r["symmetry"]["axis"]["direction"], list)
    assert r.symmetry.twists.shape == (1, 6)
    # The axis twist (ω, v) has v = u × ω for its axis point u (the convention, checked here).
    w, v = r.symmetry.twists[0, :3], r.symmetry.twists[0, 3:]
    assert np.allclose(v, np.cross(r.symmetry.axis.point, w), atol=1e-6 * np.linalg.norm(v))
    assert r.spectrum.shape == (6,) and np.all(np.diff(r.spectrum) >= 0)
    assert r.symmetry["class"] == "revolute" and r.ok is True and isinstance(r.file, str)
    assert json.loads(json.dumps(r)) == r
    with pytest.raises(AttributeError, match="no 'axes'"):
        r.symmetry.axes


def test_symmetries_visibility_and_bop_are_the_cli_json(tmp_path):
    cyl = os.path.join(SOURCE, "meshes", "generated", "capped_cylinder.obj")
    box = os.path.join(SOURCE, "meshes", "generated", "box.off")
    assert untimed(reuleaux.symmetries(cyl)) == untimed(cli("symmetries", cyl, "--json"))
    assert untimed(reuleaux.symmetries(box, max_deviation=0.01)) == untimed(cli("symmetries", box, "--json", "--max-deviation", "0.01"))
    v = untimed(reuleaux.visibility(box, views=[(0, 0, 5)]))
    assert v == untimed(cli("visibility", box, "--view", "0,0,5", "--json"))
    assert v == untimed(reuleaux.visibility(box, views=[np.array([0.0, 0.0, 5.0])]))
    planned = untimed(reuleaux.visibility(cyl, plan=2, candidates=40))
    assert planned == untimed(cli("visibility", cyl, "--plan", "2", "--candidates", "40", "--json"))
    with pytest.raises(RuntimeError, match="give views"):
        reuleaux.visibility(box)
    with pytest.raises(ValueError, match=r"views\[0\]: expected \(x, y, z\)"):
        reuleaux.visibility(box, views=[(0, 5)])
    models = tmp_path / "models"
    models.mkdir()
    for i, name in ((1, "capped_cylinder.obj"), (2, "box.off")):
        src = os.path.join(SOURCE, "meshes", "generated", name)
        (models / f"obj_{i:06d}{os.path.splitext(name)[1]}").write_bytes(open(src, "rb").read())
    out = tmp_path / "models_info.json"
    subprocess.run([BIN, "bop", str(models), "--out", str(out), "--quiet"], check=True)
    assert untimed(reuleaux.bop(models)) == untimed(json.load(open(out)))
    assert untimed(reuleaux.bop(box)) == untimed(json.load(open(out))["2"])


def test_grasp_exclude_box_and_given_contacts(tmp_path):
    box = os.path.join(SOURCE, "meshes", "generated", "box.off")
    lines = [l.split() for l in open(box) if l.strip() and not l.startswith("#")]
    nv = int(lines[1][0])
    v = np.array(lines[2:2 + nv], dtype=float)
    top = v[:, 2].max()
    lo, hi = v.min(0) - 1, v.max(0) + 1
    r = reuleaux.grasp(box, refine=False, exclude_box=[lo[0], lo[1], top - 1e-6, hi[0], hi[1], hi[2]])
    assert r["found"] and all(c["point"][2] < top - 1e-9 for c in r["contacts"])
    assert untimed(r) == untimed(cli("grasp", box, "--json", "--no-refine", "--exclude-box", ",".join(map(repr, [lo[0], lo[1], top - 1e-6, hi[0], hi[1], hi[2]]))))
    # Rating given contacts: the same as the program's --contacts on the same fingers.
    given = np.array([c["point"] + c["normal"] for c in r["contacts"]])
    path = tmp_path / "fingers.txt"
    path.write_text("\n".join(" ".join(repr(x) for x in row) for row in given) + "\n")
    rated = reuleaux.grasp(box, contacts=given)
    assert untimed(rated) == untimed(cli("grasp", box, "--json", "--contacts", str(path)))
    assert rated["epsilon"] > 0
    with pytest.raises(ValueError, match=r"contacts: expected an array of shape \(K, 6\)"):
        reuleaux.grasp(box, contacts=given[:, :3])
    with pytest.raises(TypeError, match="grasp options: fingers"):
        reuleaux._reuleaux.grasp(box, {"exclude_boxes": 1}, {})


def test_chain_names_limits_and_ik_methods():
    import xml.etree.ElementTree as ET
    urdf = os.path.join(SOURCE, "tests", "data", "ur5.urdf")
    chain = reuleaux.Chain.from_urdf(urdf)
    moving = [j for j in ET.parse(urdf).getroot().iter("joint") if j.get("type") != "fixed"]
    assert chain.joint_names == [j.get("name") for j in moving]
    for (lo, hi), j in zip(chain.limits, moving):
        lim = j.find("limit")
        if j.get("type") == "continuous" or lim is None:
            assert lo == -np.inf and hi == np.inf
        else:
            assert (lo, hi) == (float(lim.get("lower")), float(lim.get("upper")))
    assert chain.limits.shape == (6, 2) and chain.screws.shape == (6, 6)
    assert np.allclose(chain.fk(np.zeros(6)), chain.home)
    assert repr(chain).startswith("<reuleaux.Chain, 6 joints: " + chain.joint_names[0])
    q = np.array([0.3, -1.0, 1.2, -0.4, 0.8, 0.2])
    goal = chain.fk(q)
    for method in ("newton", "ode", "ipopt"):
        r = chain.ik(goal, seed=q + 0.05, method=method)
        assert r["success"] and np.allclose(chain.fk(r["q"]), goal, atol=1e-4), method
    with pytest.raises(ValueError, match="method: expected 'newton', 'ode' or 'ipopt'"):
        chain.ik(goal, method="jacobian")
    with pytest.raises(ValueError, match="pose: "):
        chain.ik(2 * goal)


def test_type_stubs_cover_the_package():
    import ast
    stub = os.path.join(os.path.dirname(reuleaux.__file__), "__init__.pyi")
    assert os.path.exists(os.path.join(os.path.dirname(reuleaux.__file__), "py.typed"))
    tree = ast.parse(open(stub).read())
    declared = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    declared |= {t.id for n in tree.body if isinstance(n, (ast.AnnAssign, ast.Assign)) for t in ([n.target] if isinstance(n, ast.AnnAssign) else n.targets) if isinstance(t, ast.Name)}
    assert set(reuleaux.__all__) <= declared
    chain_stub = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Chain")
    members = {n.name for n in chain_stub.body if isinstance(n, ast.FunctionDef)}
    public = {m for m in dir(reuleaux.Chain) if not m.startswith("_")}
    assert public <= members
