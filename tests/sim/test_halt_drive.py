"""Preemption reaches the simulated robot: a halt during a 60 s drive stops Pepper's base.

The simulated Pepper, a primitive server hosting its memory with ``drive_for``
(:class:`sim_robots.tasks.matching_game.pepper.PepperDriveLibrary`) and an executor, under the supervisor. The
simulator's ``odom`` says whether the base moves. A ``drive_for`` that ignored its cancel token
would keep commanding the base for the full 60 s, long past every wait here (the simulator's
own cmd_vel timeout stops a base only once the commands go quiet). Event waits; nothing timed.
"""
from __future__ import annotations

import pytest

from taig_core import Graph, save_graph

pytestmark = pytest.mark.ros


def test_halt_and_halt_subtask_stop_the_simulated_base_and_a_parent_goes_on(tmp_path, out_dir):
    import threading

    from nav_msgs.msg import Odometry

    from sim_robots.tasks.matching_game.runner import executor_spec, game_node_specs
    from taig_ros.testing.context import process_domain
    from taig_ros.testing.probe import Probe
    from taig_ros.tools.supervisor import NodeSpec, Supervisor

    graphs = tmp_path / "graphs"
    graphs.mkdir()
    drive = Graph("drive60")
    drive.add_action("drive_for", args=[60.0, 0.1, 0.3])
    save_graph(graphs / "drive60.yaml", drive)
    parent = Graph("errand")  # a parent that goes on after its driving subtask is halted
    parent.add_action("run_ig", args=["drive60"])
    parent.add_action("drive_for", args=[0.0])
    save_graph(graphs / "errand.yaml", parent)

    specs = [game_node_specs("pepper", seed=3, out_dir=str(out_dir))[0],
             NodeSpec("pepper_server", "primitive_server", "/pepper",
                      {"library": "sim_robots.tasks.matching_game.pepper:PepperDriveLibrary",
                       "memory": "sim_robots.tasks.matching_game.pepper:PepperMemory"},
                      node_name="primitive_server", ready_timeout=90.0),
             executor_spec("/pepper", str(graphs))]
    with Supervisor(out_dir / "logs", handle_signals=False) as supervisor:
        supervisor.start_all(specs)
        probe = Probe(process_domain())
        moving = threading.Event()
        still = threading.Event()

        def on_odom(msg) -> None:
            t = msg.twist.twist
            (moving if t.linear.x or t.angular.z else still).set()

        probe.node.create_subscription(Odometry, "/pepper/odom", on_odom, 10,
                                       callback_group=probe.group)
        try:
            def run_until_driving(graph: str):
                # asked again (up to ten times 10 s): the server's description may not be there
                running = probe.start(graph, 100.0)
                assert running is not None, probe.latest_status()
                moving.clear()
                assert moving.wait(20.0), "the simulated base never moved"
                return running

            # executor/halt: the whole run is cancelled and the base stops
            running = run_until_driving("drive60")
            assert probe.halt().success
            status = probe.wait_outcome(run_id=running.run_id, timeout=20.0)
            assert status is not None and status.last_outcome == "cancelled", status
            still.clear()
            assert still.wait(10.0), "the simulated base still moves after the halt"

            # executor/halt_subtask: the driving subtask stops, the parent completes
            running = run_until_driving("errand")
            response = probe.halt(subtask=True)
            assert response.success and "drive60" in response.message, response
            status = probe.wait_outcome(run_id=running.run_id, timeout=20.0)
            assert status is not None and status.last_outcome == "completed", status
            assert any(e.run_id == running.run_id and e.kind == "halted"
                       and e.graph == "drive60" for e in list(probe.events))
            still.clear()
            assert still.wait(10.0)
        finally:
            probe.close()
