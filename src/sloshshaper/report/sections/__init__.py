"""The report's sections, one module each, in the order of the thesis.

1. :mod:`~.s1_rig` — the rig and tank; FE frequencies vs analytic (table 2-1); mode velocity fields;
2. :mod:`~.s2_unshaped` — the unshaped move and the linear ZV shaper: why it fails (§4.1);
3. :mod:`~.s3_zv` — ZV by enumeration (§4.3);
4. :mod:`~.s4_zvd` — ZVD by GA: robustness vs fill, table 4-1 (§4.4);
5. :mod:`~.s5_dl` — the deflection-limited shaper (§4.5);
6. :mod:`~.s6_pareto` — the Pareto front (NSGA-II; beyond the thesis);
7. :mod:`~.s7_closed_form` — closed-form shapers beside simulated robustness (Fig. 1-6);
8. :mod:`~.s8_animation` — the free-surface animation.

Each module has a ``compute`` step returning a frozen values object and a ``prose`` step wording
it; the designs several sections share are in :class:`~.inputs.SharedDesigns`.
"""

from sloshshaper.report.sections import (
    s1_rig,
    s2_unshaped,
    s3_zv,
    s4_zvd,
    s5_dl,
    s6_pareto,
    s7_closed_form,
    s8_animation,
)
from sloshshaper.report.sections.common import Prose, SectionSpec, SummaryRow
from sloshshaper.report.sections.inputs import SectionInput, SharedDesigns, compute_shared

__all__ = [
    "SECTIONS",
    "Prose",
    "SectionInput",
    "SectionSpec",
    "SharedDesigns",
    "SummaryRow",
    "compute_shared",
]

#: Every section of the report, by number.
SECTIONS: tuple[SectionSpec, ...] = (
    s1_rig.SECTION,
    s2_unshaped.SECTION,
    s3_zv.SECTION,
    s4_zvd.SECTION,
    s5_dl.SECTION,
    s6_pareto.SECTION,
    s7_closed_form.SECTION,
    s8_animation.SECTION,
)
