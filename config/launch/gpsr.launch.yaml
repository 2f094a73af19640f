# GPSR in simulation (thesis section 4.2, issue 12): the house simulator, the speech front end,
# the robot's GPSR primitive server and the executor, all in the robot's namespace (/pepper, or
# /tiago with robot:=tiago namespace:=tiago) but the executor, which runs the thesis's graphs
# (the listings of config/graphs/thesis/ layered over config/gpsr/graphs/, every subtask graph
# halted by the Stop Subtask button: Pepper's tablet, the TIAGo-like robot's button panel).
#
#   .venv/bin/python -m taig_ros.tools.supervisor config/launch/gpsr.launch.yaml scenario:=episode_2
#   ros2 launch taig_ros gpsr.launch.yaml scenario:=episode_2      # on a ROS 2 Jazzy install
#
#   .venv/bin/python -m taig_ros.tools.supervisor config/launch/gpsr.launch.yaml robot:=tiago \
#       namespace:=tiago scenario:=episode_2
#
# Then publish each command on /pepper/speech/text when the robot says "Please give me a task"
# and run the parent graph: `{"type": "run_request", ..., "graph": "gpsr"}` on /executor/run
# (sim_robots/tasks/gpsr/ros_episode.py plays that operator and scores each command).
#
# voice:=true (issue 22): the people speak instead (sim/voice/say), the room's microphone puts
# their voices, the robot's own and room noise at snr_db (or clean:=true) on audio/in, and the
# speech recogniser publishes what it heard on speech/text (needs flite and the voice extra).
# No `name` on the primitive server and the executor: it would rename their second node too.
launch:
- arg: {name: arena, default: "$(find-pkg-share taig_ros)/config/gpsr/arena",
        description: "arena directory"}
- arg: {name: map, default: "$(find-pkg-share taig_ros)/config/gpsr/map.yaml",
        description: "house map"}
- arg: {name: scenario, default: episode_1, description: "scenario file or name"}
- arg: {name: robot, default: pepper, description: "the robot (a registered profile)"}
- arg: {name: namespace, default: pepper, description: "the robot's namespace"}
- arg: {name: time_scale, default: "1.0", description: "sim seconds per wall second"}
- arg: {name: out_dir, default: out, description: "where sim/snapshot writes its pictures"}
- arg: {name: graph_store, default: "python:sim_robots.tasks.gpsr.store:gpsr_store",
        description: "the executor's graphs: a directory or python:module:function"}
- arg: {name: voice, default: "false",
        description: "people speak and the robot hears them (room microphone, recogniser)"}
- arg: {name: snr_db, default: "20.0", description: "with voice: room noise, SNR in dB"}
- arg: {name: clean, default: "false", description: "with voice: no room noise at all"}
- arg: {name: speaker, default: speech, description: "with voice: the robot's speaker topic"}

- node:
    pkg: taig_ros
    exec: gpsr_sim
    name: gpsr_sim
    namespace: $(var namespace)
    param:
    - {name: robot, value: $(var robot)}
    - {name: arena, value: $(var arena)}
    - {name: map, value: $(var map)}
    - {name: scenario, value: $(var scenario)}
    - {name: time_scale, value: $(var time_scale)}
    - {name: snapshot_dir, value: $(var out_dir)}
    - {name: voice, value: $(var voice)}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: topic sim/house_truth}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "90"}
- node:
    pkg: taig_ros
    exec: frame_parser
    name: frame_parser
    namespace: $(var namespace)
    param:
    - {name: arena, value: $(var arena)}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: topic speech/frame}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "90"}
- node:
    pkg: taig_ros
    exec: primitive_server
    namespace: $(var namespace)
    param:
    - {name: library, value: "sim_robots.tasks.gpsr.library:GpsrLibrary"}
    - {name: memory, value: "sim_robots.tasks.gpsr.ros_memory:GpsrRosMemory"}
    - {name: robot, value: $(var robot)}
    - {name: arena, value: $(var arena)}
    - {name: map, value: $(var map)}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: node primitive_server}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "90"}
- node:
    pkg: taig_ros
    exec: executor
    param:
    - {name: library, value: /$(var namespace)}
    - {name: graph_dir, value: $(var graph_store)}
    - {name: poll_period, value: 0.05}
    - {name: call_timeout, value: 300.0}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: topic /executor/status}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "90"}
- node:
    pkg: taig_ros
    exec: room_microphone
    name: room_microphone
    namespace: $(var namespace)
    if: $(var voice)
    param:
    - {name: snr_db, value: $(var snr_db)}
    - {name: clean, value: $(var clean)}
    - {name: voice, value: operator}
    - {name: robot_speech_topic, value: $(var speaker)}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: topic audio/in}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "90"}
- node:
    pkg: taig_ros
    exec: speech_recognizer
    name: speech_recognizer
    namespace: $(var namespace)
    if: $(var voice)
    param:
    - {name: grammars, value: "sim_robots.tasks.gpsr.language.speech_grammar:gpsr_grammars"}
    - {name: grammar, value: gpsr}
    - {name: arena, value: $(var arena)}
    - {name: outputs, value: speech/text}
    - {name: self_speech, value: $(var speaker)}
    - {name: say, value: $(var speaker)}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: topic speech/heard}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "180"}
