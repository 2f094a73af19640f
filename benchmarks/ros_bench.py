"""ROS round trips of the TAIG nodes beside plain rclpy, every path between separate processes.

Processes (all started here through the project's one launcher, :mod:`taig_ros.tools.supervisor`,
all on loopback in one private ROS domain):

* a plain-rclpy *baseline* server (this script with ``--baseline-server``): a String echo and a
  ``std_srvs/Trigger`` service on one SingleThreadedExecutor — what a careful rclpy user writes;
* a plain-rclpy *relay* (``--baseline-relay``), one SingleThreadedExecutor: on a String it
  publishes one to the baseline's second echo, and on that echo's answer it replies — the hops
  of a dialogue turn (client -> relay -> server -> relay -> client), with the continuation in
  the callback that delivers the answer, as a careful rclpy user writes a node that must ask
  another before it answers;
* a ``primitive_server`` (the real node) serving the fake Pepper in ``/bench``;
* an ``interactive_manager`` (the real node) over ``/bench``, in a process of its own;
* the composed *robot process* (``primitive_server --ros-args -p dialogue:=true``) in
  ``/bench_robot``: a second fake Pepper server with the robot's interactive manager hosted on
  the same executor, using the server's library and memory directly;
* for the halt measurement: a ``primitive_server`` in ``/bench_pepper`` hosting the simulated
  Pepper's memory (``sim_robots.tasks.matching_game.pepper:PepperMemory``) with a ``drive_for`` primitive, and an
  ``executor`` pointed at it;
* with ``--load N``: N CPU-bound processes (busy loops), as a robot computer running perception
  and a simulator has.

The client (this process) spins one SingleThreadedExecutor in a background thread and measures
from its main thread, interleaving the paths round by round (in a shuffled order each round) so
all see the same machine:

(a) plain rclpy String ping-pong (publish, wait for the echo);
(b) plain rclpy Trigger call (``call_async`` + an event);
(c) a proxied primitive call (:class:`taig_ros.transport.remote_library.LibraryClient`, what the
    executor's proxy library does for every node of a graph);
(c') the proxied call the utterance below makes: ``say hello`` (the fake robot publishes
    what it says on ``<ns>/said``, which this client hears, as a speech listener would);
(d) utterance -> reply ("say hello": the manager matches it with the regex the server's
    description carries, calls the fake robot's ``say`` on the server and answers — two round
    trips, so (a)+(c') is printed as its floor), manager and server in separate processes;
(r) the same utterance -> reply to the robot process: one round trip between processes (the
    client and the robot), the primitive called in-process — its floor is (a) plus the say
    primitive's own work;
(g) plain rclpy through the relay (the dialogue turn's four hops and three processes, with no
    dialogue, matching or JSON: the plain-rclpy counterpart of (d));
(e) the same primitive call while a 60 s primitive runs on the same server (long primitives
    must not block other calls);
(f) halt -> stopped: ``executor/halt`` during a 60 s ``drive_for`` of the simulated Pepper,
    until the base is commanded to zero velocity on ``cmd_vel`` (what the simulated base obeys
    at its next physics step), and until the run is reported cancelled.

Targets (issue 14): (c) median <= 1.5x the raw round trip (b), (d) <= 2x (b) — met by (r), the
composed robot process — each p99 <= 5x its own median, (f) <= 200 ms. (g)/(b) shows what plain rclpy itself reaches on the turn's hops. It takes about a minute (more under load).

    .venv/bin/python benchmarks/ros_bench.py [--rounds 300] [--load 2] [--halts 5]
"""
from __future__ import annotations

import argparse
import os
import random
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

from taig_core import ActionPrimitive, BasePrimitiveLibrary, Outcome
from taig_ros.runtime import choose_domain, configure_environment

