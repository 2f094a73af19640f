"""What the inspector page shows, as plain data: the live view of one executor and dialogue.

:class:`InspectorState` is updated only on the web server's event loop (by
:meth:`InspectorState.apply`, from the batches the ROS side hands over) and turned into the
JSON the page reads. It knows nothing of ROS or of HTTP, so it is tested on its own. Every value
it hands out is data for the page to show as *text*: the page never interprets it as HTML.
"""
from __future__ import annotations

import re
import time
from collections import deque
from dataclasses import dataclass
from typing import Any

from taig_core.blocks import Role, spec_for_spelling
from taig_interfaces_py import ExecutionEvent, ExecutorStatus, MemorySnapshot, RunAnswer
from taig_interfaces_py.schema import to_json

HISTORY = 50
"""Runs kept in the run history."""
TRANSCRIPT = 200
"""Dialogue lines kept."""
EVENTS_KEPT = 200
"""Events of the current run kept for a page that opens mid-run."""

_CANCEL = re.compile(r"cancelled by Executor\.cancel\(\); graph '(?P<graph>[^']*)' stopped "
                     r"(?:before node (?P<node>\d+)|at its end)(?: \(its primitive then raised "
                     r"(?P<raised>.*)\))?$", re.S)


def shows_value(node_type: str) -> bool:
    """True when a finished node of ``node_type`` has a value worth drawing on it: the opener
    of a block (IF, WHILE, a registered REPEAT...). A type this process has not registered
    (a block of the executor's only) counts when it is not an ACTION."""
    spec = spec_for_spelling(node_type or "")
    if spec is None:
        return bool(node_type) and node_type != "ACTION"
    return spec.form.role is Role.OPEN


@dataclass
class Item:
    """One thing the ROS side received: ``kind`` (status, event, answer, utterance, reply,
    memory, teaching: the graph being taught, malformed, service, presence: how many nodes
    publish the executor's status, dialogue_presence: how many publish the manager's replies,
    speech: what the robot said aloud) and its
    payload (a decoded message, text, or a dict)."""

    kind: str
    payload: Any
    stamp: float = 0.0


