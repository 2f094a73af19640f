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
    (20 robot actions of 20 ms each, like a game's turns). Target (issue 13): at most +5 %
    (the game itself is part 3).
(2) Event path: this process publishes ``--events`` events at ``--rate`` events/s as one run,
    with a running status at most every ``--status-period`` s (the executor's own throttle,
    ``STATUS_NODE_PERIOD``, by default), through the executor's own outbox (which packs the events
    that queued up since its last publish into one ``execution_event_batch``), and reads back
    what the inspector counted (``/api/state``) and what the recorder wrote. Target: >= 10,000
    events/s sustained, no event or status dropped.
(3) ``--part game``: the matching game on the simulated Pepper (PyBullet), the same seeded game
    (fresh deal, partner and server each time) ``--rounds`` times with and without an inspector
    that records, alternating which goes first; prints each game's executor duration and the
    median ratio.

    .venv/bin/python benchmarks/inspector_bench.py [--rounds 15] [--events 50000] [--rate 12000]
        [--part fake|flood|game ...] [--pairs 3] [--seed 3]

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

from taig_ros.runtime import choose_domain, configure_environment  # noqa: E402 - before rclpy

configure_environment()
DOMAIN = choose_domain()

from taig_core import Graph, Outcome, save_graph  # noqa: E402
from taig_interfaces_py import ExecutionEvent, ExecutorStatus  # noqa: E402
from taig_ros.nodes.executor import STATUS_NODE_PERIOD  # noqa: E402
from taig_ros.testing.probe import Probe  # noqa: E402
from taig_ros.tools.supervisor import NodeSpec, Supervisor  # noqa: E402

FAKES = "taig_ros.testing.fake_robots"
ROBOTS = {"/bench_a": True, "/bench_b": False}
"""Robot namespace -> watched and recorded by an inspector."""
REJECTED_TRIES = 10
"""Times a game refused before its first node (--part game) is asked for again."""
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


def flood(probe: Probe, url: str, record: Path, events: int, rate: float,
          status_period: float) -> None:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    from taig_interfaces_py import EventBatch, decode, names, unbatch
    from taig_ros.transport.endpoints import Outbox, wait_for_reader

    status_pub = probe.publisher(f"{FLOOD}/executor/status", names.EXECUTOR_STATUS.qos.to_profile())
    events_pub = probe.publisher(f"{FLOOD}/executor/events", names.EXECUTOR_EVENTS.qos.to_profile())
    for pub in (status_pub, events_pub):
        if not wait_for_reader(pub, time.time() + 30):
            raise SystemExit("the flood inspector does not subscribe")
    time.sleep(1.0)  # both inspectors' readers (page and recorder) matched
    # the executor's own publishing path: an outbox that packs queued-up events into batches
    outbox = Outbox(probe.node, "flood-outbox")
    outbox.batch(events_pub, EventBatch)
    run_id = f"flood-{os.getpid()}"
    seq = 0
    sent_statuses = 0

    def status(**kw) -> None:
        nonlocal seq, sent_statuses
        seq += 1
        sent_statuses += 1
        outbox.put(status_pub, ExecutorStatus(seq=seq, robot="/flood", **kw))

    before = _state(url)["counters"]
    status(state="running", graph="flood", run_id=run_id)
    t0 = time.perf_counter()
    batch = 100
    last_status = t0
    for i in range(0, events, batch):
        for j in range(i, min(i + batch, events)):
            outbox.put(events_pub, ExecutionEvent(
                run_id=run_id, seq=j + 1, kind="node_started", graph="flood", node_index=j % 7,
                node_type="ACTION", pid="inc_counter"))
        if time.perf_counter() - last_status >= status_period:
            last_status = time.perf_counter()
            status(state="running", graph="flood", run_id=run_id, node_index=i % 7,
                   pid="inc_counter")
        ahead = (i + batch) / rate - (time.perf_counter() - t0)
        if ahead > 0:
            time.sleep(ahead)
    status(state="idle", last_run_id=run_id, last_graph="flood", last_outcome=Outcome.COMPLETED,
           last_steps=events)
    outbox.close(timeout=60)  # everything put is published
    elapsed = time.perf_counter() - t0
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
    messages = recorded_events = recorded_statuses = 0
    in_order = True
    if path.exists():
        last_seq = 0
        with open(path, "rb") as stream:
            reader = make_reader(stream, decoder_factories=[DecoderFactory()])
            for _s, channel, _m, ros_msg in reader.iter_decoded_messages(log_time_order=True):
                if channel.topic.endswith("/" + names.EXECUTOR_STATUS.name):
                    recorded_statuses += 1
                elif channel.topic.endswith("/" + names.EXECUTOR_EVENTS.name):
                    messages += 1
                    for event in unbatch(decode(ros_msg.data, names.EXECUTOR_EVENTS.payload)):
                        recorded_events += 1
                        in_order = in_order and event.seq == last_seq + 1
                        last_seq = event.seq
    print("(2) event path: one flooded run (through the executor's batching outbox) into an "
          "inspector that records")
    print(f"  sent {events} events in {elapsed:.2f} s = {events / elapsed:,.0f} events/s "
          f"(asked {rate:,.0f}), {sent_statuses} statuses (one per {status_period * 1e3:.0f} ms "
          f"at most, between batches of 100 events)")
    print(f"  inspector took {got_events} events ({got_events / events:.1%}), "
          f"{got_statuses} statuses ({got_statuses / sent_statuses:.1%}); last status seq "
          f"{after['status']['seq'] if after['status'] else None} of {seq}")
    print(f"  recorder wrote {recorded_events} events in {messages} messages "
          f"({recorded_events / max(messages, 1):.0f} events a message; seqs "
          f"{'in order, none missing' if in_order else 'OUT OF ORDER or missing'}), "
          f"{recorded_statuses} statuses to {path.name if path.exists() else '(no file)'}")
    ok = events / elapsed >= 10_000 and got_statuses == sent_statuses and got_events == events
    print(f"  target >= 10,000 events/s, every event and status taken: {'met' if ok else 'NOT met'}")


