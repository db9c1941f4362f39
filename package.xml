<?xml version="1.0"?>
<package format="2">
  <name>virtual_finishing</name>
  <version>0.1.0</version>
  <description>
    Virtual centrifugal disc finishing: a DEM simulator of the machine and its media,
    an emulated wireless force sensor and a roughness predictor, as ROS 1 nodes over a
    ROS-free C++ core.
  </description>
  <maintainer email="dev@virtual-finishing.invalid">virtual_finishing developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- Each dependency here has its Debian package in scripts/apt-packages.txt. -->
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>std_srvs</depend>
  <depend>tf2_msgs</depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-yaml</exec_depend>         <!-- scripts/, bench/ -->
  <exec_depend>python3-matplotlib</exec_depend>   <!-- the validation report's plots -->
  <depend>eigen</depend>
  <depend>assimp</depend>
  <depend>yaml-cpp</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
</package>