HERE = Path(__file__).resolve().parent
NS = "/bench"
ROBOT_NS = "/bench_robot"
PEPPER_NS = "/bench_pepper"
EXEC_NS = "/bench_exec"
ECHO_IN, ECHO_OUT, TRIGGER = "/bench_ping", "/bench_pong", "/bench_trigger"
RELAY_IN, RELAY_OUT = "/bench_relay_in", "/bench_relay_out"
RELAYED_IN, RELAYED_OUT = "/bench_relayed_ping", "/bench_relayed_pong"
READY = "BASELINE READY"
FAKES = "taig_ros.testing.fake_robots"
START_TIMEOUT = 120.0


class DriveLibrary(BasePrimitiveLibrary):
    """The simulated Pepper's base as one primitive, ``drive_for seconds vx wz``; halt aware,
    as :meth:`sim_robots.tasks.matching_game.pepper.PepperMemory.drive_for` follows the call's cancel token."""

    def library_name(self) -> str:
        return "Bench_Drive_Library"

    def list_action_primitives(self) -> list:
        return [ActionPrimitive("drive_for", self.drive_for, "Drive For",
                                "Drive the base with a constant twist for some seconds.")]

    def list_conditional_primitives(self) -> list:
        return []

    @staticmethod
    def drive_for(memory: Any, seconds: Any, vx: Any = 0.0, wz: Any = 0.0) -> None:
        memory.drive_for(float(seconds), vx=float(vx), wz=float(wz))


def _environment() -> dict[str, str]:
    env = dict(os.environ)
    configure_environment(env)
    choose_domain(env)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(HERE), env.get("PYTHONPATH")]))
    os.environ.update(env)
    return env


def _spin_plain(node: Any) -> None:
    """Say ready, then spin ``node`` on one SingleThreadedExecutor until shut down."""
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

    executor = SingleThreadedExecutor()
    executor.add_node(node)
    print(READY, flush=True)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()


def baseline_server() -> None:
    """Plain rclpy: a String echo and a Trigger service, one SingleThreadedExecutor."""
    import rclpy
    from rclpy.node import Node
    from std_msgs.msg import String
    from std_srvs.srv import Trigger

    rclpy.init()
    node = Node("bench_baseline")
    for inbox, outbox in ((ECHO_IN, ECHO_OUT), (RELAYED_IN, RELAYED_OUT)):
        pong = node.create_publisher(String, outbox, 10)
        node.create_subscription(String, inbox, pong.publish, 10)

    def on_trigger(_request: Any, response: Any) -> Any:
        response.success = True
        return response

    node.create_service(Trigger, TRIGGER, on_trigger)
    _spin_plain(node)


def baseline_relay() -> None:
    """Plain rclpy: ask the baseline's second echo on each message, answer on its echo."""
    import rclpy
    from rclpy.node import Node
    from std_msgs.msg import String

    rclpy.init()
    node = Node("bench_relay")
    ask = node.create_publisher(String, RELAYED_IN, 10)
    answer = node.create_publisher(String, RELAY_OUT, 10)
    node.create_subscription(String, RELAY_IN, ask.publish, 10)
    node.create_subscription(String, RELAYED_OUT, answer.publish, 10)
    _spin_plain(node)


def _write_graphs(directory: Path) -> None:
    from taig_core import Graph, save_graph

    g = Graph("drive60")
    g.add_action("drive_for", args=[60.0, 0.0, 0.5])
    save_graph(directory / "drive60.yaml", g)


def _stats(samples: list[float]) -> tuple[float, float]:
    ordered = sorted(samples)
    return statistics.median(ordered), ordered[min(len(ordered) - 1, int(0.99 * len(ordered)))]


