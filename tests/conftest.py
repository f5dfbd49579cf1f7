"""Test-session settings.

One BLAS thread: the models are small (≤ a few hundred DOF), and on a 2-core machine
threaded OpenBLAS makes such solves up to 10× slower. Set before numpy is first imported.
"""

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
os.environ.setdefault("MPLBACKEND", "Agg")
