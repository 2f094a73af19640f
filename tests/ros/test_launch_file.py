"""ROS 2 YAML launch files under the supervisor: the shipped demo fleet, and clear errors."""
from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from taig_ros.tools.launch_file import (
    LaunchError,
    load_launch,
    package_share,
    split_launch_arguments,
)
from taig_ros.tools.supervisor import entry_points, main

ROOT = Path(__file__).resolve().parents[2]
DEMO = ROOT / "config" / "launch" / "matching_game.launch.yaml"


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "fleet.launch.yaml"
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def test_the_entry_points_are_the_package_metadata():
    from importlib.metadata import distribution

    listed = {ep.name: ep.value for ep in distribution("taig_ros").entry_points
              if ep.group == "console_scripts"}
    assert entry_points() == listed
    assert {"robot_sim", "human_partner", "primitive_server", "executor",
            "interactive_manager"} <= set(listed)


def test_the_shipped_demo_fleet_is_the_one_the_game_runner_starts():
    pytest.importorskip("pybullet")
    from sim_robots.robots.profiles import robot_names
    from sim_robots.tasks.matching_game.runner import executor_spec, game_node_specs

    launched = load_launch(DEMO, {"seed": "5", "human_seed": "6", "pairs": "3",
                                  "out_dir": "outdir"})
    graph_dir = str(package_share("taig_ros") / "config" / "graphs")
    expected = [spec for robot in robot_names()
                for spec in game_node_specs(robot, seed=5, n_pairs=3, out_dir="outdir")]
    expected.append(executor_spec("/pepper", graph_dir))
    assert len(launched.nodes) == len(expected)
    for got, want in zip(launched.nodes, expected):
        assert (got.executable, got.namespace) == (want.executable, want.namespace)
        assert {k: str(v) for k, v in got.parameters.items()} == \
            {k: str(v) for k, v in want.parameters.items()}, got.name
        assert (got.full_topic(), got.full_node_name()) == \
            (want.full_topic(), want.full_node_name()), got.name
        assert got.ready_timeout == want.ready_timeout, got.name
    assert [n.name for n in launched.nodes][:3] == ["pepper.robot_sim", "pepper.human_partner",
                                                    "pepper.primitive_server"]
    # `name` renames the node as ros2 launch does; the multi-node processes get none
    sim, _, server = launched.nodes[:3]
    assert sim.ros_args()[:5] == ["--ros-args", "-r", "__node:=robot_sim", "-r", "__ns:=/pepper"]
    assert "__node:=" not in " ".join(server.ros_args())


def test_the_demo_launch_file_keeps_to_what_ros2_launch_reads():
    import yaml

    data = yaml.safe_load(DEMO.read_text())
    assert list(data) == ["launch"]  # ros2 launch: "Expected only one root"
    ros2_node_keys = {"pkg", "exec", "name", "namespace", "param", "remap", "env", "ros_args",
                      "output", "sigterm_timeout", "args", "respawn", "exec_name", "cwd"}
    for entity in data["launch"]:
        (kind, body), = entity.items()
        assert kind in ("arg", "node")
        if kind == "node":
            assert set(body) <= ros2_node_keys
            assert all(set(p) == {"name", "value"} for p in body.get("param", []))
        else:
            assert set(body) <= {"name", "default", "description"}


def test_arguments_substitutions_remaps_and_readiness(tmp_path, monkeypatch):
    monkeypatch.setenv("TAIG_TEST_LIB", "pkg.mod:Lib")
    path = _write(tmp_path, """
        launch:
        - arg: {name: ns, default: robot}
        - arg: {name: rate}
        - node:
            pkg: taig_ros
            exec: primitive_server
            namespace: $(var ns)
            param:
            - {name: library, value: $(env TAIG_TEST_LIB)}
            - {name: memory, value: $(env TAIG_TEST_UNSET plain)}
            - {name: rate, value: $(var rate)}
            - {name: names, value: [a, b]}
            remap:
            - {from: said, to: /$(var ns)/speech}
            ros_args: --log-level debug
            sigterm_timeout: 2.5
            env:
            - {name: TAIG_SUPERVISOR_READY, value: log serving .*}
            - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "45"}
        """)
    with pytest.raises(LaunchError, match=r"arg 'rate': has no default; give it as rate:=VALUE"):
        load_launch(path)
    (spec,) = load_launch(path, split_launch_arguments(["rate:=2.5", "ns:=r2"])).nodes
    assert spec.name == "r2.primitive_server"
    assert spec.ros_args() == [
        "--ros-args", "-r", "__ns:=/r2", "-r", "said:=/r2/speech", "-p", "library:=pkg.mod:Lib",
        "-p", "memory:=plain", "-p", "rate:=2.5", "-p", "names:=[a,b]", "--log-level", "debug"]
    assert (spec.ready_log, spec.ready_timeout, spec.stop_timeout) == ("serving .*", 45.0, 2.5)
    assert spec.env["TAIG_SUPERVISOR_READY"] == "log serving .*"