class Client:
    """The measuring side: one node, one spinning thread; waits on events."""

    def __init__(self) -> None:
        import rclpy
        from geometry_msgs.msg import Twist
        from rclpy.node import Node
        from std_msgs.msg import String
        from std_srvs.srv import Trigger

        from taig_interfaces_py import names
        from taig_ros.runtime import SpinThread
        from taig_ros.testing.probe import Probe
        from taig_ros.transport.remote_library import LibraryClient

        rclpy.init()
        self.String, self.Trigger = String, Trigger
        self.node = Node("bench_client")
        self.echo = self.node.create_publisher(String, ECHO_IN, 10)
        self.echoed = threading.Event()
        self.node.create_subscription(String, ECHO_OUT, lambda _m: self.echoed.set(), 10)
        self.relay = self.node.create_publisher(String, RELAY_IN, 10)
        self.relayed = threading.Event()
        self.node.create_subscription(String, RELAY_OUT, lambda _m: self.relayed.set(), 10)
        self.trigger = self.node.create_client(Trigger, TRIGGER)
        self.library = LibraryClient(self.node, NS, call_timeout=10.0)
        self.replied = threading.Event()
        self.replies: list[str] = []
        self.utter = {}  # namespace -> utterance publisher
        for ns in (NS, ROBOT_NS):
            self.utter[ns] = self.node.create_publisher(
                String, f"{ns}/{names.DIALOGUE_UTTERANCE.name}",
                names.DIALOGUE_UTTERANCE.qos.to_profile())
            self.node.create_subscription(String, f"{ns}/{names.DIALOGUE_REPLY.name}",
                                          self._on_reply, names.DIALOGUE_REPLY.qos.to_profile())
            # the fake robot speaks on <ns>/said (and waits for a listener): listen
            self.node.create_subscription(String, f"{ns}/said", lambda _m: None, 100)
        self.twists: list[tuple[float, float]] = []  # (time, |velocity|)
        self.twist_cond = threading.Condition()
        self.node.create_subscription(Twist, f"{PEPPER_NS}/cmd_vel", self._on_twist, 10)
        self.spin = SpinThread([self.node])
        self.probe = Probe(int(os.environ["ROS_DOMAIN_ID"]), EXEC_NS)

    def _on_reply(self, msg: Any) -> None:
        self.replies.append(msg.data)
        self.replied.set()

    def _on_twist(self, msg: Any) -> None:
        speed = abs(msg.linear.x) + abs(msg.linear.y) + abs(msg.angular.z)
        with self.twist_cond:
            self.twists.append((time.perf_counter(), speed))
            self.twist_cond.notify_all()

    def wait_ready(self) -> None:
        deadline = time.monotonic() + START_TIMEOUT
        checks = {
            "the baseline echo": lambda: self.echo.get_subscription_count() > 0,
            "the baseline Trigger": lambda: self.trigger.service_is_ready(),
            "the baseline relay": lambda: self.relay.get_subscription_count() > 0
            and self.relayed_ready(),
            "the primitive server": lambda: self.library.description is not None
            and self.library.server_present(),
            "the interactive manager": lambda: self.utter[NS].get_subscription_count() > 0,
            "the robot process": lambda: self.utter[ROBOT_NS].get_subscription_count() > 0,
        }
        for what, ready in checks.items():
            while not ready():
                if time.monotonic() > deadline:
                    raise SystemExit(f"error: {what} did not come up")
                time.sleep(0.05)

    # --- the measured paths ----------------------------------------------------------------
    def ping(self) -> None:
        self.echoed.clear()
        self.echo.publish(self.String(data="ping"))
        if not self.echoed.wait(10):
            raise RuntimeError("no echo")

    def relayed_ready(self) -> bool:
        """True once a message goes through the relay and back (all its hops matched)."""
        self.relayed.clear()
        self.relay.publish(self.String(data="ping"))
        return self.relayed.wait(0.5)

    def relayed_ping(self) -> None:
        self.relayed.clear()
        self.relay.publish(self.String(data="ping"))
        if not self.relayed.wait(10):
            raise RuntimeError("no answer through the relay")

    def trigger_call(self) -> None:
        done = threading.Event()
        future = self.trigger.call_async(self.Trigger.Request())
        future.add_done_callback(lambda _f: done.set())
        if not done.wait(10):
            raise RuntimeError("Trigger call timed out")

    def primitive(self) -> None:
        self.library.call("inc_counter", ())

    def say(self) -> None:
        self.library.call("say", ("hello",))

    def utterance(self, ns: str = NS) -> None:
        self.replied.clear()
        self.replies.clear()
        self.utter[ns].publish(self.String(data="say hello"))
        if not self.replied.wait(10):
            raise RuntimeError(f"no reply from the interactive manager in {ns}")

    def robot_utterance(self) -> None:
        self.utterance(ROBOT_NS)

    def close(self) -> None:
        self.probe.close()
        self.spin.stop()
        self.library.close()
        self.node.destroy_node()
        import rclpy

        rclpy.try_shutdown()


