# The matching-game fleet of `make demo` (thesis section 4.1): per robot a simulator, a simulated
# human partner and a primitive server, in the robot's namespace, and one executor bound to
# Pepper's server (switch it with: ros2 param set /executor library /baxter).
#
#   .venv/bin/python -m taig_ros.tools.supervisor config/launch/matching_game.launch.yaml seed:=3
#   ros2 launch taig_ros matching_game.launch.yaml seed:=3        # on a ROS 2 Jazzy install
#
# The TAIG_SUPERVISOR_READY env entries tell the supervisor when a node is up; ros2 launch just
# passes them on to the node's environment, where nothing reads them. The primitive servers and
# the executor get no `name`: a name becomes `-r __node:=...`, which renames every node of the
# process, and those processes hold a second node (the robot memory's, the library client's).
launch:
- arg: {name: seed, default: "3", description: "deals the cards and seeds each memory"}
- arg: {name: human_seed, default: "4", description: "the simulated partners' choices"}
- arg: {name: pairs, default: "0", description: "card pairs (0: the game config's)"}
- arg: {name: renderer, default: auto, description: "auto, egl or tiny"}
- arg: {name: out_dir, default: out, description: "snapshots and speech files"}
- arg: {name: graph_dir, default: "$(find-pkg-share taig_ros)/config/graphs"}

# ---- the Pepper-like robot
- node:
    pkg: taig_ros
    exec: robot_sim
    name: robot_sim
    namespace: pepper
    param:
    - {name: robot, value: pepper}
    - {name: n_pairs, value: $(var pairs)}
    - {name: seed, value: $(var seed)}
    - {name: renderer, value: $(var renderer)}
    - {name: snapshot_dir, value: $(var out_dir)}
    - {name: speech_dir, value: $(var out_dir)/speech}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: topic sim/status}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "60"}
- node:
    pkg: taig_ros
    exec: human_partner
    name: human_partner
    namespace: pepper
    param:
    - {name: robot, value: pepper}
    - {name: seed, value: $(var human_seed)}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: topic human_partner/status}
- node:
    pkg: taig_ros
    exec: primitive_server
    namespace: pepper
    param:
    - {name: library, value: "sim_robots.tasks.matching_game.pepper:PepperGameLibrary"}
    - {name: memory, value: "sim_robots.tasks.matching_game.pepper:PepperMemory"}
    - {name: seed, value: $(var seed)}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: node primitive_server}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "60"}

# ---- the Baxter-like robot
- node:
    pkg: taig_ros
    exec: robot_sim
    name: robot_sim
    namespace: baxter
    param:
    - {name: robot, value: baxter}
    - {name: n_pairs, value: $(var pairs)}
    - {name: seed, value: $(var seed)}
    - {name: renderer, value: $(var renderer)}
    - {name: snapshot_dir, value: $(var out_dir)}
    - {name: speech_dir, value: $(var out_dir)/speech}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: topic sim/status}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "60"}
- node:
    pkg: taig_ros
    exec: human_partner
    name: human_partner
    namespace: baxter
    param:
    - {name: robot, value: baxter}
    - {name: seed, value: $(var human_seed)}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: topic human_partner/status}
- node:
    pkg: taig_ros
    exec: primitive_server
    namespace: baxter
    param:
    - {name: library, value: "sim_robots.tasks.matching_game.baxter:BaxterGameLibrary"}
    - {name: memory, value: "sim_robots.tasks.matching_game.baxter:BaxterMemory"}
    - {name: seed, value: $(var seed)}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: node primitive_server}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "60"}

# ---- the TIAGo-like robot
- node:
    pkg: taig_ros
    exec: robot_sim
    name: robot_sim
    namespace: tiago
    param:
    - {name: robot, value: tiago}
    - {name: n_pairs, value: $(var pairs)}
    - {name: seed, value: $(var seed)}
    - {name: renderer, value: $(var renderer)}
    - {name: snapshot_dir, value: $(var out_dir)}
    - {name: speech_dir, value: $(var out_dir)/speech}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: topic sim/status}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "60"}
- node:
    pkg: taig_ros
    exec: human_partner
    name: human_partner
    namespace: tiago
    param:
    - {name: robot, value: tiago}
    - {name: seed, value: $(var human_seed)}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: topic human_partner/status}
- node:
    pkg: taig_ros
    exec: primitive_server
    namespace: tiago
    param:
    - {name: library, value: "sim_robots.tasks.matching_game.tiago:TiagoGameLibrary"}
    - {name: memory, value: "sim_robots.tasks.matching_game.tiago:TiagoMemory"}
    - {name: seed, value: $(var seed)}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: node primitive_server}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "60"}

# ---- the executor, bound to Pepper's server first
- node:
    pkg: taig_ros
    exec: executor
    param:
    - {name: library, value: /pepper}
    - {name: graph_dir, value: $(var graph_dir)}
    - {name: poll_period, value: 0.05}
    - {name: call_timeout, value: 20.0}
    env:
    - {name: TAIG_SUPERVISOR_READY, value: topic /executor/status}
    - {name: TAIG_SUPERVISOR_READY_TIMEOUT, value: "60"}
