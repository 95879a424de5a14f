"""The thesis's numbers the report shows beside its own (only for the thesis-lab rig).

Sources are in ``reference/thesis-input-shapers-liquid-slosh.txt``; each entry names its table,
figure or section.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from sloshshaper.rig import Rig

__all__ = ["THESIS", "is_thesis_lab"]

#: Thesis numbers shown beside ours (only for the thesis-lab rig). Sources in the thesis text.
THESIS: dict[str, Any] = {
    # table 2-1, "Present" (FE 20×20) and "Analytical" columns, Hz
    "table_2_1_present_hz": (2.5783, 3.9355, 4.8631, 5.6415, 6.3415),
    "table_2_1_analytical_hz": (2.5762, 3.9255, 4.8368, 5.5878, 6.2476),
    # appendix C: linear ZV (0.5 @ 0, 0.5 @ 0.19 s) and enumerated ZV (0.4 @ 0, 0.6 @ 0.52 s)
    "linear_zv": (0.5, 0.19),
    "zv": (0.4, 0.52),
    # §4.3: the ZV enumeration grid has 3570 scenarios, about 18 to 20 minutes at 0.3 s a run
    "zv_enumeration_runs": 3570,
    "zv_enumeration_minutes": (18, 20),
    # §4.3.3: ZV residual ≈ 28 % of unshaped at the design height (numerical, Fig. 4-11)
    "zv_percent_numerical": 28.0,
    # §4.3.1: measured 0.92 cm -> 0.16 cm residual, settling 1.01 s -> 1.34 s
    "zv_measured_cm": (0.92, 0.16),
    "zv_settling_measured_s": (1.01, 1.34),
    # §4.4.2: worst residual over 0.5-1.0 of the design height, ZVD 2.75 mm vs ZV 10 mm
    "worst_zvd_mm": 2.75,
    "worst_zv_mm": 10.0,
    # table 4-1: residual amplitude [cm], (numerical, experimental) at 3, 4, 5 cm
    "table_4_1": {
        "ZVD": ((0.21, 0.44), (0.22, 0.21), (0.15, 0.10)),
        "ZV": ((0.60, 0.55), (0.21, 0.26), (0.13, 0.21)),
        "unshaped": ((0.79, 0.66), (0.47, 1.00), (0.34, 0.50)),
    },
    # §4.5: unshaped peak 2.3 cm and residual 0.95 cm; DL peak 0.9 cm, residual 0.15 cm; +0.42 s
    "dl_measured_cm": (2.3, 0.95, 0.9, 0.15),
    "dl_rise_increase_s": 0.42,
    # §3.2.2: low spectral hump at 1/T_s (0.66 Hz for T_s = 1.5 s)
    "hump_hz": 0.66,
}


def is_thesis_lab(rig: Rig) -> bool:
    """True only for the thesis's rig itself (every parameter equal): thesis numbers are shown beside.

    Parameters
    ----------
    rig : Rig
        The rig the report is about.

    Returns
    -------
    bool
        Whether ``rig`` equals the ``thesis-lab`` preset.
    """
    from sloshshaper.rig import preset

    return bool(rig == preset("thesis-lab"))