def measure_round_trips(client: Client, rounds: int) -> dict[str, list[float]]:
    paths = {"a": client.ping, "b": client.trigger_call, "c": client.primitive,
             "c'": client.say, "d": client.utterance, "r": client.robot_utterance,
             "g": client.relayed_ping}
    for _ in range(20):  # warm up every path (discovery, first-call costs)
        for key, fn in paths.items():
            fn()
            if key in "dr" and (not client.replies or "Executed" not in client.replies[-1]):
                raise SystemExit(f"error: unexpected reply to ({key}) {client.replies!r}")
    samples: dict[str, list[float]] = {key: [] for key in paths}
    order = list(paths)
    shuffle = random.Random(14).shuffle
    for _ in range(rounds):
        shuffle(order)  # no path always runs right after the dialogue turn's leftover work
        for key in order:
            start = time.perf_counter()
            paths[key]()
            samples[key].append(time.perf_counter() - start)
    return samples


def measure_during_long_primitive(client: Client, rounds: int) -> list[float]:
    """Primitive calls while a 60 s primitive runs on the same server (then cancelled)."""
    from taig_core import CancelToken
    from taig_core.cancel import reset_current, set_current

    token = CancelToken()
    started = threading.Event()
    outcome: list[Any] = []

    def long_call() -> None:
        previous = set_current(token)
        started.set()
        try:
            outcome.append(client.library.call("sleep", (60.0,), timeout=70.0))
        except Exception as exc:  # noqa: BLE001 - the cancel ends it
            outcome.append(exc)
        finally:
            reset_current(previous)

    thread = threading.Thread(target=long_call, daemon=True)
    thread.start()
    started.wait()
    time.sleep(0.2)
    samples = []
    for _ in range(rounds):
        start = time.perf_counter()
        client.primitive()
        samples.append(time.perf_counter() - start)
    token.cancel(Outcome.CANCELLED, "benchmark done")
    thread.join(10)
    if thread.is_alive():
        raise SystemExit("error: the 60 s primitive was not cancelled on the server")
    return samples


def measure_halt(client: Client, halts: int) -> tuple[list[float], list[float]]:
    """executor/halt during a 60 s drive_for: until cmd_vel is zero, until the run ended."""
    probe = client.probe
    to_zero: list[float] = []
    to_end: list[float] = []
    for _ in range(halts):
        with client.twist_cond:
            client.twists.clear()
        after = probe.run("drive60")
        running = probe.wait_status(lambda s, a=after: s.seq > a[0] and s.state == "running"
                                    and s.graph == "drive60", 30.0)
        if running is None:
            raise SystemExit(f"error: drive60 did not start: {probe.latest_status()}")
        with client.twist_cond:
            if not client.twist_cond.wait_for(lambda: any(v > 0 for _, v in client.twists), 20):
                raise SystemExit("error: the base was never commanded to move")
        time.sleep(0.3)
        halted = time.perf_counter()
        response = probe.halt()
        if response is None or not response.success:
            raise SystemExit(f"error: halt refused: {response}")
        with client.twist_cond:
            if not client.twist_cond.wait_for(
                    lambda h=halted: any(t > h and v == 0 for t, v in client.twists), 10):
                raise SystemExit("error: the base was not stopped within 10 s of the halt")
            stopped = next(t for t, v in client.twists if t > halted and v == 0)
        status = probe.wait_outcome(run_id=running.run_id, timeout=10.0)
        ended = time.perf_counter()
        if status is None or status.last_outcome != Outcome.CANCELLED:
            raise SystemExit(f"error: the halted run ended as {status}")
        to_zero.append(stopped - halted)
        to_end.append(ended - halted)
    return to_zero, to_end


