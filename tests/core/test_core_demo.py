"""The core demo runs end to end and writes its listings and pictures."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_core_demo_runs_and_writes_outputs():
    proc = subprocess.run([sys.executable, str(ROOT / "examples" / "core_demo.py")],
                          capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert "The count is less than 10" in proc.stdout
    assert "P: I have learned find_me_and_remind_me_of_a_meeting." in proc.stdout
    listing = (ROOT / "out" / "spin_search.listing").read_text()
    assert "WHILE NOT person_found" in listing
