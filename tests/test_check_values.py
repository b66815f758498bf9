"""The check-value table committed in docs/material_model.md is what scripts/check_values.py gives now."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import check_values  # noqa: E402


def test_committed_table_is_current():
    text = check_values.DOC.read_text()
    assert text.count(check_values.START) == 1 and text.count(check_values.END) == 1
    committed = text.split(check_values.START, 1)[1].split(check_values.END, 1)[0].strip()
    assert committed == check_values.render_table(), "stale table: run python scripts/check_values.py"


def test_table_has_one_row_per_check():
    rows = check_values.render_table().splitlines()[2:]
    checks = [row.split("|")[1].strip().split(":")[0] for row in rows]
    # C1, C2 below the onset and once per above-onset model, C3, C4
    assert checks == ["C1", "C2", "C2", "C2", "C2", "C3", "C4"]
    assert all(row.count("|") == 6 for row in rows)