def game(rounds: int, pairs: int, seed: int, game_timeout: float) -> int:
    """(3) The matching game on the simulated Pepper, with vs without inspector + recording."""
    root_dir = Path(__file__).resolve().parent.parent
    sys.path.insert(0, str(root_dir))
    import json as json_

    from std_msgs.msg import String

    from sim_robots.tasks.matching_game.runner import executor_spec, game_node_specs
    from taig_ros.tools.inspector.demo import inspector_spec

    graphs = root_dir / "config" / "graphs"
    robot = "pepper"
    with tempfile.TemporaryDirectory(prefix="inspector-game-") as tmp:
        root = Path(tmp)
        specs = {spec.name: spec for spec in game_node_specs(
            robot, seed=seed, n_pairs=pairs, out_dir=str(root / "out"))}
        specs["executor"] = executor_spec("/" + robot, str(graphs))
        inspector = inspector_spec("/", graphs, root / "rec", port=0)
        with Supervisor(root / "logs", domain_id=DOMAIN, stop_timeout=10.0) as sup:
            sup.start_all(list(specs.values()))
            probe = Probe(DOMAIN, "")
            hand = probe.publisher(f"/{robot}/table/hand", 20)
            try:
                times: dict[bool, list[float]] = {True: [], False: []}
                steps: dict[bool, list[int]] = {True: [], False: []}

                def play(watched: bool) -> bool:
                    # the same seeded game each time: a fresh deal, a fresh partner and server
                    # (their coin toss and memory start from the seed again)
                    for name in (f"{robot}_human", f"{robot}_server"):
                        sup.stop(name, forget=True)
                    hand.publish(String(data=json_.dumps({"action": "deal", "seed": seed})))
                    if watched:
                        sup.start(inspector)
                    elif "inspector" in sup.processes:
                        sup.stop("inspector", forget=True)
                    sup.start_all([specs[f"{robot}_server"], specs[f"{robot}_human"]])
                    time.sleep(1.0)  # the executor sees the server's description again
                    for _try in range(REJECTED_TRIES):
                        start = len(probe.events)
                        after = probe.run("matching_game")
                        status = probe.wait_outcome(graph="matching_game", after=after,
                                                    timeout=game_timeout)
                        # refused before its first node: the executor still holds the old
                        # server's liveliness lapse (it restarts each game); no game was
                        # played, so asking again does not change what is measured
                        if status is None or status.last_outcome != Outcome.REJECTED:
                            break
                        time.sleep(1.0)  # the executor's view of the new server settles
                    label = "with   " if watched else "without"
                    if status is None or status.last_outcome != Outcome.COMPLETED:
                        why = f"{status.last_outcome}: {status.last_error}" if status else \
                            "no status"
                        print(f"  {label} did not complete ({why}); the round is played again",
                              flush=True)
                        return False
                    run = [e for e in probe.events[start:] if e.run_id == status.last_run_id]
                    played[watched] = (run[-1].stamp - run[0].stamp, status.last_steps)
                    print(f"  {label} {played[watched][0]:7.2f} s  {status.last_steps} steps",
                          flush=True)
                    return True

                print(f"(3) matching game (pepper, {pairs} pairs, seed {seed}), inspector + "
                      "recording attached vs not, alternating (executor's own clock)")
                done = attempts = 0
                while done < rounds and attempts < 2 * rounds:
                    attempts += 1
                    played: dict[bool, tuple[float, int]] = {}
                    for watched in ((True, False) if done % 2 == 0 else (False, True)):
                        if not play(watched):
                            break
                    if "inspector" in sup.processes:
                        sup.stop("inspector", forget=True)
                    if len(played) == 2:
                        done += 1
                        for watched, (took, count) in played.items():
                            times[watched].append(took)
                            steps[watched].append(count)
                print(f"  {done} rounds complete in {attempts} attempts")
                if not done:
                    raise SystemExit("no round completed")
                recorded = len(list((root / "rec").glob("*.mcap")))
                print(f"  recordings written: {recorded} (one per game with the inspector)")
            finally:
                probe.close()
        ratios = [w / o for w, o in zip(times[True], times[False])]
        with_, without = statistics.median(times[True]), statistics.median(times[False])
        print(f"  games {len(ratios)} each; median with {with_:.2f} s, without {without:.2f} s, "
              f"ratio of medians {with_ / without:.3f}; median of the {len(ratios)} paired "
              f"ratios {statistics.median(ratios):.3f} (range {min(ratios):.3f}-"
              f"{max(ratios):.3f}); steps with {sorted(set(steps[True]))}, without "
              f"{sorted(set(steps[False]))}; target <= 1.05")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=15)
    parser.add_argument("--events", type=int, default=50_000)
    parser.add_argument("--rate", type=float, default=12_000.0)
    parser.add_argument("--status-period", type=float, default=STATUS_NODE_PERIOD,
                        help="seconds between the flood's running statuses (default: the "
                             "executor's own throttle; 0: one per 100 events)")
    parser.add_argument("--part", choices=("fake", "flood", "game"), action="append",
                        help="run only these parts (repeatable; default: fake and flood)")
    parser.add_argument("--pairs", type=int, default=3, help="card pairs of the game (--part game)")
    parser.add_argument("--seed", type=int, default=3, help="the game's seed (--part game)")
    parser.add_argument("--game-timeout", type=float, default=180.0)
    args = parser.parse_args(argv)
    parts = set(args.part or ("fake", "flood"))
    if "game" in parts:
        game(args.rounds, args.pairs, args.seed, args.game_timeout)
        parts.discard("game")
        if not parts:
            return 0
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
                if "fake" in parts:
                    wall_times(probes, args.rounds)
                if "flood" in parts:
                    flood(flood_probe, urls["inspector_flood"], root / "rec", args.events,
                          args.rate, args.status_period)
                files = sorted((root / "rec" / "a").glob("*.mcap"))
                print(f"recordings of /bench_a: {len(files)} files")
            finally:
                for probe in [*probes.values(), flood_probe]:
                    probe.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
