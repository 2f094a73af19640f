"""What the inspector and recording cost a run, and how many events per second they take.

Processes (all started here, on loopback, in one private ROS domain):

* two identical robots, each a fake Pepper ``primitive_server`` with its own ``executor``:
  ``/bench_a`` is watched by an ``inspector`` that records every run to MCAP, ``/bench_b`` is
  not — the peer run in the same command;
* a second ``inspector`` (recording too) over ``/bench_flood``, where no executor runs: this
  process plays the executor and floods its ``executor/events``.

(1) Run wall time, with vs without inspector + recording: each round runs the same graph on
    both robots, in a shuffled order, and takes the executor's own duration (its
    ``graph_started`` to ``graph_finished`` event stamps). Two graphs: ``hot`` (a counting loop
    of 300 iterations, ~1,800 events, no waiting: the worst case per event) and ``paced``
    (20 robot actions of 20 ms each, like a game's turns). The fake robots stand in for the
    matching game's robots here (the PyBullet game's run time is dominated by simulated
    motions, which the inspector does not touch). Target (issue 13): at most +5 %.
(2) Event path: this process publishes ``--events`` events at ``--rate`` events/s as one run,
    with a status every 100 events, and reads back what the inspector counted (``/api/state``)
    and what the recorder wrote. Target: >= 10,000 events/s sustained, no status dropped.

    .venv/bin/python benchmarks/inspector_bench.py [--rounds 15] [--events 50000] [--rate 12000]

Figures taken on a shared 2-core machine vary with its load; compare the ratios, not the ms.
"""
from __future__ import annotations

import argparse
import json
import os
import random
import re
import statistics
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.pop("ROS_LOCALHOST_ONLY", None)
DOMAIN = 100 + os.getpid() % 100
os.environ["ROS_DOMAIN_ID"] = str(DOMAIN)

from taig_core import Graph, Outcome, save_graph  # noqa: E402
from taig_interfaces_py import ExecutionEvent, ExecutorStatus, encode  # noqa: E402
from taig_ros.supervisor import NodeSpec, Supervisor  # noqa: E402
from taig_ros.testing.probe import Probe  # noqa: E402

FAKES = "taig_ros.testing.fake_robots"
ROBOTS = {"/bench_a": True, "/bench_b": False}
"""Robot namespace -> watched and recorded by an inspector."""
FLOOD = "/bench_flood"


def write_graphs(directory: Path) -> None:
    g = Graph("ready")
    g.add_action("set_counter", args=[0])
    save_graph(directory / "ready.yaml", g)
    g = Graph("hot")
    g.add_action("set_counter", args=[0])
    g.add_loop("counter_less", args=[300])
    g.add_action("inc_counter")
    g.add_end_loop()
    save_graph(directory / "hot.yaml", g)
    g = Graph("paced")
    for _ in range(20):
        g.add_action("sleep", args=[0.02])
        g.add_action("inc_counter")
    save_graph(directory / "paced.yaml", g)


def start(sup: Supervisor, graphs: Path, record: Path) -> dict[str, str]:
    urls = {}
    for ns, watched in ROBOTS.items():
        sup.start(NodeSpec(f"server{ns.replace('/', '_')}", "primitive_server", f"{ns}/pepper",
                           {"library": f"{FAKES}:FakePepperLibrary",
                            "memory": f"{FAKES}:FakeRobotMemory"}), wait=False)
        sup.start(NodeSpec(f"executor{ns.replace('/', '_')}", "executor", ns,
                           {"library": f"{ns}/pepper", "graph_dir": str(graphs)}), wait=False)
        if watched:
            sup.start(NodeSpec("inspector_a", "inspector", None, {
                "executor_ns": ns, "graph_dir": str(graphs), "port": 0,
                "record_dir": str(record / "a")}), wait=False)
    sup.start(NodeSpec("inspector_flood", "inspector", None, {
        "executor_ns": FLOOD, "graph_dir": str(graphs), "port": 0,
        "record_dir": str(record / "flood")}), wait=False)
    for label in ("inspector_a", "inspector_flood"):
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            found = re.search(r"serving (http://127\.0\.0\.1:\d+/)", sup.processes[label].log())
            if found:
                urls[label] = found.group(1)
                break
            time.sleep(0.2)
        else:
            raise SystemExit(f"{label} did not start:\n{sup.processes[label].log()}")
    return urls


def run_once(probe: Probe, graph: str, timeout: float = 120.0) -> float:
    """Run ``graph``; the executor's own duration (event stamps), in seconds."""
    start = len(probe.events)
    after = probe.run(graph)
    status = probe.wait_outcome(graph=graph, after=after, timeout=timeout)
    if status is None or status.last_outcome != Outcome.COMPLETED:
        raise SystemExit(f"{graph} on {probe.ns}: {status}")
    run_id = status.last_run_id
    got = probe.wait_for(lambda: [e for e in probe.events[start:] if e.run_id == run_id
                                  and e.kind == "graph_finished" and e.depth == 0], 10)
    first = next(e for e in probe.events[start:] if e.run_id == run_id)
    return got[0].stamp - first.stamp


def wall_times(probes: dict[str, Probe], rounds: int) -> None:
    print("(1) run wall time, inspector + recording attached vs not (executor's own clock)")
    print(f"{'graph':>7} {'rounds':>6} {'with (ms)':>10} {'without (ms)':>12} {'ratio':>6}"
          f" {'target':>7}")
    for graph in ("hot", "paced"):
        times: dict[str, list[float]] = {ns: [] for ns in probes}
        for ns in probes:
            run_once(probes[ns], graph)  # warm-up
        for _ in range(rounds):
            order = list(probes)
            random.shuffle(order)
            for ns in order:
                times[ns].append(run_once(probes[ns], graph))
        with_ = statistics.median(times["/bench_a"]) * 1e3
        without = statistics.median(times["/bench_b"]) * 1e3
        print(f"{graph:>7} {rounds:>6} {with_:10.1f} {without:12.1f} {with_ / without:6.3f}"
              f" {'<=1.05':>7}")


