"""`reuleaux batch --db` at scale, checked from outside the program: Python's own sqlite3 and
hashlib, PostgreSQL's psql, and a plain `batch --out` run as the reference for every object.

Three shards write one store at once; one is killed with SIGKILL while a file hangs, then resumed.
Afterwards every file must be in the store exactly once, with its content hash, size and time, and
with the same JSON the plain run gives. Copies, renames and moves must be found by content.
"""
import hashlib
import json
import os
import re
import shutil
import signal
import sqlite3
import subprocess
import time
from pathlib import Path

import pytest

BIN = os.environ["REULEAUX_BIN"]
SOURCE = Path(os.environ["REULEAUX_SOURCE_DIR"])
PARTS = SOURCE / "meshes" / "generated"
SUPPORTED = {".off", ".obj", ".stl", ".ply", ".pcd", ".xyz", ".pwn", ".gltf", ".glb", ".3mf", ".dae"}


def shard_of(path: str, count: int) -> int:
    """The split the program promises: the first 8 bytes of SHA-256 of the path, modulo N."""
    return int(hashlib.sha256(os.fsencode(path)).hexdigest()[:16], 16) % count


def files_under(folder: Path):
    return sorted(str(p) for p in folder.rglob("*") if p.is_file() and p.suffix.lower() in SUPPORTED)


def without_timing(obj):
    obj = dict(obj)
    obj.pop("timing_ms", None)
    return obj


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """Every bundled part analysed by a plain batch into JSON lines, by its file name."""
    out = tmp_path_factory.mktemp("reference") / "ref.jsonl"
    # One job, as the shards below run: each worker then has the same number of threads.
    subprocess.run([BIN, "batch", str(PARTS), "--out", str(out), "--quiet", "--jobs", "1"], check=False, capture_output=True)
    ref = {}
    for line in out.read_text().splitlines():
        obj = json.loads(line)
        ref[Path(obj["file"]).name] = without_timing(obj)
    assert len(ref) == len(files_under(PARTS)) > 20
    return ref


def corpus(tmp_path: Path) -> Path:
    parts = tmp_path / "parts"
    shutil.copytree(PARTS, parts)
    return parts


