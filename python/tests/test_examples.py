"""The examples/ scripts, run as a user runs them: what they print, and the figures they draw."""
import os
import pathlib
import subprocess
import sys

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples"


def run_example(name, directory):
    done = subprocess.run([sys.executable, str(EXAMPLES / name)], cwd=directory, capture_output=True, text=True,
                          env=os.environ | {"MPLBACKEND": "Agg"})
    assert done.returncode == 0, done.stderr
    return done.stdout.splitlines()


def png_size(path):
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def test_seed_headlines(tmp_path):
    lines = run_example("seed_headlines.py", tmp_path)
    assert lines[0] == "8521 of 30000 configurations complete 2 strides"
    # find_fixed_points' table in the README: one gait at 839 J, three at 812 J, none stable.
    assert len(lines) == 5 and all("unstable" in line for line in lines[1:])
    assert "y* = 0.9944123309 m" in lines[1] and "|lambda| = 1.11798" in lines[1]
    assert [line.split("y* = ")[1][:12] for line in lines[2:]] == ["0.9557163471", "0.9612698936", "0.9625440835"]
    assert png_size(tmp_path / "survivors.png") == (460, 345)  # matplotlib's 6.4 x 4.8 inches at 72 dpi


def test_walk_forces(tmp_path):
    lines = run_example("walk_forces.py", tmp_path)
    assert lines[0].startswith("flight after 23 steps, 22 strides")
    assert len(lines) == 1 + 22 and lines[1].startswith("  VLO  1: y = 0.993945 m")
    assert png_size(tmp_path / "walk_forces.png") == (460, 345)
