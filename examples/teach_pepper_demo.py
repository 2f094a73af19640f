"""Teaching the Pepper-like robot by dialogue (thesis §5.2, Figures 5.2-5.4).

Starts, through the project's supervisor, the Pepper-like robot in a room with a person standing
where it does not look, the robot process (the primitive server with the Figure 5.2 library and,
on the same executor, the interactive manager: ``primitive_server -p dialogue:=true``) and the
executor (all in ``/pepper``). Then publishes the Figure 5.4 dialogue line by line on
``/pepper/dialogue/utterance`` and prints each reply from ``/pepper/dialogue/reply``: the robot
learns ``spin_search`` and ``find_me_and_remind_me_of_a_meeting`` (Figure 5.3) and, told to run
the latter, turns until the person is in view and says when the meeting is.

    .venv/bin/python examples/teach_pepper_demo.py [--out out] [--voice [--snr DB|clean]]

``--voice`` (``make teach VOICE=1``): the teaching partner speaks each line (flite's ``awb``
voice, over room noise at ``--snr`` dB) into the robot's microphone (``room_microphone``), and
the robot's ``speech_recognizer`` (the dialogue grammar of the library's primitives, the
Builder Phrases and the taught graphs' names) puts what it heard on ``dialogue/utterance``;
the partner answers its "Did you say ...?" as a person would. The readiness probe before the
dialogue ("what can you do", until the manager knows the library) stays typed.

Exits 0 when the final run completed with the person in view and the meeting announced.
"""
from __future__ import annotations

import argparse
import json
import queue
import shutil
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

