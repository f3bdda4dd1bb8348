"""The benchmark scripts run (on tiny sizes; no timing is asserted in tests)."""

import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"


@pytest.mark.parametrize(
    "args",
    [["bench_bounds.py", "--n", "3000", "--lp-sample", "5"], ["bench_symbolic.py"],
     ["bench_exact.py", "--n", "50", "--arcs", "20", "--repeat", "1"],
     ["bench_sim.py", "--arcs", "20", "--seconds", "5"]],
    ids=lambda a: a[0],
)
def test_benchmark_runs_and_agrees(args):
    res = subprocess.run([sys.executable, str(BENCH / args[0]), *args[1:]],
                         capture_output=True, text=True, timeout=600, cwd=BENCH.parent)
    assert res.returncode == 0, res.stderr
    if args[0] == "bench_bounds.py":
        assert "agrees with (c) on the sample: True; with (d) everywhere: True" in res.stdout
    elif args[0] == "bench_symbolic.py":
        assert "(equal: True)" in res.stdout
    elif args[0] == "bench_exact.py":
        for ratio in ("(1) exact batched per configuration", "(2) exact one configuration",
                      "(3) exact simulator / ellipsoidal simulator"):
            assert ratio in res.stdout
    else:
        assert "batch equals loop: True" in res.stdout