class InspectorState:
    """The live view.

    The executor is *gone* when nothing publishes its status (DDS discovery: at once for a
    process that exited, within the participant lease for one that was killed), or when it is
    running but has sent no status for ``dead_after`` s (its heartbeat is 1 s while it runs).
    """

    def __init__(self, executor_ns: str, manager_ns: str, dead_after: float = 3.5,
                 live: bool = True) -> None:
        self.live = live
        """False for a recording: an executor long gone is no news then."""
        self.executor_ns = executor_ns
        self.manager_ns = manager_ns
        self.dead_after = dead_after
        self.started = time.monotonic()
        self.status: ExecutorStatus | None = None
        self.status_at: float | None = None
        self.history: deque[dict[str, Any]] = deque(maxlen=HISTORY)
        self.transcript: deque[dict[str, Any]] = deque(maxlen=TRANSCRIPT)
        self.events: deque[dict[str, Any]] = deque(maxlen=EVENTS_KEPT)
        self.conditions: dict[str, Any] = {}
        """Last value per condition node, keyed ``graph#node_index``."""
        self.memory: dict[str, Any] | None = None
        self.teaching = ""
        """The graph the interactive manager is being taught (graph YAML; '' when none)."""
        self.malformed = 0
        self.last_malformed = ""
        self.run_starts: dict[str, float] = {}
        self.event_count = 0
        self.status_count = 0
        self.publishers: int | None = None
        self.dialogue_publishers: int | None = None
        """How many nodes publish the manager's replies (None: not known yet)."""
        self.halt_asked = False
        """The page's Halt went through since the last run ended: its cancel is the user's."""
        self._seen_runs: set[str] = set()

    # --- updates (event loop only) -------------------------------------------------------------
    def apply(self, item: Item) -> dict[str, Any] | None:
        """Take one item; the JSON update for the page, or None when nothing shows."""
        handler = self._HANDLERS.get(item.kind)
        if handler is None:
            raise ValueError(f"unknown inspector item kind {item.kind!r}")
        return handler(self, item)

    def _on_status(self, item: Item) -> dict[str, Any]:
        status: ExecutorStatus = item.payload
        self.status_at = time.monotonic()
        self.status_count += 1
        if self.status is not None and status.seq < self.status.seq and \
                status.stamp <= self.status.stamp:
            return {"type": "status", "status": self.status_json()}  # an older one, late
        self.status = status
        if status.run_id and status.run_id not in self.run_starts:
            self.run_starts[status.run_id] = status.stamp
            self.events.clear()
            self.conditions.clear()
        run_id = status.last_run_id
        if run_id and status.last_outcome and run_id not in self._seen_runs:
            self._seen_runs.add(run_id)
            start = self.run_starts.pop(run_id, None)
            error = status.last_error
            detail = None
            if status.last_outcome == "cancelled" and error:
                plain = self.halt_words(error)
                if plain != error:
                    error, detail = plain, status.last_error
            self.halt_asked = False
            run = {"run_id": run_id, "graph": status.last_graph, "outcome": status.last_outcome,
                   "steps": status.last_steps, "error": error,
                   "duration": None if start is None else round(status.stamp - start, 3),
                   "ended": status.stamp}
            if detail is not None:
                run["detail"] = detail  # the executor's own words, for the page's hover
            self.history.appendleft(run)
        return {"type": "status", "status": self.status_json(), "history": list(self.history)}

    def _on_event(self, item: Item) -> dict[str, Any]:
        event: ExecutionEvent = item.payload
        self.event_count += 1
        if event.kind == "graph_started" and event.depth == 0:
            if event.run_id not in self.run_starts:
                self.events.clear()
                self.conditions.clear()
            self.run_starts.setdefault(event.run_id, event.stamp)
        data = to_json(event)
        if event.kind == "node_finished" and shows_value(event.node_type):
            self.conditions[f"{event.graph}#{event.node_index}"] = event.result
            data["value_shown"] = True
        self.events.append(data)
        return {"type": "event", "event": data}

    def _on_answer(self, item: Item) -> dict[str, Any]:
        answer: RunAnswer = item.payload
        return {"type": "answer", "answer": to_json(answer)}

    def _dialogue(self, who: str, item: Item) -> dict[str, Any]:
        line = {"who": who, "text": str(item.payload), "stamp": item.stamp or time.time()}
        self.transcript.append(line)
        return {"type": "dialogue", "line": line}

    def _on_utterance(self, item: Item) -> dict[str, Any]:
        return self._dialogue("person", item)

    def _on_reply(self, item: Item) -> dict[str, Any]:
        return self._dialogue("robot", item)

    def _on_speech(self, item: Item) -> dict[str, Any]:
        return self._dialogue("spoken", item)

    def _on_heard(self, item: Item) -> dict[str, Any]:
        """What the speech recogniser heard (``speech/heard``): the text with its confidence,
        the grammar it was heard in, and whether it was confirmed or is open vocabulary."""
        heard = item.payload
        line = {"who": "heard", "text": heard.text, "stamp": item.stamp or time.time(),
                "confidence": round(float(heard.confidence), 3), "grammar": heard.grammar,
                "confirmed": bool(heard.confirmed), "open_vocabulary": bool(heard.open_vocabulary)}
        self.transcript.append(line)
        return {"type": "dialogue", "line": line}

    def _on_dialogue_presence(self, item: Item) -> dict[str, Any] | None:
        before = self.dialogue_publishers
        self.dialogue_publishers = int(item.payload)
        if before is not None and bool(before) == bool(self.dialogue_publishers):
            return None
        return {"type": "dialogue_warning", "warning": self.dialogue_warning()}

    def dialogue_warning(self) -> str | None:
        """Why typed text will get no answer, or None when a manager listens (or not known)."""
        if not self.live or self.dialogue_publishers != 0:
            return None
        return (f"no dialogue manager runs in '{self.manager_ns or '/'}': what you type is sent, "
                "but nothing will answer")

    def halt_words(self, error: str) -> str:
        """An executor's cancel message said plainly: who halted the run, and where."""
        found = _CANCEL.match(error)
        if found is None:
            return error
        who = "You halted the run (Halt)" if self.halt_asked else "The run was halted " \
            "(executor/halt)"
        graph, node = found["graph"], found["node"]
        if node is None:
            return f"{who} at the end of graph '{graph}'."
        what = self._node_words(graph, int(node))
        return f"{who} in graph '{graph}' at node {node}{what}."

    def _node_words(self, graph: str, index: int) -> str:
        for event in reversed(self.events):
            if event.get("graph") == graph and event.get("node_index") == index and \
                    event.get("kind") == "node_started":
                pid = event.get("pid")
                args = event.get("args")
                return f" ({pid}{' ' + str(list(args)) if args else ''})" if pid else ""
        return ""

    def _on_memory(self, item: Item) -> dict[str, Any]:
        snapshot: MemorySnapshot = item.payload
        self.memory = to_json(snapshot)
        return {"type": "memory", "memory": self.memory}

    def _on_teaching(self, item: Item) -> dict[str, Any]:
        self.teaching = str(item.payload)
        return {"type": "teaching", "active": bool(self.teaching)}

    def _on_malformed(self, item: Item) -> dict[str, Any]:
        self.malformed += 1
        self.last_malformed = str(item.payload)
        return {"type": "banner", "banner": self.banner()}

    def _on_service(self, item: Item) -> dict[str, Any]:
        if item.payload.get("service") == "halt" and item.payload.get("success"):
            self.halt_asked = True
        return {"type": "notice", "notice": dict(item.payload)}

    def _on_presence(self, item: Item) -> None:
        self.publishers = int(item.payload)
        return None

    _HANDLERS = {"status": _on_status, "event": _on_event, "answer": _on_answer,
                 "utterance": _on_utterance, "reply": _on_reply, "speech": _on_speech,
                 "heard": _on_heard,
                 "dialogue_presence": _on_dialogue_presence, "memory": _on_memory,
                 "teaching": _on_teaching,
                 "malformed": _on_malformed, "service": _on_service, "presence": _on_presence}

    # --- views -----------------------------------------------------------------------------------
    def status_json(self) -> dict[str, Any] | None:
        return None if self.status is None else to_json(self.status)

    def executor_problem(self) -> dict[str, Any] | None:
        """Why the executor looks absent (a banner), or None when it looks alive."""
        if not self.live:
            return None
        where = self.executor_ns or "/"
        now = time.monotonic()
        if self.publishers is None or (self.publishers == 0 and self.status_at is None):
            if now - self.started < self.dead_after:
                return {"level": "info", "text": f"waiting for the executor in '{where}'..."}
            return {"level": "error", "text": f"no executor answers in '{where}' (nothing "
                    "publishes its status): is it running, in this namespace and ROS domain?"}
        if self.publishers == 0:
            return {"level": "error", "text": f"the executor in '{where}' is gone (nothing "
                    "publishes its status any more): it stopped or died"}
        status = self.status
        if status is not None and status.state != "idle" and self.status_at is not None and \
                now - self.status_at > self.dead_after:
            return {"level": "error", "text": f"the executor in '{where}' is running "
                    f"'{status.graph}' but has sent no status for {now - self.status_at:.0f} s: "
                    "it may be stuck or dead"}
        return None

    def banner(self) -> dict[str, Any] | None:
        """The warning the page shows at its top, or None when all is well."""
        problem = self.executor_problem()
        if problem is not None:
            return problem
        if self.malformed:
            return {"level": "warning", "text": f"{self.malformed} malformed message(s) ignored; "
                    f"last: {self.last_malformed}"}
        return None

    def snapshot(self) -> dict[str, Any]:
        """Everything, for a page that just connected."""
        return {"type": "hello", "executor_ns": self.executor_ns, "manager_ns": self.manager_ns,
                "status": self.status_json(), "history": list(self.history),
                "transcript": list(self.transcript), "events": list(self.events),
                "conditions": dict(self.conditions), "memory": self.memory,
                "teaching": bool(self.teaching),
                "dialogue_warning": self.dialogue_warning(),
                "banner": self.banner(),
                "counters": {"events": self.event_count, "statuses": self.status_count,
                             "malformed": self.malformed}}
