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
