"""Test-session settings.

One BLAS thread: the models are small (≤ a few hundred DOF), and on a 2-core machine
threaded OpenBLAS makes such solves up to 10× slower. Set before numpy is first imported.
"""

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
os.environ.setdefault("MPLBACKEND", "Agg")


import subprocess  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
COMPARE_ARGS = ("--variant", "spring")  # the ABBs–spring case


@pytest.fixture(scope="session")
def compare_run(tmp_path_factory):
    """``python -m validation.compare --variant spring --json --out DIR``, run once per session
    (about 15 s): (DIR, completed process). Used by the compare and the browser tests."""
    out = tmp_path_factory.mktemp("compare") / "out"
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT))
    p = subprocess.run([sys.executable, "-m", "validation.compare", *COMPARE_ARGS, "--json", "--out", str(out)],
                       cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    return out, p