def start_shard(parts, db, shard, count, env=None, jobs=1):
    return subprocess.Popen([BIN, "batch", str(parts), "--db", db, "--shard", f"{shard}/{count}", "--jobs", str(jobs), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env={**os.environ, **(env or {})},
                            start_new_session=True)


def run_three_shards_one_killed(parts: Path, db: str, count_rows):
    """Two shards run through; the largest (the split hashes paths, which hold the temporary folder's
    name, so which one is largest varies) hangs on a file in the middle of its list and is killed (the
    batch process alone, with SIGKILL) once it has stored everything before that file."""
    files = files_under(parts)
    killed = max(range(3), key=lambda s: sum(shard_of(f, 3) == s for f in files))
    mine = [f for f in files if shard_of(f, 3) == killed]
    assert len(mine) >= 6
    victim = mine[len(mine) // 2]
    others = [start_shard(parts, db, s, 3) for s in range(3) if s != killed]
    hung = start_shard(parts, db, killed, 3, env={"REULEAUX_FAULT_INJECTION": "hang:" + Path(victim).name})
    deadline = time.time() + 300
    while count_rows(mine) < len(mine) // 2:
        assert hung.poll() is None, hung.stderr.read()
        assert time.time() < deadline, "the killed shard did not reach the hanging file"
        time.sleep(0.1)
    time.sleep(0.5)  # it is in the hanging file now
    assert hung.poll() is None
    os.kill(hung.pid, signal.SIGKILL)
    hung.wait()
    # Its worker, stuck in the file, must die with it (nothing left in its process group).
    for _ in range(100):
        try:
            os.killpg(hung.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.05)
    else:
        pytest.fail("the killed batch left its worker running")
    assert count_rows(mine) == len(mine) // 2, "a file after the hanging one was stored"
    for p in others:
        _, err = p.communicate(timeout=600)
        assert p.returncode == 0, err
    resumed = start_shard(parts, db, killed, 3)
    _, err = resumed.communicate(timeout=600)
    assert resumed.returncode == 0, err
    assert f"{len(mine) - len(mine) // 2} analysed now, {len(mine) // 2} already in the store" in err, err
    return files


def check_rows(rows, files, reference):
    """rows: (file, sha256, size, mtime, json text) from the store, read by another client."""
    by_file = {}
    for file, sha, size, mtime, text in rows:
        assert file not in by_file, f"{file} twice"
        by_file[file] = (sha, size, mtime, json.loads(text))
    assert sorted(by_file) == files
    for file, (sha, size, mtime, obj) in by_file.items():
        data = Path(file).read_bytes()
        assert sha == hashlib.sha256(data).hexdigest()
        st = os.stat(file)
        assert (int(size), int(mtime)) == (st.st_size, int(st.st_mtime))
        assert obj["file"] == file and obj["file_size"] == st.st_size
        expected = dict(reference[Path(file).name])
        expected.update(file=file, file_size=st.st_size, file_mtime=int(st.st_mtime))
        assert without_timing(obj) == expected, file


def sqlite_rows(db):
    with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as c:
        return c.execute("select file, sha256, size, mtime, json from results").fetchall()


def test_three_shards_into_one_sqlite_store_one_killed_and_resumed(tmp_path, reference):
    parts = corpus(tmp_path)
    db = str(tmp_path / "results.sqlite")

    def count_rows(paths):
        if not Path(db).exists():
            return 0
        try:
            with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=30) as c:
                stored = {r[0] for r in c.execute("select file from results")}
        except sqlite3.OperationalError:  # the table is not there yet
            return 0
        return len(stored & set(paths))

    files = run_three_shards_one_killed(parts, db, count_rows)
    check_rows(sqlite_rows(db), files, reference)
    with sqlite3.connect(db) as c:
        assert c.execute("pragma journal_mode").fetchone()[0] == "wal"
        assert c.execute("select count(*) from results where json_valid(json) and schema = 'reuleaux/analysis-1'").fetchone()[0] == len(files)

    # The store and the JSON lines are interchangeable: export gives the stored objects, and a
    # store merged back from that export holds the same rows.
    exported = subprocess.run([BIN, "export", db, "--jsonl"], check=True, capture_output=True, text=True).stdout.splitlines()
    assert sorted(json.loads(l)["file"] for l in exported) == files
    stored = {r[0]: json.loads(r[4]) for r in sqlite_rows(db)}
    assert all(json.loads(l) == stored[json.loads(l)["file"]] for l in exported)
    (tmp_path / "all.jsonl").write_text("\n".join(exported) + "\n")
    subprocess.run([BIN, "merge", str(tmp_path / "again.sqlite"), str(tmp_path / "all.jsonl")], check=True, capture_output=True)
    assert sorted(r[:4] for r in sqlite_rows(tmp_path / "again.sqlite")) == sorted(r[:4] for r in sqlite_rows(db))

    # query: the condition's rows, in each format, against SQLite's own answer.
    where = "class = 'helical' or margin < 0.01"
    with sqlite3.connect(db) as c:
        want = sorted(r[0] for r in c.execute(f"select file from results where {where}"))
    assert want
    as_json = json.loads(subprocess.run([BIN, "query", db, "--where", where, "--json"], check=True, capture_output=True, text=True).stdout)
    assert sorted(o["file"] for o in as_json) == want
    as_csv = subprocess.run([BIN, "query", db, "--where", where, "--csv"], check=True, capture_output=True, text=True).stdout.splitlines()
    assert as_csv[0].startswith("file,ok,class") and sorted(l.split(",")[0] for l in as_csv[1:]) == want
    bad = subprocess.run([BIN, "query", db, "--where", "1) order by file; drop table results; select * from results where (1"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "one condition" in bad.stderr
    assert len(sqlite_rows(db)) == len(files)


def test_copies_moves_and_renames_are_found_by_content(tmp_path):
    parts = tmp_path / "parts"
    parts.mkdir()
    box = PARTS / "box.off"
    for name in ("a.off", "b.off", "c.off"):
        shutil.copy(box, parts / name)
    odd = os.path.join(os.fsencode(parts), b"caf\xe9.off")  # Latin-1, not UTF-8
    shutil.copy(box, odd)
    shutil.copy(PARTS / "thread.obj", parts / "thread.obj")
    db = str(tmp_path / "results.sqlite")
    first = subprocess.run([BIN, "batch", str(parts), "--db", db], capture_output=True, text=True)
    assert first.returncode == 0, first.stderr
    assert "2 analysed now, 0 already in the store, 0 found there by content, 3 copies" in first.stderr
    rows = {Path(r[0]).name: json.loads(r[4]) for r in sqlite_rows(db)}
    assert sorted(rows) == ["a.off", "b.off", "c.off", "caf\ufffd.off", "thread.obj"]
    # The name that is not UTF-8 is kept exactly, percent-encoded, in the column and the object.
    with sqlite3.connect(db) as c:
        (file_bytes,) = c.execute("select file_bytes from results where file_bytes != ''").fetchone()
    assert file_bytes.endswith("caf%E9.off") and rows["caf\ufffd.off"]["file_bytes"] == file_bytes
    # One analysis of the box, filed three times: the copies carry its very timing.
    assert rows["a.off"]["timing_ms"] == rows["b.off"]["timing_ms"] == rows["c.off"]["timing_ms"]
    assert rows["b.off"]["file"] == str(parts / "b.off")

    os.rename(parts / "thread.obj", parts / "moved.obj")
    (parts / "sub").mkdir()
    shutil.copy(box, parts / "sub" / "late_copy.off")
    again = subprocess.run([BIN, "batch", str(parts), "--db", db], capture_output=True, text=True)
    assert again.returncode == 0, again.stderr
    assert "0 analysed now, 4 already in the store, 2 found there by content" in again.stderr
    rows = {Path(r[0]).name: json.loads(r[4]) for r in sqlite_rows(db)}
    assert rows["moved.obj"]["symmetry"] == rows["thread.obj"]["symmetry"]
    assert rows["late_copy.off"]["file"] == str(parts / "sub" / "late_copy.off")

    # A changed file is analysed again, under its own name.
    with open(parts / "c.off", "a") as f:
        f.write("\n# edited\n")
    third = subprocess.run([BIN, "batch", str(parts), "--db", db], capture_output=True, text=True)
    assert "1 analysed now" in third.stderr, third.stderr
    with sqlite3.connect(db) as c:
        sha = c.execute("select sha256 from results where file like '%/c.off'").fetchone()[0]
    assert sha == hashlib.sha256((parts / "c.off").read_bytes()).hexdigest()


def test_bad_stores_and_shards_are_usage_errors(tmp_path):
    not_a_store = tmp_path / "notes.sqlite"
    not_a_store.write_text("these are not the results\n" * 100)
    for args in (["batch", str(PARTS), "--db", str(not_a_store)], ["query", str(not_a_store)], ["query", str(tmp_path / "missing.sqlite")],
                 ["batch", str(PARTS), "--shard", "4/4", "--db", str(tmp_path / "x.sqlite")], ["batch", str(PARTS), "--shard", "x"],
                 ["export", "postgresql:///nothing?host=/nonexistent&port=1"]):
        r = subprocess.run([BIN, *args], capture_output=True, text=True)
        assert r.returncode == 2, (args, r.stderr)
        assert r.stderr.startswith("reuleaux") and "Traceback" not in r.stderr and len(r.stderr) < 600, r.stderr


def test_postgres_without_its_client_library_is_a_usage_error(tmp_path):
    # libpq is loaded only when a PostgreSQL store is opened: a program whose libpq cannot be
    # loaded still analyses and uses SQLite, and a postgresql:// store gives one clear line.
    env = {**os.environ, "REULEAUX_LIBPQ": str(tmp_path / "libpq-missing.so")}
    r = subprocess.run([BIN, "batch", str(PARTS), "--db", "postgresql:///nothing?host=/nonexistent&port=1"], capture_output=True, text=True, env=env)
    assert r.returncode == 2, r.stderr
    assert "libpq-missing.so" in r.stderr and "could not be loaded" in r.stderr and len(r.stderr) < 600, r.stderr
    db = str(tmp_path / "results.sqlite")
    ok = subprocess.run([BIN, "batch", str(PARTS), "--db", db], capture_output=True, text=True, env=env)
    assert ok.returncode == 0, ok.stderr
    analysed = re.search(r"(\d+) files \((\d+) analysed now", ok.stderr)
    assert analysed and analysed.group(1) == analysed.group(2), ok.stderr
    assert len(sqlite_rows(db)) == int(analysed.group(1)) > 0
    # Another file that is not libpq is refused by name, not by a crash.
    env["REULEAUX_LIBPQ"] = "libsqlite3.so.0"
    r = subprocess.run([BIN, "export", "postgresql:///nothing?host=/nonexistent&port=1"], capture_output=True, text=True, env=env)
    assert r.returncode == 2 and "not a PostgreSQL client library" in r.stderr, r.stderr


# --- PostgreSQL, when a server can be started here (scripts/setup.sh --test installs it) --------

def pg_server_available():
    return any(Path("/usr/lib/postgresql").glob("*/bin/pg_ctl"))


@pytest.fixture
def postgres(tmp_path):
    if not pg_server_available():
        pytest.skip("no PostgreSQL server installed")
    folder = Path("/tmp") / f"reuleaux_pg_{os.getpid()}"  # a socket path must stay under 108 bytes
    shutil.rmtree(folder, ignore_errors=True)
    env = {**os.environ, "PG_THROWAWAY_PORT": str(40000 + os.getpid() % 20000)}
    uri = subprocess.run(["bash", str(SOURCE / "scripts" / "pg_throwaway.sh"), "start", str(folder)], check=True, capture_output=True,
                         text=True, env=env).stdout.strip()
    yield uri
    subprocess.run(["bash", str(SOURCE / "scripts" / "pg_throwaway.sh"), "stop", str(folder)], env=env, capture_output=True)
    shutil.rmtree(folder, ignore_errors=True)


def psql(uri, sql):
    return subprocess.run(["psql", uri, "-At", "-v", "ON_ERROR_STOP=1", "-c", sql], check=True, capture_output=True, text=True).stdout


def test_three_shards_into_one_postgresql_database_one_killed_and_resumed(tmp_path, reference, postgres):
    parts = corpus(tmp_path)

    def count_rows(paths):
        try:
            stored = set(psql(postgres, "select file from results").split("\n"))
        except subprocess.CalledProcessError:
            return 0
        return len(stored & set(paths))

    files = run_three_shards_one_killed(parts, postgres, count_rows)
    lines = psql(postgres, "select json_build_array(file, sha256, size, mtime, json) from results").splitlines()
    check_rows([json.loads(l) for l in lines], files, reference)
    # The PostgreSQL store answers the same condition as SQLite would, and exports the same lines.
    helical = psql(postgres, "select count(*) from results where class = 'helical' and ok").strip()
    q = subprocess.run([BIN, "query", postgres, "--where", "class = 'helical' and ok", "--json"], check=True, capture_output=True, text=True)
    assert len(json.loads(q.stdout)) == int(helical) > 0
    sqlite_copy = tmp_path / "copy.sqlite"
    subprocess.run([BIN, "merge", str(sqlite_copy), postgres], check=True, capture_output=True)
    assert sorted(r[0] for r in sqlite_rows(sqlite_copy)) == files
    bad = subprocess.run([BIN, "query", postgres, "--where", "true; delete from results"], capture_output=True, text=True)
    assert bad.returncode == 2
    assert int(psql(postgres, "select count(*) from results")) == len(files)


def test_batch_and_store_commands_say_what_they_left_out_and_refuse_what_cannot_work(tmp_path):
    """Issue #32, item 6: each of these was silent or misleading."""
    folder = tmp_path / "parts"
    folder.mkdir()
    shutil.copy(PARTS / "box.off", folder / "box.off")
    (folder / "notes.txt").write_text("a readme, not points\n")
    (folder / "more.txt").write_text("1 2 3\n4 5 6\n")
    # .txt files in a folder are left out, and counted.
    r = subprocess.run([BIN, "batch", str(folder)], capture_output=True, text=True)
    assert r.returncode == 0 and "2 .txt files in the folders left out" in r.stderr, r.stderr
    assert len(r.stdout.splitlines()) == 1
    # --resume with nothing to resume from, and --retry-failed without --resume, are usage errors.
    r = subprocess.run([BIN, "batch", str(folder), "--resume"], capture_output=True, text=True)
    assert r.returncode == 2 and "--resume needs --out" in r.stderr, r.stderr
    r = subprocess.run([BIN, "batch", str(folder), "--retry-failed", "--out", str(tmp_path / "o.jsonl")], capture_output=True, text=True)
    assert r.returncode == 2 and "--resume" in r.stderr, r.stderr
    # --shard 1/0 names N, and suggests no array of -1.
    r = subprocess.run([BIN, "batch", str(folder), "--shard", "1/0"], capture_output=True, text=True)
    assert r.returncode == 2 and "number of shards" in r.stderr and "--array" not in r.stderr, r.stderr
    # merge of a file that holds no result: an error, not "0 rows" and success.
    junk = tmp_path / "junk.jsonl"
    junk.write_text("not json\n{\"a\": 1}\n")
    r = subprocess.run([BIN, "merge", str(tmp_path / "m.sqlite"), str(junk)], capture_output=True, text=True)
    assert r.returncode == 1 and "no result object" in r.stderr, r.stderr
    # query with a condition the database refuses: the error alone, no header before it.
    db = tmp_path / "q.sqlite"
    subprocess.run([BIN, "batch", str(folder), "--db", str(db), "--quiet"], check=True, capture_output=True)
    r = subprocess.run([BIN, "query", str(db), "--where", "clas = 'planar'"], capture_output=True, text=True)
    assert r.returncode == 2 and r.stdout == "", (r.stdout, r.stderr)
    r = subprocess.run([BIN, "query", str(db), "--where", "class = 'none'"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.startswith("file "), r.stdout
