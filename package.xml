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

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <exec_depend>python3-lark-parser</exec_depend>
  <exec_depend>python3-defusedxml</exec_depend>
  <exec_depend>graphviz</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
