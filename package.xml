<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>taig_ros</name>
  <version>0.1.0</version>
  <description>
    Transferable Augmented Instruction Graphs (TAIG) for ROS 2: the Memory-Library-Graph paradigm,
    a graph executor, an interactive manager and per-robot primitive-library servers, simulated
    Pepper-like, Baxter-like and TIAGo-like robots, and decision-tree reinforcement learning that exports TAIGs.
  </description>
  <maintainer email="taig@example.org">TAIG maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <!-- ROS 2 packages (on a ROS install from the distribution; here from the PyPI wheels of the
       `ros` extra). -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>

  <!-- Python packages with a rosdep key (ros/rosdistro rosdep/python.yaml); setup.py's
       install_requires and extras name the same packages for pip. -->
  <exec_depend>python3-yaml</exec_depend>            <!-- PyYAML: taig_core -->
  <exec_depend>python3-numpy</exec_depend>           <!-- numpy -->
  <exec_depend>python3-pil</exec_depend>             <!-- Pillow: sim -->
  <exec_depend>python3-scipy</exec_depend>           <!-- scipy: sim (vision) -->
  <exec_depend>python3-networkx</exec_depend>        <!-- networkx: sim (GPSR navigation) -->
  <exec_depend>python3-lark-parser</exec_depend>     <!-- lark: sim (GPSR grammar) -->
  <exec_depend>python3-defusedxml</exec_depend>      <!-- defusedxml: sim (GPSR arena files) -->
  <exec_depend>python3-pybullet-pip</exec_depend>    <!-- pybullet: sim (rosdep installs it with pip) -->
  <exec_depend>python3-aiohttp</exec_depend>         <!-- aiohttp: inspector -->
  <exec_depend>python3-sklearn</exec_depend>         <!-- scikit-learn: learn -->
  <exec_depend>python3-matplotlib</exec_depend>      <!-- matplotlib: learn (plots) -->
  <exec_depend>python3-tqdm</exec_depend>            <!-- tqdm: learn (progress) -->

  <!-- Python packages without a usable rosdep key: install them with pip (setup.py's extras,
       `pip install -e .[inspector,learn,voice]`). One `pip:` line each, read by tests/test_packaging.py.
       pip: mcap                (inspector, recording: no rosdep key)
       pip: mcap-ros2-support   (inspector, recording: no rosdep key)
       pip: zstandard           (replay's chunk check: comes with mcap)
       pip: lz4                 (replay's chunk check: comes with mcap)
       pip: gymnasium           (learn: no rosdep key; gym-pip is the old gym)
       pip: Box2D               (learn, LunarLander only: gymnasium[box2d])
       pip: numba               (learn: python3-numba resolves on Debian and on Ubuntu bionic/focal
                                 only, not on Jazzy's noble)
       pip: ray                 (learn, sweeps: no rosdep key)
       pip: threadpoolctl       (learn: comes with scikit-learn)
       pip: pocketsphinx        (voice: the recogniser, with its en-us model; no rosdep key)
       pip: webrtcvad-wheels    (voice: voice activity detection; no rosdep key) -->

  <!-- System tools: graphviz's dot renders graphs (taig render, inspector); espeak-ng, when
       installed, speaks the robots' lines to WAV files (optional, no key needed to run). -->
  <exec_depend>graphviz</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
