<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>attitude_sim</name>
  <version>0.1.0</version>
  <description>
    Rigid-body spacecraft attitude plant for ROS 2: integrates Euler's equations with the full
    inertia tensor and quaternion kinematics, takes torque commands and publishes the attitude as
    a quaternion, 3-2-1 Euler angles and body rates; plus a companion node and a command-line
    tool that convert between quaternions, direction cosine matrices, the 12 Euler-angle
    sequences, eigen-axis/angle and Euler parameters.
  </description>
  <maintainer email="maintainers@attitude-sim.dev">attitude_sim maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- Everything the package imports (nodes, tools, launch file); rosdep keys. -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <!-- TF (world -> body) where it can be imported; the node runs without it. -->
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- rosbags is on PyPI only: a pip key (see the README for Ubuntu 24.04's pip policy). -->
  <exec_depend>python3-rosbags-pip</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
