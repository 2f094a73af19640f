"""A parse leaves no cyclic garbage to age (the tail of the parse time: parser module doc)."""
from __future__ import annotations

import gc

SENTENCE = "robot please go to the counter pick up the soup and then hand it to me"


def test_a_parse_leaves_no_cyclic_garbage(parser):
    parser.parse(SENTENCE)
    gc.collect()
    frame = parser.parse(SENTENCE)
    assert frame.frame == "retrieveobjfrom"
    assert gc.collect() == 0  # the forest (~1,000 cyclic objects) was freed in the parse


def test_the_collector_is_left_as_it_was(parser):
    assert gc.isenabled()
    parser.parse(SENTENCE)
    assert gc.isenabled()
    gc.disable()
    try:
        parser.parse(SENTENCE)
        assert not gc.isenabled()
    finally:
        gc.enable()