DIALOGUE = [
    "Pepper, what time is it?",
    "Move forward one meter.",
    "I will teach you to spin_search",
    "Yes",
    "While not person found",
    "Yes",
    "Rotate left 0.78 radians",
    "Yes",
    "If human is visible",
    "Yes",
    "Mark person found",
    "Yes",
    "Else",
    "Yes",
    "Say No one is in front of me.",
    "Yes",
    "End if",
    "Yes",
    "End loop",
    "Yes",
    "Done learning",
    "I will teach you to find me and remind me of a meeting",
    "Yes",
    "Run spin search",
    "Yes",
    "State meeting time",
    "Yes",
    "Done learning",
    "Run find me and remind me of a meeting",
    "Thank you.",
]
"""The human's lines of Figure 5.4 (the graph name of the last run as the issue words it)."""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "out"))
    parser.add_argument("--reply-timeout", type=float, default=60.0)
    parser.add_argument("--inspector-port", type=int, default=8080,
                        help="port of the inspector page (0: any free port)")
    parser.add_argument("--keep-inspector", action="store_true",
                        help="keep the inspector (and the nodes) up after the dialogue")
    parser.add_argument("--voice", action="store_true",
                        help="the partner speaks each line and the robot hears it")
    parser.add_argument("--snr", default="20",
                        help="with --voice: room noise SNR in dB, or clean (default 20)")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from taig_ros.runtime import choose_domain, configure_environment

    configure_environment()
    domain = choose_domain()

    import rclpy
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile
    from std_msgs.msg import String

    from taig_ros.runtime import SpinThread, configure_environment
    from taig_ros.tools.inspector.demo import inspector_spec, inspector_url, keep_up
    from taig_ros.tools.node_spec import entry_or_module
    from taig_ros.tools.supervisor import NodeSpec, Supervisor, SupervisorError
    from taig_ros.transport.endpoints import wait_for_reader

    out = Path(args.out)
    graph_dir = out / "teach_graphs"
    shutil.rmtree(graph_dir, ignore_errors=True)
    graph_dir.mkdir(parents=True)
    ns = "/pepper"
    library = "/pepper"
    specs = [
        NodeSpec("teach_sim", "robot_sim", ns,
                 {"robot": "pepper", "scene": "room", "snapshot_dir": str(out / "teach"),
                  "speech_dir": str(out / "speech_teach")}, ready_topic="sim/status",
                 ready_timeout=60),
        # the robot process: the server and its dialogue in one process (README "The robot
        # process"), so a dialogue turn calls the robot's primitives without a DDS hop
        NodeSpec("teach_robot", "primitive_server", ns,
                 {"library": "sim_robots.tasks.search_and_deliver.library:SearchAndDeliverLibrary",
                  "memory": "sim_robots.tasks.search_and_deliver.pepper:PepperSearchMemory",
                  "dialogue": True, "dialogue.graph_dir": str(graph_dir),
                  "dialogue.call_timeout": 30.0, "dialogue.run_timeout": 120.0},
                 node_name="primitive_server", ready_log="interactive manager ready",
                 ready_timeout=60),
        NodeSpec("teach_executor", "executor", ns,
                 {"library": library, "graph_dir": str(graph_dir), "call_timeout": 30.0},
                 ready_log="executor ready", ready_timeout=60),
        inspector_spec(ns, graph_dir, out, args.inspector_port, name="teach_inspector"),
    ]
    if args.voice:
        clean = args.snr.strip().lower() == "clean"
        mic = {"voice": "partner", "seed": 5, "robot_speech_topic": "speech"}
        mic.update({"clean": True} if clean else {"snr_db": float(args.snr)})
        specs += [
            NodeSpec("teach_microphone", entry_or_module("room_microphone",
                                                         "sim_robots.world.microphone"),
                     ns, mic, ready_topic="audio/in", ready_timeout=60),
            NodeSpec("teach_ears", entry_or_module("speech_recognizer",
                                                   "taig_ros.nodes.speech_recognizer"),
                     ns, {"grammars": "taig_ros.voice.dialogue:dialogue_grammars",
                          "grammar": "dialogue", "library": ns, "graph_dir": str(graph_dir),
                          "outputs": "dialogue/utterance", "self_speech": "speech",
                          "say": "speech"},
                     ready_topic="speech/heard", ready_timeout=180),
        ]
    print(f"equivalent commands on a ROS 2 Jazzy install (ROS_DOMAIN_ID={domain}):")
    for spec in specs:
        print("  " + spec.ros2_run_line())
    print()
    ok = False
    try:
        with Supervisor(out / "logs") as supervisor:
            for spec in specs:
                took = supervisor.wait_ready(supervisor.start(spec, wait=False))
                print(f"up  {spec.name:<15} {took:5.1f} s", flush=True)
            url = inspector_url(supervisor.processes["teach_inspector"])
            print(f"\ninspector: open {url} to watch the dialogue and the runs",
                  flush=True)
            configure_environment()
            rclpy.init()
            node = rclpy.create_node("teach_demo")
            replies: queue.Queue[str] = queue.Queue()
            speech: list[str] = []
            reply_sub = node.create_subscription(String, f"{ns}/dialogue/reply",
                                                 lambda m: replies.put(m.data), 50)
            voice_say = node.create_publisher(String, f"{ns}/sim/voice/say", 10) \
                if args.voice else None
            last_line: list[str] = []

            def on_speech(msg) -> None:
                speech.append(msg.data)
                if voice_say is None or not last_line:
                    return
                from sim_robots.tasks.gpsr.voice import confirmation_answer

                answer = confirmation_answer(msg.data, last_line[-1])
                if answer is not None:  # the robot asks what it heard: answer as a person
                    print(f"   (Pepper asks: {msg.data}; H answers: {answer})", flush=True)
                    voice_say.publish(String(data=json.dumps({"text": answer,
                                                              "voice": "partner"})))

            node.create_subscription(String, f"{ns}/speech", on_speech, 50)
            latched = QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
            sim_status: list[dict] = []
            node.create_subscription(String, f"{ns}/sim/status",
                                     lambda m: sim_status.append(json.loads(m.data)), latched)
            say = node.create_publisher(String, f"{ns}/dialogue/utterance", 10)
            spin = SpinThread([node])
            try:
                wait_for_reader(say, time.time() + 20)
                if voice_say is not None:
                    wait_for_reader(voice_say, time.time() + 20)
                # Both directions must be matched: a reply sent before our reader is known to
                # the manager's writer is lost (volatile topic).
                started = time.monotonic()
                while reply_sub.get_publisher_count() == 0 and time.monotonic() - started < 20:
                    time.sleep(0.01)
                # The manager learns the library from the server's latched description; ask
                # what it can do until the answer names the primitives.
                deadline = time.monotonic() + args.reply_timeout
                while True:
                    say.publish(String(data="what can you do"))
                    try:
                        answer = replies.get(timeout=5.0)
                    except queue.Empty:
                        if time.monotonic() > deadline:
                            raise
                        continue
                    if "What Time" in answer or time.monotonic() > deadline:
                        break
                    time.sleep(0.5)
                try:  # answers to repeated questions must not pass for the dialogue's replies
                    while True:
                        replies.get(timeout=1.0)
                except queue.Empty:
                    pass
                print(f"(the manager knows: {answer})\n")
                final, final_speech = "", []
                for line in DIALOGUE:
                    print(f"H: {line}", flush=True)
                    spoken_before = len(speech)
                    if voice_say is not None:
                        last_line.append(line)
                        voice_say.publish(String(data=json.dumps({"text": line,
                                                                  "voice": "partner"})))
                    else:
                        say.publish(String(data=line))
                    answers = [replies.get(timeout=args.reply_timeout)]
                    if line.lower().startswith("run") and "learn" not in answers[0].lower() \
                            and answers[0].lower().startswith("running"):
                        answers.append(replies.get(timeout=args.reply_timeout + 60))
                    time.sleep(0.3)
                    for said in speech[spoken_before:]:
                        print(f"   (Pepper says: {said})")
                    for answer in answers:
                        print(f"P: {answer}", flush=True)
                    if line.startswith("Run find me"):
                        final = answers[-1]
                        final_speech = speech[spoken_before:]
                    supervisor.check()
                pose = sim_status[-1]["base_pose"] if sim_status else None
                print(f"\nrobot base pose after the run: {pose}")
                announced = any("meeting" in s.lower() for s in final_speech
                                if not s.lower().startswith("did you say"))
                completed = "completed" in final.lower() or "finished" in final.lower()
                ok = announced and completed
                print(f"meeting announced: {announced}; last run reply: {final!r}")
                print(f"graphs learned: {', '.join(sorted(p.stem for p in graph_dir.glob('*')))}")
            finally:
                spin.stop()
                node.destroy_node()
                rclpy.try_shutdown()
            if args.keep_inspector:
                keep_up(supervisor, url)
    except (SupervisorError, queue.Empty) as exc:
        print(f"\nerror: {str(exc) or 'no reply in time'}", file=sys.stderr)
    except KeyboardInterrupt:
        return 130
    print("teaching demo finished" if ok else "FAILED: the taught task did not run through")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