def _state(url: str) -> dict:
    with urllib.request.urlopen(url + "api/state", timeout=10) as response:
        return json.load(response)


def flood(probe: Probe, url: str, record: Path, events: int, rate: float) -> None:
    from std_msgs.msg import String

    from taig_interfaces_py import names
    from taig_ros.endpoints import wait_for_reader

    status_pub = probe.publisher(f"{FLOOD}/executor/status", names.EXECUTOR_STATUS.qos.to_profile())
    events_pub = probe.publisher(f"{FLOOD}/executor/events", names.EXECUTOR_EVENTS.qos.to_profile())
    for pub in (status_pub, events_pub):
        if not wait_for_reader(pub, time.time() + 30):
            raise SystemExit("the flood inspector does not subscribe")
    time.sleep(1.0)  # both inspectors' readers (page and recorder) matched
    run_id = f"flood-{os.getpid()}"
    seq = 0
    sent_statuses = 0

    def status(**kw) -> None:
        nonlocal seq, sent_statuses
        seq += 1
        sent_statuses += 1
        status_pub.publish(String(data=encode(ExecutorStatus(seq=seq, robot="/flood", **kw))))

    before = _state(url)["counters"]
    status(state="running", graph="flood", run_id=run_id)
    t0 = time.perf_counter()
    batch = 100
    for i in range(0, events, batch):
        for j in range(i, min(i + batch, events)):
            events_pub.publish(String(data=encode(ExecutionEvent(
                run_id=run_id, seq=j + 1, kind="node_started", graph="flood", node_index=j % 7,
                node_type="ACTION", pid="inc_counter"))))
        status(state="running", graph="flood", run_id=run_id, node_index=i % 7,
               pid="inc_counter")
        ahead = (i + batch) / rate - (time.perf_counter() - t0)
        if ahead > 0:
            time.sleep(ahead)
    elapsed = time.perf_counter() - t0
    status(state="idle", last_run_id=run_id, last_graph="flood", last_outcome=Outcome.COMPLETED,
           last_steps=events)
    deadline = time.monotonic() + 30
    after = _state(url)
    while time.monotonic() < deadline:
        after = _state(url)
        if after["status"] and after["status"]["seq"] == seq and \
                after["counters"]["events"] - before["events"] >= events:
            break
        time.sleep(0.5)
    got_events = after["counters"]["events"] - before["events"]
    got_statuses = after["counters"]["statuses"] - before["statuses"]
    path = record / "flood" / f"{run_id}.mcap"
    deadline = time.monotonic() + 30
    while not path.exists() and time.monotonic() < deadline:
        time.sleep(0.2)
    recorded = {}
    if path.exists():
        from mcap.reader import make_reader

        with open(path, "rb") as stream:
            summary = make_reader(stream).get_summary()
        channels = {c.id: c.topic for c in summary.channels.values()}
        recorded = {channels[k].rsplit("/", 1)[-1]: v
                    for k, v in summary.statistics.channel_message_counts.items()}
    print("(2) event path: one flooded run into an inspector that records")
    print(f"  sent {events} events in {elapsed:.2f} s = {events / elapsed:,.0f} events/s "
          f"(asked {rate:,.0f}), {sent_statuses} statuses")
    print(f"  inspector took {got_events} events ({got_events / events:.1%}), "
          f"{got_statuses} statuses ({got_statuses / sent_statuses:.1%}); last status seq "
          f"{after['status']['seq'] if after['status'] else None} of {seq}")
    print(f"  recorder wrote {recorded.get('events', 0)} events, {recorded.get('status', 0)} "
          f"statuses to {path.name if path.exists() else '(no file)'}")
    ok = events / elapsed >= 10_000 and got_statuses == sent_statuses
    print(f"  target >= 10,000 events/s with no status dropped: {'met' if ok else 'NOT met'}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=15)
    parser.add_argument("--events", type=int, default=50_000)
    parser.add_argument("--rate", type=float, default=12_000.0)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="inspector-bench-") as tmp:
        root = Path(tmp)
        graphs = root / "graphs"
        graphs.mkdir()
        write_graphs(graphs)
        with Supervisor(root / "logs", domain_id=DOMAIN, stop_timeout=10.0) as sup:
            urls = start(sup, graphs, root / "rec")
            probes = {ns: Probe(DOMAIN, ns) for ns in ROBOTS}
            flood_probe = Probe(DOMAIN, FLOOD)
            try:
                for probe in probes.values():
                    deadline = time.monotonic() + 120
                    while True:
                        after = probe.run("ready")
                        if probe.wait_outcome(graph="ready", after=after, timeout=5):
                            break
                        if time.monotonic() > deadline:
                            raise SystemExit(f"{probe.ns} not ready")
                print(f"inspector: {urls['inspector_a']} (watching /bench_a, recording)")
                wall_times(probes, args.rounds)
                flood(flood_probe, urls["inspector_flood"], root / "rec", args.events, args.rate)
                files = sorted((root / "rec" / "a").glob("*.mcap"))
                print(f"recordings of /bench_a: {len(files)} files")
            finally:
                for probe in [*probes.values(), flood_probe]:
                    probe.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
