"""The exact results again with numpy's SIMD dispatch off, so a result that depends on the CPU's
vector paths fails on this machine and not only on someone else's (numpy picks AVX2 / AVX-512
loops at run time, and their transcendental functions differ in the last bits)."""
import os
import subprocess
import sys
from pathlib import Path

from numpy._core._multiarray_umath import __cpu_dispatch__

TESTS = Path(__file__).resolve().parent


def test_vectors_reproduce_with_numpys_cpu_dispatch_disabled():
    # Every dispatched feature group off (numpy ignores those the CPU lacks): baseline loops only.
    env = {**os.environ, "NPY_DISABLE_CPU_FEATURES": " ".join(__cpu_dispatch__)}
    probe = "from numpy._core._multiarray_umath import __cpu_features__ as f, __cpu_dispatch__ as d; " \
            "print(sum(f[x] for x in d))"
    assert subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True,
                          check=True).stdout.strip() == "0"
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
         str(TESTS / "test_vectors.py"), str(TESTS / "test_shipped_models.py"),
         str(TESTS / "test_resample.py")],
        env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout[-4000:] + run.stderr[-2000:]
