"""Issue 19 item 1: ``frame_parser`` answers every sentence of a burst, in order.

Publishing N sentences back to back on ``speech/text`` used to give 101 frames for 150, and
104 for 1,000, with nothing logged: the topic kept only the last 100 messages. It now holds a
burst of 1,000 (the dialogue's burst profile).
"""
from __future__ import annotations

import pytest

pytestmark = pytest.mark.ros
BURST = 1000


def test_a_burst_of_sentences_gets_one_frame_each_in_order(frame_parser):
    supervisor, client = frame_parser
    sentences = [f"go to the kitchen {i}" for i in range(BURST)]
    with client.cond:
        start = len(client.frames)
    for text in sentences:
        client.text.publish(client.String(data=text))
    frames = client.wait_frames(start + BURST, 600.0)[start:]
    supervisor.check()
    assert len(frames) == BURST, (f"{len(frames)} frames for {BURST} sentences\n"
                                  f"{supervisor.processes['frame_parser'].log_tail()}")
    assert [f.raw for f in frames] == sentences