def report(samples: dict[str, list[float]], during: list[float], halt: tuple | None,
           rounds: int, load: int) -> None:
    rows = [
        ("a", "plain rclpy String ping-pong (ST both sides)"),
        ("b", "plain rclpy std_srvs/Trigger (ST both sides)"),
        ("c", "proxied primitive call (LibraryClient -> server)"),
        ("c'", "(c) of say hello, the utterance's primitive"),
        ("d", "utterance -> reply, IM and server 2 processes"),
        ("r", "utterance -> reply, robot process (IM+server)"),
        ("g", "plain rclpy relay: (d)'s hops, no dialogue"),
        ("e", "(c) while a 60 s primitive runs on the server"),
    ]
    stats = {key: _stats(samples[key]) for key in samples}
    stats["e"] = _stats(during)
    ping, trig = stats["a"][0], stats["b"][0]
    load_text = f"{load} CPU-bound processes started by the benchmark" if load else "no added load"
    print(f"\nROS round trips, separate processes, {rounds} interleaved rounds ({load_text}; "
          f"RMW {os.environ.get('RMW_IMPLEMENTATION', 'default')}, domain "
          f"{os.environ['ROS_DOMAIN_ID']})")
    print(f"{'path':<52} {'median ms':>9} {'p99 ms':>8} {'p99/med':>7} {'/ ping':>7} "
          f"{'/ Trig':>7}")
    for key, label in rows:
        median, p99 = stats[key]
        print(f"{'(' + key + ')':<4} {label:<47} {median * 1e3:9.3f} {p99 * 1e3:8.3f} {p99 / median:7.1f} "
              f"{median / ping:7.2f} {median / trig:7.2f}")

    def verdict(ok: bool) -> str:
        return "met" if ok else "MISSED"

    c, d, r = stats["c"][0], stats["d"][0], stats["r"][0]
    print(f"targets: (c) <= 1.5x Trigger: {c / trig:.2f} {verdict(c / trig <= 1.5)};  "
          f"utterance <= 2x Trigger: (r) robot process {r / trig:.2f} {verdict(r / trig <= 2.0)}, "
          f"(d) separate processes {d / trig:.2f} {verdict(d / trig <= 2.0)};  p99 <= 5x median: "
          + ", ".join(f"({k}) {stats[k][1] / stats[k][0]:.1f} {verdict(stats[k][1] <= 5 * stats[k][0])}"
                      for k in "cdr")
          + "  (plain rclpy here: " + ", ".join(f"({k}) {stats[k][1] / stats[k][0]:.1f}"
                                              for k in "ab") + ")")
    a, say, g = stats["a"][0], stats["c'"][0], stats["g"][0]
    print(f"(d) is two round trips, the utterance's and its primitive's: (a)+(c') = "
          f"{(a + say) * 1e3:.3f} ms = {(a + say) / trig:.2f}x Trigger; plain rclpy on the same "
          f"four hops, (g), takes {g / trig:.2f}x Trigger; the dialogue turn costs "
          f"{(d - g) * 1e3:.3f} ms ({d / g:.2f}x) beyond it, of which (c')-(c) = "
          f"{(say - c) * 1e3:.3f} ms is the say primitive's own (its speech message)")
    print(f"(r) is one round trip between processes: (r)-(a) = {(r - a) * 1e3:.3f} ms is the "
          f"turn in the robot process, the say primitive's own work included")
    if halt is not None:
        to_zero, to_end = halt
        print(f"(f) halt -> base commanded to zero velocity: median {statistics.median(to_zero) * 1e3:.0f} ms, "
              f"max {max(to_zero) * 1e3:.0f} ms (n={len(to_zero)}; target <= 200 ms: "
              f"{verdict(max(to_zero) <= 0.2)})")
        print(f"    halt -> run reported cancelled:        median {statistics.median(to_end) * 1e3:.0f} ms, "
              f"max {max(to_end) * 1e3:.0f} ms")
    if hasattr(os, "getloadavg"):
        print(f"machine load while measuring: {os.getloadavg()[0]:.2f} (1 min) on "
              f"{os.cpu_count()} cores")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=300, help="interleaved rounds (300)")
    parser.add_argument("--load", type=int, default=0, metavar="N",
                        help="start N CPU-bound processes while measuring (0)")
    parser.add_argument("--halts", type=int, default=5, help="halt measurements (5; 0 skips)")
    parser.add_argument("--baseline-server", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--baseline-relay", action="store_true", help=argparse.SUPPRESS)
    options, _ros_args = parser.parse_known_args()  # the launcher appends --ros-args
    env = _environment()
    if options.baseline_server:
        baseline_server()
        return 0
    if options.baseline_relay:
        baseline_relay()
        return 0
    from taig_ros.tools.supervisor import NodeSpec, Supervisor

    client = None
    with tempfile.TemporaryDirectory(prefix="ros_bench_") as tmp:
        graph_dir, logs = Path(tmp) / "graphs", Path(tmp)
        graph_dir.mkdir()
        _write_graphs(graph_dir)
        supervisor = Supervisor(logs, domain_id=int(env["ROS_DOMAIN_ID"]), handle_signals=False,
                                env={"PYTHONPATH": env["PYTHONPATH"]})

        def node(label: str, executable: str, namespace: str, **params: Any) -> None:
            supervisor.start(NodeSpec(label, executable, namespace, params), wait=False)

        try:
            baseline = supervisor.start(NodeSpec(
                "baseline", [sys.executable, __file__, "--baseline-server"],
                ready_log=READY, ready_timeout=START_TIMEOUT), wait=False)
            relay = supervisor.start(NodeSpec(
                "relay", [sys.executable, __file__, "--baseline-relay"],
                ready_log=READY, ready_timeout=START_TIMEOUT), wait=False)
            node("server", "primitive_server", NS, library=f"{FAKES}:FakePepperLibrary",
                 memory=f"{FAKES}:FakeRobotMemory")
            node("im", "interactive_manager", NS, library=NS, graph_dir=str(graph_dir))
            node("robot", "primitive_server", ROBOT_NS, library=f"{FAKES}:FakePepperLibrary",
                 memory=f"{FAKES}:FakeRobotMemory", dialogue=True,
                 **{"dialogue.graph_dir": str(graph_dir)})
            if options.halts:
                node("pepper", "primitive_server", PEPPER_NS, library="ros_bench:DriveLibrary",
                     memory="sim_robots.tasks.matching_game.pepper:PepperMemory")
                node("executor", "executor", EXEC_NS, library=PEPPER_NS,
                     graph_dir=str(graph_dir))
            supervisor.wait_ready(baseline)
            supervisor.wait_ready(relay)
            client = Client()
            client.wait_ready()
            for i in range(options.load):  # CPU-bound: SIGINT from the launcher ends them
                supervisor.start(NodeSpec(f"load{i + 1}",
                                          [sys.executable, "-c", "while True: pass"]))
            if options.load:
                time.sleep(1.0)
            samples = measure_round_trips(client, options.rounds)
            during = measure_during_long_primitive(client, max(20, options.rounds // 5))
            halt = measure_halt(client, options.halts) if options.halts else None
            report(samples, during, halt, options.rounds, options.load)
            return 0
        except SystemExit as exc:
            for label, process in supervisor.processes.items():
                print(f"--- {label} ---\n{process.log()[-2000:]}", file=sys.stderr)
            raise exc
        finally:
            if client is not None:
                client.close()
            supervisor.shutdown()


if __name__ == "__main__":
    raise SystemExit(main())
