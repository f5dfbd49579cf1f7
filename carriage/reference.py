"""Reference data transcribed from the sources, used by tests and report alike.

PAPER_FREQUENCIES_HZ: Apostol, Mazilu, Dumitriu (2025), Technologies 13(2) 73, reported
undamped modes (docs/model.md §7.4), keyed by variant then mode label.
WB_PARAMETERS: the Wb frequency weighting's parameters (docs/model.md §6.2): EN 12299 and
ISO 2631-4 / ISO 8041.
"""

from __future__ import annotations

from types import MappingProxyType

PAPER_FREQUENCIES_HZ = MappingProxyType(
    {
        "none": MappingProxyType(
            {
                "carriage body bounce": 1.17,
                "carriage body pitch": 1.53,
                "bogie bounce": 6.66,
                "bogie pitch": 9.55,
                "carriage body bending 1": 8.15,
            }
        ),
        "spring": MappingProxyType(
            {
                "carriage body bounce": 1.18,
                "carriage body pitch": 1.53,
                "bogie bounce": 6.68,
                "bogie pitch": 9.55,
                "carriage body bending 1": 14.10,
            }
        ),
    }
)
"""The paper's bogie values stand for a nearly degenerate in-phase / anti-phase pair."""

PAPER_SPEED_KMH = 200.0

# Wb: band limit f1, f2 (Hz, Q = 1/√2), transition f3, f4, Q4, step f5, Q5, f6, Q6, gain K
WB_PARAMETERS = MappingProxyType(
    {
        "EN12299": MappingProxyType(
            dict(f1=0.4, f2=100.0, f3=16.0, f4=16.0, Q4=0.63, f5=2.5, Q5=0.8, f6=4.0, Q6=0.8, K=0.4)
        ),
        "ISO2631": MappingProxyType(
            dict(f1=0.4, f2=100.0, f3=16.0, f4=16.0, Q4=0.55, f5=2.5, Q5=0.9, f6=4.0, Q6=0.95, K=0.4)
        ),
    }
)

# |Wb| quoted by the standards' summaries (2–3 significant figures): a plausibility check only;
# tests compute exact values independently from WB_PARAMETERS.
WB_QUOTED_MAGNITUDE = MappingProxyType(
    {
        "EN12299": MappingProxyType({1.0: 0.39, 4.0: 0.82, 10.0: 1.05, 16.0: 0.92}),
        "ISO2631": MappingProxyType({1.0: 0.385, 10.0: 0.975}),
    }
)

# ORE B176 vertical track irregularity, one-sided PSD in Ω [rad/m] (docs/model.md §5.1)
ORE_B176 = MappingProxyType(
    dict(Omega_c=0.8246, Omega_r=0.0206, A=MappingProxyType({"low": 4.032e-7, "high": 1.080e-6}))
)
