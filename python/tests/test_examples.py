"""The examples in examples/python run, with a smaller study, and draw their figures."""

from __future__ import annotations

import subprocess
import sys

import pytest

from support import ROOT

EXAMPLES = ROOT / "examples" / "python"


def run(script: str, *args: str, cwd) -> str:
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args],
        capture_output=True, text=True, timeout=900, cwd=cwd,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_fly_and_plot(tmp_path):
    out = run("fly_and_plot.py", "-o", "t.png", cwd=tmp_path)
    assert "apogee" in out
    assert (tmp_path / "t.png").stat().st_size > 10_000


def test_sweep_qe(tmp_path):
    out = run("sweep_qe.py", "--from", "80", "--to", "88", "--step", "2", "-o", "s.png", cwd=tmp_path)
    rows = [l.split() for l in out.splitlines() if l.strip()[:1].isdigit()]
    assert [float(r[0]) for r in rows] == [80, 82, 84, 86, 88]
    downrange = [float(r[1].replace(",", "")) for r in rows]
    # Steeper launchers land closer.
    assert downrange == sorted(downrange, reverse=True)
    assert (tmp_path / "s.png").stat().st_size > 10_000


def test_dispersion_on_a_local_cluster(tmp_path):
    pytest.importorskip("dask.distributed")
    out = run("dispersion_dask.py", "--runs", "2000", "--shards", "4", "-o", "i.png", cwd=tmp_path)
    assert "2,000 runs" in out and "3σ ellipse" in out and "keep-out radius" in out
    assert (tmp_path / "i.png").stat().st_size > 10_000
