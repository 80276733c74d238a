"""Issue #32, item 8: long single-file work shows a progress line on a terminal, and nothing when
standard error is piped or the output is JSON. The terminal is a real pseudo-terminal."""
import os
import pty
import subprocess
from pathlib import Path

BIN = os.environ["REULEAUX_BIN"]
SOURCE = Path(os.environ["REULEAUX_SOURCE_DIR"])
THREAD = str(SOURCE / "meshes" / "generated" / "thread.obj")
BOX = str(SOURCE / "meshes" / "generated" / "box.off")


def stderr_on_a_terminal(*args):
    """Runs the program with its standard error on a pseudo-terminal; returns (status, what the
    terminal got, standard output)."""
    main, sub = pty.openpty()
    p = subprocess.Popen([BIN, *args], stdout=subprocess.PIPE, stderr=sub, stdin=subprocess.DEVNULL)
    os.close(sub)
    seen = b""
    while True:
        try:
            chunk = os.read(main, 4096)
        except OSError:  # the other end closed
            break
        if not chunk:
            break
        seen += chunk
    out = p.stdout.read()
    p.wait()
    os.close(main)
    return p.returncode, seen.decode("utf-8", "replace"), out.decode()


def test_analyze_grasp_and_visibility_draw_their_stages_on_a_terminal_and_clear_them():
    for args, stage in ((["analyze", THREAD], "analysing the surface"),
                        (["grasp", BOX, "--candidates", "300", "--random-sets", "100"], "certifying form closure"),
                        (["visibility", BOX, "--plan", "2", "--candidates", "20"], "ray casting the candidate views")):
        status, terminal, out = stderr_on_a_terminal(*args)
        assert status in (0, 1), (args, terminal)
        assert stage in terminal, (args, terminal)
        assert terminal.endswith("\r\x1b[K"), repr(terminal[-40:])  # the line is erased at the end
        assert "\r" not in out and stage not in out  # standard output has the report only


def test_no_progress_when_piped_or_in_json():
    r = subprocess.run([BIN, "analyze", THREAD], capture_output=True, text=True)
    assert r.returncode == 0 and "analysing" not in r.stderr and "\r" not in r.stderr
    status, terminal, out = stderr_on_a_terminal("analyze", "--json", THREAD)
    assert status == 0 and "analysing" not in terminal
