# control_msgs stand-in, built as a catkin package inside a catkin workspace. (The top-level compliant_control
# build does not use this file: ros/CMakeLists.txt generates these messages itself when control_msgs is absent.)
cmake_minimum_required(VERSION 3.16)
project(control_msgs)
find_package(catkin REQUIRED COMPONENTS message_generation actionlib_msgs std_msgs trajectory_msgs)
add_message_files(DIRECTORY msg FILES JointTolerance.msg)
add_action_files(DIRECTORY action FILES FollowJointTrajectory.action)
generate_messages(DEPENDENCIES actionlib_msgs std_msgs trajectory_msgs)
catkin_package(CATKIN_DEPENDS message_runtime actionlib_msgs std_msgs trajectory_msgs)
