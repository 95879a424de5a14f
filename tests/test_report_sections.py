"""The report built from sections: a subset of the sections shows the same numbers as the full report.

Sections 7 and 8 show the enumerated ZV and the DL shapers, and section 5 the DL's worst residual over
the ZV sweep's fills; they used to read them from a cache that sections 3 and 5 filled, so what they
showed depended on which ``--sections`` ran. Now the shared designs are computed up front, for
whichever sections are requested, into one frozen object.
"""

from __future__ import annotations

import dataclasses
import json

import pytest

from sloshshaper.report import ReportData, ReportSettings, build_report
from sloshshaper.report.sections import SECTIONS, SharedDesigns, compute_shared
from sloshshaper.report.sections.inputs import SHARED_NAMES
from sloshshaper.rig import preset

QUICK = dataclasses.replace(ReportSettings.quick(), animation=True)  # section 8 is among those compared


def _plain(data: ReportData) -> dict:
    """``report.json`` as written (a JSON round trip), without the timings."""
    doc = json.loads(json.dumps(data.to_dict(), allow_nan=False))
    for s in doc["sections"]:
        s.pop("elapsed_s")
    return doc


@pytest.fixture(scope="module")
def full() -> ReportData:
    return build_report(preset("thesis-lab"), settings=QUICK)


@pytest.mark.parametrize("number", [5, 7, 8])
def test_a_section_alone_shows_what_it_shows_in_the_full_report(full, number):
    alone = build_report(preset("thesis-lab"), settings=QUICK, sections=(number,))
    assert alone.section(number).status == "ok", alone.section(number).notes
    doc_full, doc_alone = _plain(full), _plain(alone)
    assert doc_alone["sections"][number - 1] == doc_full["sections"][number - 1]  # values, tables, captions
    csv_alone = [c.to_csv() for c in alone.section(number).curves]
    assert csv_alone == [c.to_csv() for c in full.section(number).curves]
    assert alone.section(number).gif == full.section(number).gif
    # the summary rows it adds (section 5: the DL with its worst residual; 7: ZVD, ZVDD, EI closed-form)
    full_rows = {r[0]: r for r in doc_full["summary"]["rows"]}
    alone_rows = doc_alone["summary"]["rows"] if doc_alone["summary"] else []
    assert alone_rows == [full_rows[r[0]] for r in alone_rows]
    assert len(alone_rows) == {5: 1, 7: 3, 8: 0}[number]
    others = [s["status"] for s in doc_alone["sections"] if s["number"] != number]
    assert others == ["unavailable"] * 7


def test_the_shared_designs_are_frozen_and_only_the_needed_ones_computed():
    rig, st = preset("thesis-lab"), ReportSettings.quick()
    said: list[str] = []
    shared = compute_shared(rig, st, {"first_mode", "unshaped"}, progress=said.append)
    assert isinstance(shared, SharedDesigns) and shared.zv is None and shared.dl is None
    assert said == []  # no design was run
    assert shared.first_mode_hz == pytest.approx(float(rig.modes().frequencies_hz[0]))
    with pytest.raises(dataclasses.FrozenInstanceError):
        shared.zv = None  # type: ignore[misc]
    with pytest.raises(Exception, match="'zv' was not computed"):
        _ = shared.zv_shaper
    with pytest.raises(Exception, match="unknown shared designs"):
        compute_shared(rig, st, {"zvd"}, progress=said.append)
    for spec in SECTIONS:
        assert spec.needs <= set(SHARED_NAMES), spec.key


def test_every_section_computes_a_frozen_value_and_words_it_apart():
    import sys

    for spec in SECTIONS:
        module = sys.modules[spec.compute.__module__]
        values = eval(spec.compute.__annotations__["return"], vars(module))  # the compute step's result type
        assert dataclasses.is_dataclass(values) and values.__dataclass_params__.frozen, spec.key
        assert spec.prose.__module__ == spec.compute.__module__ and spec.prose is not spec.compute
