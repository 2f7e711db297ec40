# Stand-in for control_msgs/JointTolerance (compliant_control_ros builds it only when the system has no
# control_msgs). Same fields and types as the published definition, so the MD5 sum is the same.
#
# How far one joint may be from where it should be. A positive value sets the bound, 0 leaves the
# server's default in place, and -1 means "no bound at all" for that quantity.
string name
float64 position      # [rad or m]
float64 velocity      # [rad/s or m/s]
float64 acceleration  # [rad/s^2 or m/s^2]