@pytest.mark.parametrize(("text", "message"), [
    ("launch: [", r"not valid YAML"),
    ("nodes: []", r"exactly one top-level key, 'launch'"),
    ("launch: []\nlog_dir: out", r"exactly one top-level key, 'launch'"),
    ("launch:\n- group: []", r"entity 1: entity type 'group' is not supported by the supervisor"),
    ("launch:\n- node: {pkg: taig_ros, exec: executor}\n- node: {pkg: taig_ros, exec: executr}",
     r"node 2 \(executr\): unknown exec 'executr'; taig_ros provides .*executor"),
    ("launch:\n- node: {pkg: demo_nodes_py, exec: talker}",
     r"node 1 \(talker\): pkg 'demo_nodes_py': the supervisor runs taig_ros's executables"),
    ("launch:\n- node: {pkg: taig_ros, exec: executor, namespace: a, ready: {topic: x}}",
     r"node 1: unexpected key\(s\) 'ready'"),
    ("launch:\n- node: {exec: executor}", r"node 1: missing 'pkg'"),
    ("launch:\n- node: {pkg: taig_ros, exec: executor, param: [{name: a}]}",
     r"node 1 \(executor\): param entry 1 must be \{name: ..., value: ...\}"),
    ("launch:\n- node: {pkg: taig_ros, exec: executor, param: [{name: a, value: $(eval 1)}]}",
     r"param a: unknown substitution \$\(eval 1\)"),
    ("launch:\n- node: {pkg: taig_ros, exec: executor, namespace: $(var ns)}",
     r"node 1: namespace: \$\(var ns\) names no launch argument"),
    ("launch:\n- node: {pkg: taig_ros, exec: executor}\n- node: {pkg: taig_ros, exec: executor}",
     r"two nodes are labelled executor"),
    ("launch:\n- node: {pkg: taig_ros, exec: executor, env: [{name: TAIG_SUPERVISOR_READY, "
     "value: soon}]}", r"TAIG_SUPERVISOR_READY must be 'topic NAME'"),
    ("launch:\n- node: {pkg: taig_ros, exec: executor, sigterm_timeout: -1}",
     r"sigterm_timeout must be a positive number of seconds"),
    ("launch:\n- arg: {name: a, default: x, help: y}", r"arg 1: unexpected key\(s\) 'help'"),
    ("launch:\n- node: [pkg, taig_ros]", r"node 1: expected a mapping of attributes"),
])
def test_a_malformed_launch_file_names_the_file_and_the_entry(tmp_path, text, message):
    path = _write(tmp_path, text)
    with pytest.raises(LaunchError, match=message) as err:
        load_launch(path)
    assert str(err.value).startswith(str(path))


