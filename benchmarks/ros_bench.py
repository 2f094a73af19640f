"""ROS round-trip benchmark: raw Trigger service vs. a proxied primitive call vs. a dialogue turn.

One run, two processes. The *server* process (this script with ``--serve``) spins, on one
MultiThreadedExecutor: a primitive server for the fake Pepper in ``/bench``, a plain
``std_srvs/Trigger`` service, and an interactive manager over ``/bench``. The *client* process
(this script) measures, interleaving the three in rounds so both see the same machine load:

(a) a raw ``std_srvs/Trigger`` round trip (call_async + event, no spin_until_future_complete);
(b) a remote primitive call through :class:`taig_ros.remote_library.LibraryClient` (what the
    executor's proxy library does for every node);
(c) an utterance ("say hello") to the interactive manager until its reply arrives — the IM
    matches the utterance, runs the primitive remotely and answers. The speech side here takes
    replies on a private node it spins itself, as the proxy does.

It prints the median and p99 of each, and the ratio of medians b/a. Targets: b/a <= 1.5 and
(c) median <= 10 ms.

    .venv/bin/python benchmarks/ros_bench.py [--rounds 400]
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time

NAMESPACE = "/bench"
TRIGGER = "/bench_trigger"
READY = "BENCH SERVER READY"


def _env() -> None:
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ.pop("ROS_LOCALHOST_ONLY", None)
    os.environ.setdefault("ROS_DOMAIN_ID", str(160 + os.getpid() % 60))


def serve(graph_dir: str) -> None:
    """The server process: primitive server + Trigger service + interactive manager."""
    from taig_ros.runtime import configure_environment

    configure_environment()
    import rclpy
    from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from std_srvs.srv import Trigger

    from taig_ros.interactive_manager_node import InteractiveManagerNode
    from taig_ros.primitive_server import PrimitiveServer
    from taig_ros.testing.fake_robots import FakePepperLibrary, FakeRobotMemory

    rclpy.init()
    server = PrimitiveServer(FakePepperLibrary(), FakeRobotMemory(), namespace=NAMESPACE)
    trigger = Node("bench_trigger_server")

    def on_trigger(request, response):
        response.success = True
        response.message = "ok"
        return response

    trigger.create_service(Trigger, TRIGGER, on_trigger)
    im = InteractiveManagerNode(namespace=NAMESPACE, parameter_overrides=[
        Parameter("library", value=NAMESPACE), Parameter("graph_dir", value=graph_dir)])
    executor = MultiThreadedExecutor(num_threads=8)
    for node in (server, trigger, im):
        executor.add_node(node)
    print(READY, flush=True)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        im.close()
        executor.shutdown(timeout_sec=2)
        rclpy.try_shutdown()


def _summary(name: str, samples: list[float]) -> tuple[float, float]:
    ordered = sorted(samples)
    median = statistics.median(ordered)
    p99 = ordered[min(len(ordered) - 1, int(0.99 * len(ordered)))]
    print(f"{name:<44} median {median * 1e3:7.3f} ms   p99 {p99 * 1e3:7.3f} ms   n={len(ordered)}")
    return median, p99


def measure(rounds: int) -> int:
    """The client process."""
    from taig_ros.runtime import SpinThread, configure_environment

    configure_environment()
    import rclpy
    from rclpy.callback_groups import ReentrantCallbackGroup
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from std_msgs.msg import String
    from std_srvs.srv import Trigger

    from taig_interfaces_py import names
    from taig_ros.remote_library import LibraryClient

    rclpy.init()
    node = Node("bench_client")
    group = ReentrantCallbackGroup()
    trigger = node.create_client(Trigger, TRIGGER, callback_group=group)
    client = LibraryClient(node, NAMESPACE, call_timeout=5.0, callback_group=group)
    replies: list[str] = []
    got_reply = threading.Event()

    def on_reply(msg: String) -> None:
        replies.append(msg.data)
        got_reply.set()

    utter = node.create_publisher(String, f"{NAMESPACE}/{names.DIALOGUE_UTTERANCE.name}",
                                  names.DIALOGUE_UTTERANCE.qos.to_profile())
    # like the proxy, the speech side takes its replies itself: a private node it spins
    inbox = Node("_bench_replies", context=node.context, start_parameter_services=False)
    reply_sub = inbox.create_subscription(
        String, f"{NAMESPACE}/{names.DIALOGUE_REPLY.name}", on_reply,
        names.DIALOGUE_REPLY.qos.to_profile())
    inbox_executor = SingleThreadedExecutor(context=node.context)
    inbox_executor.add_node(inbox)
    spin = SpinThread([node], num_threads=4)
    try:
        if not trigger.wait_for_service(timeout_sec=20.0):
            print("error: the Trigger service did not appear", file=sys.stderr)
            return 1
        if client.wait_for_description(20.0) is None:
            print("error: no library description from the server", file=sys.stderr)
            return 1
        deadline = time.monotonic() + 20.0
        while (utter.get_subscription_count() == 0 or reply_sub.get_publisher_count() == 0
               or not client.server_present()) and time.monotonic() < deadline:
            time.sleep(0.05)

        def call_trigger() -> None:
            done = threading.Event()
            future = trigger.call_async(Trigger.Request())
            future.add_done_callback(lambda _f: done.set())
            if not done.wait(5.0):
                raise RuntimeError("Trigger call timed out")

        def call_primitive() -> None:
            client.call("inc_counter", ())

        def dialogue_turn() -> None:
            got_reply.clear()
            replies.clear()
            utter.publish(String(data="say hello"))
            end = time.monotonic() + 5.0
            while not got_reply.is_set():
                if time.monotonic() > end:
                    raise RuntimeError("no reply from the interactive manager")
                inbox_executor.spin_once(timeout_sec=0.1)

        # warm up every path (discovery, first-call costs)
        for _ in range(20):
            call_trigger()
            call_primitive()
            dialogue_turn()
        if not replies or "say" not in replies[-1].lower():
            print(f"error: unexpected reply {replies!r}", file=sys.stderr)
            return 1
        samples: dict[str, list[float]] = {"a": [], "b": [], "c": []}
        for _ in range(rounds):
            for key, fn in (("a", call_trigger), ("b", call_primitive), ("c", dialogue_turn)):
                start = time.perf_counter()
                fn()
                samples[key].append(time.perf_counter() - start)
        print(f"ROS round trips, {rounds} rounds, interleaved (RMW "
              f"{os.environ.get('RMW_IMPLEMENTATION', 'default')}, domain "
              f"{os.environ['ROS_DOMAIN_ID']})")
        a, _ = _summary("(a) raw std_srvs/Trigger round trip", samples["a"])
        b, _ = _summary("(b) remote primitive call via the proxy", samples["b"])
        c, _ = _summary("(c) utterance -> reply (interactive manager)", samples["c"])
        ratio = b / a
        print(f"ratio b/a (medians): {ratio:.2f}   target <= 1.5: {'met' if ratio <= 1.5 else 'MISSED'}")
        print(f"(c) median {c * 1e3:.3f} ms   target <= 10 ms: {'met' if c <= 0.010 else 'MISSED'}"
              f"   (c/a = {c / a:.2f}: two round trips, utterance->reply and the primitive call)")
        if hasattr(os, "getloadavg"):
            print(f"machine load while measuring: {os.getloadavg()[0]:.2f} (1 min) on "
                  f"{os.cpu_count()} cores")
        return 0
    finally:
        spin.stop()
        inbox_executor.shutdown(timeout_sec=1.0)
        inbox.destroy_node()
        node.destroy_node()
        rclpy.try_shutdown()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=400)
    parser.add_argument("--serve", metavar="GRAPH_DIR", help=argparse.SUPPRESS)
    options = parser.parse_args()
    _env()
    if options.serve:
        serve(options.serve)
        return 0
    with tempfile.TemporaryDirectory(prefix="ros_bench_") as graph_dir:
        server = subprocess.Popen(
            [sys.executable, os.path.abspath(__file__), "--serve", graph_dir],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, env=os.environ.copy())
        try:
            line = server.stdout.readline()
            if READY not in line:
                print("error: the server process did not start", file=sys.stderr)
                return 1
            return measure(options.rounds)
        finally:
            server.terminate()
            try:
                server.wait(timeout=10)
            except subprocess.TimeoutExpired:
                server.kill()


if __name__ == "__main__":
    raise SystemExit(main())
