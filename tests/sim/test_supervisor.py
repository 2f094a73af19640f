"""The process supervisor: readiness, one log per node, and no process left behind."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import taig_ros
from taig_ros.testing.waiting import wait_for
from taig_ros.tools.supervisor import NodeSpec, Supervisor, SupervisorError

# A "node" that ignores SIGINT, starts a grandchild, and announces itself.
STUBBORN = textwrap.dedent("""
    import signal, subprocess, sys, time
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(600)"])
    print("grandchild", child.pid, flush=True)
    print("node up", flush=True)
    time.sleep(600)
""")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie is dead for our purposes
        with open(f"/proc/{pid}/stat") as handle:
            return handle.read().split()[2] != "Z"
    except OSError:
        return False


def _grandchild(log_path) -> int:
    for line in log_path.read_text().splitlines():
        if line.startswith("grandchild"):
            return int(line.split()[1])
    raise AssertionError("no grandchild line in the log")


def test_stubborn_nodes_and_their_children_are_all_stopped(tmp_path):
    spec = NodeSpec("stubborn", [sys.executable, "-c", STUBBORN], ready_log="node up")
    with Supervisor(tmp_path, stop_timeout=1.0) as supervisor:
        managed = supervisor.start(spec)
        pid, grandchild = managed.pid, _grandchild(managed.log_path)
        assert _alive(pid) and _alive(grandchild)
        assert (tmp_path / "stubborn.log").read_text().startswith("$ ")
    assert not _alive(pid)
    assert not _alive(grandchild)


def test_a_node_that_exits_early_is_reported_with_its_log(tmp_path):
    spec = NodeSpec("broken", [sys.executable, "-c", "print('bad parameter'); raise SystemExit(2)"],
                    ready_log="never")
    with Supervisor(tmp_path) as supervisor, pytest.raises(SupervisorError,
                                                           match="bad parameter") as err:
        supervisor.start(spec)
    assert "status 2" in str(err.value)


def test_a_node_that_never_comes_up_times_out_and_is_stopped(tmp_path):
    spec = NodeSpec("silent", [sys.executable, "-c", "import time; time.sleep(600)"],
                    ready_log="up", ready_timeout=1.0)
    with Supervisor(tmp_path, stop_timeout=1.0) as supervisor:
        with pytest.raises(SupervisorError, match="not up within"):
            supervisor.start(spec)
        assert not supervisor.processes["silent"].alive()


def test_sigterm_to_the_supervisor_leaves_no_process_behind(tmp_path):
    script = tmp_path / "run.py"
    script.write_text(textwrap.dedent(f"""
        import sys, time
        from taig_ros.tools.supervisor import NodeSpec, Supervisor
        with Supervisor({str(tmp_path / 'logs')!r}, stop_timeout=1.0) as s:
            for name in ("a", "b"):
                m = s.start(NodeSpec(name, [sys.executable, "-c", {STUBBORN!r}],
                                     ready_log="node up"))
                print(name, m.pid, flush=True)
            print("ready", flush=True)
            time.sleep(600)
    """))
    repo = str(Path(taig_ros.__file__).resolve().parents[1])  # the script imports this tree
    python_path = os.pathsep.join(filter(None, [repo, os.environ.get("PYTHONPATH")]))
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": python_path})
    pids = []

    def started() -> bool:
        """Read the script's next line: its nodes' pids, then "ready"."""
        line = proc.stdout.readline()
        if line.startswith("ready"):
            return True
        pids.append(int(line.split()[1]))
        return False

    wait_for(started, 30, "the supervisor script to start its nodes", interval=0.001)
    assert len(pids) == 2
    pids += [_grandchild(tmp_path / "logs" / f"{n}.log") for n in ("a", "b")]
    assert all(_alive(p) for p in pids)
    proc.send_signal(signal.SIGTERM)
    # SIGTERM becomes KeyboardInterrupt: the supervisor tears down, then exits as interrupted.
    assert proc.wait(20) in (-signal.SIGINT, 130)
    wait_for(lambda: not any(_alive(p) for p in pids), 5,
             lambda: f"every process to end; alive: {[p for p in pids if _alive(p)]}")


def test_ros_args_and_the_equivalent_ros2_run_line():
    spec = NodeSpec("pepper_sim", "robot_sim", "/pepper", {"robot": "pepper", "fast": True,
                                                           "rate": 2.5})
    assert spec.ros_args() == ["--ros-args", "-r", "__ns:=/pepper", "-p", "robot:=pepper",
                               "-p", "fast:=true", "-p", "rate:=2.5"]
    assert spec.ros2_run_line() == ("ros2 run taig_ros robot_sim --ros-args -r __ns:=/pepper "
                                    "-p robot:=pepper -p fast:=true -p rate:=2.5")
    with pytest.raises(SupervisorError, match=r"x: unknown executable 'no_such_program_here'; "
                                              r"taig_ros provides .*robot_sim"):
        NodeSpec("x", "no_such_program_here").command()
    with pytest.raises(SupervisorError, match="letters"):
        NodeSpec("bad name", "robot_sim")


def test_an_entry_point_runs_with_this_interpreter_and_its_name_as_argv0(tmp_path):
    spec = NodeSpec("cli", "taig", arguments=["--help"])  # any entry point of the package
    command = spec.command()
    assert command[:2] == [sys.executable, "-c"] and "taig_core.cli" in command[2]
    with Supervisor(tmp_path) as supervisor:
        managed = supervisor.start(spec, wait=False)
        assert managed.process.wait(60) in (0, 2)
    log = managed.log()
    assert log.startswith("$ ") and "\n# ros2 run taig_ros taig --ros-args" in log
    assert "usage: taig" in managed.output()


def test_the_environment_of_every_node(monkeypatch):
    from taig_ros.tools.supervisor import node_environment

    monkeypatch.setenv("ROS_LOCALHOST_ONLY", "1")
    monkeypatch.delenv("ROS_AUTOMATIC_DISCOVERY_RANGE", raising=False)
    env = node_environment(42, base=dict(os.environ))
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert "ROS_LOCALHOST_ONLY" not in env
    assert (env["ROS_DOMAIN_ID"], env["PYTHONUNBUFFERED"]) == ("42", "1")
