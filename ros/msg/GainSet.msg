# The gains of one arm's compliant law (compliant::GainSet), n = number of joints of the arm.
float64[] joint_stiffness        # K_q (n) [N*m/rad]
float64[] joint_damping          # D_q (n) [N*m*s/rad]
float64[] task_stiffness         # K_x (36, row-major 6x6; rows x y z rx ry rz) [N/m, N*m/rad]
float64[] task_damping           # D_x (36, row-major 6x6) [N*s/m, N*m*s/rad]
float64[] observer_gain          # L (n) [1/s]
float64[] observer_proportional  # L_p (n) [1/s]
float64[] observer_integral      # L_i (n) [1/s^2]