def test_unknown_launch_arguments_and_a_missing_file_are_refused(tmp_path, capsys):
    path = _write(tmp_path, "launch:\n- arg: {name: seed, default: '1'}\n")
    with pytest.raises(LaunchError, match=r"no launch argument sed; declared: seed"):
        load_launch(path, {"sed": "2"})
    with pytest.raises(LaunchError, match=r"must be name:=value"):
        split_launch_arguments(["seed=2"])
    assert main([str(tmp_path / "missing.launch.yaml")]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_the_command_line_prints_the_ros2_run_lines_and_the_arguments(capsys):
    assert main([str(DEMO), "--print", "seed:=9"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("ros2 run taig_ros robot_sim --ros-args -r __node:=robot_sim "
                               "-r __ns:=/pepper -p robot:=pepper")
    assert "-p seed:=9" in lines[0]
    assert main([str(DEMO), "--show-args"]) == 0
    shown = capsys.readouterr().out
    assert "'graph_dir':" in shown and "$(find-pkg-share taig_ros)/config/graphs" in shown


def _processes_mentioning(text: str) -> list[int]:
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                if text in (entry / "cmdline").read_bytes().decode(errors="replace"):
                    found.append(int(entry.name))
            except OSError:
                continue
    return found


@pytest.mark.ros
def test_a_launched_fleet_runs_a_graph_and_ctrl_c_leaves_nothing(tmp_path):
    """A YAML launch file starts a robot process (primitive server with its dialogue hosted)
    and an executor under the supervisor; both answer, and Ctrl-C leaves no process."""
    import signal
    import subprocess
    import sys
    import uuid

    from taig_ros.testing.context import process_domain
    from taig_ros.testing.probe import Probe
    from taig_ros.testing.waiting import poll, wait_for
    from taig_ros.tools.supervisor import node_environment
    from tests.fleet import MEMORY, PEPPER, say_until_answered, write_graphs

    ns = f"/launch{uuid.uuid4().hex[:8]}"
    write_graphs(tmp_path / "graphs")
    path = _write(tmp_path, f"""
        launch:
        - arg: {{name: ns, default: {ns}}}
        - node:
            pkg: taig_ros
            exec: primitive_server
            namespace: $(var ns)/pepper
            param:
            - {{name: library, value: "{PEPPER}"}}
            - {{name: memory, value: "{MEMORY}"}}
            - {{name: dialogue, value: true}}
            - {{name: dialogue.graph_dir, value: {tmp_path / "graphs"}}}
            - {{name: dialogue.executor, value: $(var ns)}}
            env:
            - {{name: TAIG_SUPERVISOR_READY, value: log interactive manager ready}}
            - {{name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "90"}}
        - node:
            pkg: taig_ros
            exec: executor
            namespace: $(var ns)
            param:
            - {{name: library, value: $(var ns)/pepper}}
            - {{name: graph_dir, value: {tmp_path / "graphs"}}}
            env:
            - {{name: TAIG_SUPERVISOR_READY, value: topic executor/status}}
            - {{name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "90"}}
        """)
    domain = process_domain()
    supervisor = subprocess.Popen(
        [sys.executable, "-m", "taig_ros.tools.supervisor", str(path), "--log-dir",
         str(tmp_path / "logs"), "--domain-id", str(domain)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=ROOT,
        env=node_environment(),
        # a suite started in the background by a non-interactive shell ignores SIGINT, and the
        # supervisor would inherit that and never see the Ctrl-C this test sends
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    probe = None
    try:
        ups = [supervisor.stdout.readline() for _ in range(2)]
        assert all(line.startswith("up: ") for line in ups), ups + [supervisor.stdout.read()]
        assert [line.split()[1] for line in ups] == [
            f"{ns[1:]}.pepper.primitive_server", f"{ns[1:]}.executor"]
        assert len(_processes_mentioning(ns)) == 2
        probe = Probe(domain, ns)
        said = probe.watch_said(f"{ns}/pepper")
        # "up" is the server's node in the graph; its description may reach the executor a
        # little later, and a run sent before that is refused: send again until one completes
        status = None

        def completed() -> bool:
            nonlocal status
            after = probe.run("noop")
            status = probe.wait_outcome(graph="noop", after=after, timeout=10.0)
            if status is not None and status.last_outcome == "completed":
                return True
            assert status is None or "no library description" in status.last_error, status
            return False

        poll(completed, 60.0, interval=0.3)
        assert status is not None and status.last_outcome == "completed", status
        assert probe.wait_for(lambda: "pepper: ready" in said, 10.0), said
        # the robot process hosts pepper's dialogue: its primitive runs there, its run here
        robot = Probe(domain, f"{ns}/pepper")
        try:
            # said again only if unanswered for long, and every "say hi" answered before
            # "run noop", so its replies are that utterance's
            assert say_until_answered(robot, "say hi", 60.0), robot.replies
            assert probe.wait_for(lambda: "pepper: hi" in said, 10.0), said
            assert robot.say("run noop", replies=2, timeout=30.0) == [
                "Running noop.", "Finished running noop (completed)."]
        finally:
            robot.close()
    finally:
        if probe is not None:
            probe.close()
        supervisor.send_signal(signal.SIGINT)
        code = supervisor.wait(60)
    assert code == 0
    wait_for(lambda: not _processes_mentioning(ns), 10,
             lambda: f"every process of {ns} to end; left: {_processes_mentioning(ns)}")
    log = (tmp_path / "logs" / f"{ns[1:]}.executor.log").read_text()
    assert log.splitlines()[1].startswith(f"# ros2 run taig_ros executor --ros-args -r __ns:={ns}")


def test_if_and_unless_leave_a_node_out_before_checking_it(tmp_path):
    """``make gpsr VOICE=1``'s nodes come with ``if: $(var voice)``: left out, a node is not
    checked at all (its executable may belong to an extra not installed)."""
    path = _write(tmp_path, """
        launch:
        - arg: {name: voice, default: "false"}
        - node: {pkg: taig_ros, exec: executor, name: always}
        - node: {pkg: taig_ros, exec: not_installed_here, name: heard, if: $(var voice)}
        - node: {pkg: taig_ros, exec: executor, name: typed, unless: $(var voice)}
        """)
    assert [spec.name for spec in load_launch(path).nodes] == ["always", "typed"]
    with pytest.raises(LaunchError, match="not_installed_here"):
        load_launch(path, {"voice": "true"})
    bad = _write(tmp_path, """
        launch:
        - node: {pkg: taig_ros, exec: executor, if: maybe}
        """)
    with pytest.raises(LaunchError, match="'if' must be true or false"):
        load_launch(bad)
