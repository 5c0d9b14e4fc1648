<?xml version="1.0"?>
<!--
  What the robot's software knows of itself: the UR5 with the Robotiq 2F-85 on the scooter, in the
  vehicle frame (root link "vehicle": origin on the floor at the centre of the footprint, x right,
  y forward, z up). Link frames follow ur_description, identical to models/robot.xml (a test keeps
  the two equal). Collision geometry is conservative (cylinders cover the MJCF capsules).
  Tool frames: tool0 is the flange; tcp lies between the finger pads, z = approach, y = closing
  direction, x = hand axis.
-->
<robot name="scooter_ur5_2f85">
  <link name="vehicle">
    <!-- The scooter's own body, for the planner's collision world. -->
    <collision name="chassis"><origin xyz="0 0 0.16"/><geometry><box size="0.56 1.10 0.16"/></geometry></collision>
    <collision name="seat"><origin xyz="0 -0.30 0.58"/><geometry><box size="0.48 0.44 0.12"/></geometry></collision>
    <collision name="seat_back"><origin xyz="0 -0.52 0.88"/><geometry><box size="0.48 0.08 0.50"/></geometry></collision>
    <collision name="user"><origin xyz="0 -0.30 0.95"/><geometry><box size="0.50 0.40 0.80"/></geometry></collision>
    <collision name="tiller"><origin xyz="0 0.36 0.58"/><geometry><box size="0.08 0.08 0.68"/></geometry></collision>
    <collision name="handlebar"><origin xyz="0 0.36 0.92"/><geometry><box size="0.55 0.04 0.04"/></geometry></collision>
    <collision name="arm_pedestal"><origin xyz="0 0.70 0.345"/><geometry><box size="0.20 0.20 0.21"/></geometry></collision>
    <collision name="post_left"><origin xyz="-0.315 0.42 0.89"/><geometry><cylinder radius="0.02" length="1.34"/></geometry></collision>
    <collision name="post_right"><origin xyz="0.315 0.42 0.865"/><geometry><cylinder radius="0.02" length="1.29"/></geometry></collision>
    <collision name="crossbar"><origin xyz="0 0.42 1.48"/><geometry><box size="0.66 0.03 0.03"/></geometry></collision>
    <collision name="projector"><origin xyz="0 0.36 1.50"/><geometry><box size="0.30 0.22 0.09"/></geometry></collision>
    <collision name="basket_bottom"><origin xyz="0 0.52 0.704"/><geometry><box size="0.33 0.21 0.008"/></geometry></collision>
    <collision name="basket_front"><origin xyz="0 0.629 0.79"/><geometry><box size="0.33 0.008 0.18"/></geometry></collision>
    <collision name="basket_back"><origin xyz="0 0.411 0.79"/><geometry><box size="0.33 0.008 0.18"/></geometry></collision>
    <collision name="basket_left"><origin xyz="-0.169 0.52 0.79"/><geometry><box size="0.008 0.21 0.18"/></geometry></collision>
    <collision name="basket_right"><origin xyz="0.169 0.52 0.79"/><geometry><box size="0.008 0.21 0.18"/></geometry></collision>
  </link>

  <joint name="arm_mount" type="fixed">
    <parent link="vehicle"/><child link="base_link"/>
    <origin xyz="0 0.70 0.45" rpy="0 0 1.5707963267948966"/>
  </joint>

  <link name="base_link">
    <inertial><origin xyz="0 0 0.03"/><mass value="4.0"/><inertia ixx="0.0061" iyy="0.0061" izz="0.0056" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.043"/><geometry><cylinder radius="0.075" length="0.086"/></geometry></collision>
  </link>

  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.14159"/>
  </joint>
  <link name="shoulder_link">
    <inertial><mass value="3.7"/><inertia ixx="0.010267" iyy="0.010267" izz="0.00666" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <collision><origin xyz="0 0.07 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.06" length="0.14"/></geometry></collision>
  </link>

  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.5707963267948966 0"/><axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.14159"/>
  </joint>
  <link name="upper_arm_link">
    <inertial><origin xyz="0 0 0.28"/><mass value="8.393"/><inertia ixx="0.2269" iyy="0.2269" izz="0.0151" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.22"/><geometry><cylinder radius="0.054" length="0.428"/></geometry></collision>
    <collision><origin xyz="0 -0.06 0.425" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.058" length="0.13"/></geometry></collision>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.425" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.14159"/>
  </joint>
  <link name="forearm_link">
    <inertial><origin xyz="0 0 0.25"/><mass value="2.275"/><inertia ixx="0.0494" iyy="0.0494" izz="0.004095" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.04" length="0.38"/></geometry></collision>
    <collision><origin xyz="0 0.03 0.39225" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.045" length="0.10"/></geometry></collision>
  </link>

  <joint name="wrist_1" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="0 0 0.39225" rpy="0 1.5707963267948966 0"/><axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.14159"/>
  </joint>
  <link name="wrist_1_link">
    <inertial><origin xyz="0 0.093 0"/><mass value="1.219"/><inertia ixx="0.0021942" iyy="0.0021942" izz="0.0021942" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0.093 0"/><geometry><cylinder radius="0.045" length="0.09"/></geometry></collision>
  </link>

  <joint name="wrist_2" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0.093 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.14159"/>
  </joint>
  <link name="wrist_2_link">
    <inertial><origin xyz="0 0 0.09465"/><mass value="1.219"/><inertia ixx="0.0021942" iyy="0.0021942" izz="0.0021942" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.09465" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.045" length="0.09"/></geometry></collision>
  </link>

  <joint name="wrist_3" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.14159"/>
  </joint>
  <link name="wrist_3_link">
    <inertial><origin xyz="0 0.065 0"/><mass value="0.1879"/><inertia ixx="0.000132" iyy="0.000132" izz="0.0001845" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0.0658 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.0375" length="0.033"/></geometry></collision>
  </link>

  <joint name="tool0_fixed" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 0.0823 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="tool0"/>

  <joint name="gripper_mount" type="fixed">
    <parent link="tool0"/><child link="gripper_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gripper_base">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.7"/><inertia ixx="0.0012" iyy="0.0012" izz="0.0008" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.006"/><geometry><cylinder radius="0.0375" length="0.012"/></geometry></collision>
    <collision><origin xyz="0 0 0.057"/><geometry><box size="0.068 0.088 0.09"/></geometry></collision>
  </link>

  <joint name="finger_left" type="prismatic">
    <parent link="gripper_base"/><child link="finger_left"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.0425" effort="235" velocity="0.075"/>
  </joint>
  <link name="finger_left">
    <inertial><origin xyz="0 0.015 0.13"/><mass value="0.1"/><inertia ixx="3e-5" iyy="3e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0.026 0.1145"/><geometry><box size="0.022 0.012 0.025"/></geometry></collision>
    <collision><origin xyz="0 0.010 0.1405"/><geometry><box size="0.022 0.020 0.047"/></geometry></collision>
  </link>

  <joint name="finger_right" type="prismatic">
    <parent link="gripper_base"/><child link="finger_right"/>
    <origin xyz="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.0425" effort="235" velocity="0.075"/>
    <mimic joint="finger_left" multiplier="1" offset="0"/>
  </joint>
  <link name="finger_right">
    <inertial><origin xyz="0 -0.015 0.13"/><mass value="0.1"/><inertia ixx="3e-5" iyy="3e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 -0.026 0.1145"/><geometry><box size="0.022 0.012 0.025"/></geometry></collision>
    <collision><origin xyz="0 -0.010 0.1405"/><geometry><box size="0.022 0.020 0.047"/></geometry></collision>
  </link>

  <joint name="tcp_fixed" type="fixed">
    <parent link="gripper_base"/><child link="tcp"/>
    <origin xyz="0 0 0.1425" rpy="0 0 0"/>
  </joint>
  <link name="tcp"/>
</robot>
