<?xml version="1.0"?>
<package format="3">
  <name>control_msgs</name>
  <version>1.5.2</version>
  <description>
    Stand-in for the control_msgs messages compliant_control_ros uses (JointTolerance and the
    FollowJointTrajectory action), for systems without a control_msgs package (Debian 12). Field names,
    types and constants follow the published control_msgs definitions, so the MD5 sums match.
    Do not install it next to a real control_msgs.
  </description>
  <maintainer email="maintainers@compliant-control.invalid">compliant_control maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>actionlib_msgs</depend>
  <depend>std_msgs</depend>
  <depend>trajectory_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
