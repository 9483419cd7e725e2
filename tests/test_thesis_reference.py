"""Printed thesis numbers against the model, and the errata table."""

from __future__ import annotations

import pytest
from wingrs.reference.checks import computed_values, verdict_table
from wingrs.reference.thesis import ERRATUM, PRINTED, REPRODUCED, printed_by_key

ROWS = verdict_table()


def test_keys_unique_and_all_computed():
    keys = printed_by_key()
    assert len(keys) == len(PRINTED)
    vals = computed_values()
    assert set(keys) <= set(vals)


@pytest.mark.parametrize("row", ROWS, ids=[r.printed.key for r in ROWS])
def test_every_printed_value_has_the_declared_verdict(row):
    p = row.printed
    assert row.verdict != "unexplained", f"{p.key}: printed {p.printed}, computed {row.computed}"
    assert row.consistent, f"{p.key}: declared {p.expect}, computed verdict {row.verdict}"
    if p.expect == REPRODUCED:
        assert abs(row.computed - p.printed) <= p.atol + p.rtol * abs(p.printed)
    elif p.expect == ERRATUM:
        assert abs(row.computed - p.printed) > p.atol + p.rtol * abs(p.printed)
        assert len(p.cause) > 20


def test_chapter3_errata_present():
    # The issue requires the chapter-3 and Table 2 disagreements to be recorded.
    errata = {r.printed.key for r in ROWS if r.verdict == ERRATUM}
    assert "eq3.7/s^0" in errata and "eq3.7/s^3 v" in errata
    assert any(k.startswith("table2/") for k in errata)


def test_b12_slip_explains_printed_expansion():
    # Evidence for the recorded cause: with B12 = 0.8076 the expansion gives the printed values.
    import numpy as np
    import wingrs
    from wingrs.reference.thesis import FRAZER_MATRICES

    mats = {k: v.copy() for k, v in FRAZER_MATRICES.items()}
    mats["B"][0, 1] = 0.8076
    T = wingrs.WingModel(**mats).determinant_table()
    assert T[3, 1] == pytest.approx(5.164, abs=5e-4)
    assert T[2, 1] == pytest.approx(31.564, abs=5e-3)
    assert T[1, 1] == pytest.approx(2966, abs=1)
    assert T[2, 2] == pytest.approx(-3.0, abs=5e-3)
    assert T[1, 3] == pytest.approx(-0.11, abs=5e-3)  # printed +0.11: the sign slip
    assert np.isfinite(T).all()
