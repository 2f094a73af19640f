"""The numba cache stamp of the learners' kernels."""
from __future__ import annotations

from cqi_learning.trees import _jit


def test_the_stamp_covers_the_sources_and_is_stable_while_they_are():
    assert _jit.REGISTERED
    assert _jit.source_stamp() == _jit.source_stamp() == _jit._AT_IMPORT
    watched = _jit._watched_files()
    assert any(p.endswith("cqi.py") for p in watched)
    assert any(p.endswith("kernels.py") for p in watched)  # the environments' kernels too


def test_after_an_edit_this_process_matches_no_cache_entry(monkeypatch):
    # a long run whose sources were edited underneath it: it must neither load kernels compiled
    # from the new files nor file its own (old) machine code under the new files' stamp
    monkeypatch.setattr(_jit, "_current_stamp", lambda: "stamp-of-the-edited-files")
    stamp = _jit.source_stamp()
    assert stamp != "stamp-of-the-edited-files" and stamp != _jit._AT_IMPORT
