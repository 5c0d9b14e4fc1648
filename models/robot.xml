<!--
  The assistive robot of the paper: a Merits Pioneer 10 class mobility scooter carrying a UR5 arm
  with a Robotiq 2F-85 gripper, five Occipital Structure sensors, an EPSON H801A class projector and
  a dual laser pointer held by the seated user.

  Frames. The scooter body frame is the vehicle frame V of DESIGN.md: origin on the floor at the
  centre of the footprint, x right, y forward, z up. The UR5 links follow ur_description (the same
  frames as models/ur5_2f85.urdf, which the stack reads); tests keep the two equal.

  Contact groups. contype/conaffinity bit 1: environment, objects, scooter body; bit 2: arm and
  gripper. Arm links do not collide with each other (self-collision is the planner's job), but
  collide with everything else.

  Geom groups: 0 environment and objects, 1 robot, 3 tags, 4 laser device (ignored by ray casts),
  5 invisible helper sites. Include this file first in every scene: it sets compiler, options and
  visual settings for the whole model.
-->
<mujoco model="scooter_robot">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.002" cone="elliptic" impratio="10" solver="Newton" iterations="100"
          tolerance="1e-10" noslip_iterations="0">
    <flag multiccd="enable"/>
  </option>
  <!-- Room for ~400 contacts and 2000 constraint rows (30 objects resting: ~250 contacts). MuJoCo
       2.2 sizes its stack from njmax quadratically: njmax 8000 meant 2.5 GB and 2 s per mjData;
       2000 gives 160 MB and 0.12 s. -->
  <size nconmax="400" njmax="2000"/>
  <visual>
    <global offwidth="1920" offheight="1080" fovy="45"/>
    <quality shadowsize="2048"/>
    <map znear="0.01" zfar="60"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.45 0.45 0.45" specular="0.1 0.1 0.1"/>
  </visual>

  <default>
    <default class="robot">
      <geom contype="2" conaffinity="1" group="1" friction="0.6 0.005 0.0001" condim="3"/>
      <joint armature="0.1" damping="2"/>
      <default class="robot_visual">
        <geom contype="0" conaffinity="0" group="1" mass="0"/>
      </default>
      <default class="pad">
        <!-- Silicone finger pads: high friction, torsional friction (condim 4). Contact priority:
             a pad's contact takes the pad's parameters (condim, friction, solref, solimp), so the
             twin's static friction (src/twin/grip.cpp) can make the pads' contacts frictionless
             while the object sticks. Stiff (solref 0.004 1, solimp 0.95 0.99 0.001, the pads of
             MuJoCo Menagerie's 2F-85, derived from Robotiq's CAD): silicone pads on a rigid
             linkage give well under a millimetre at 100 N. The softer 0.012 1 / 0.925 0.97 0.001
             used before let the pads sink 10 mm into the 18 mm marker at the 100 N squeeze and
             pass through it (measured: grasp-eval, the marker lying), and the fingers then past
             their closed stop (the sponge's -42 mm). -->
        <geom type="capsule" size="0.004" friction="1.0 0.01 0.0002" condim="4" priority="1"
              solref="0.004 1" solimp="0.95 0.99 0.001" rgba="0.15 0.15 0.15 1" mass="0.005"/>
      </default>
    </default>
    <default class="chassis">
      <geom contype="1" conaffinity="2" group="1" friction="0.6 0.005 0.0001" rgba="0.12 0.2 0.45 1"/>
    </default>
  </default>

  <worldbody>
    <body name="scooter" pos="0 0 0">
      <joint name="base_x" type="slide" axis="1 0 0" damping="0" armature="0"/>
      <joint name="base_y" type="slide" axis="0 1 0" damping="0" armature="0"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1" damping="0" armature="0"/>
      <inertial pos="0 -0.1 0.3" mass="110" diaginertia="12 6 16"/>

      <!-- Chassis (collides with the arm), wheels and seat (visual). -->
      <geom name="chassis" class="chassis" type="box" size="0.28 0.55 0.08" pos="0 0 0.16"/>
      <geom name="seat" class="chassis" type="box" size="0.24 0.22 0.06" pos="0 -0.30 0.58"/>
      <geom name="seat_back" class="chassis" type="box" size="0.24 0.04 0.25" pos="0 -0.52 0.88"/>
      <geom name="tiller" class="chassis" type="box" size="0.04 0.04 0.34" pos="0 0.36 0.58"/>
      <geom name="handlebar" class="chassis" type="capsule" size="0.015" fromto="-0.26 0.36 0.92 0.26 0.36 0.92" rgba="0.1 0.1 0.1 1"/>
      <!-- The arm's mount (models/README.md derives it): a bracket under the front of the deck, a
           0.10 m square post and a 0.18 m square, 15 mm plate under the UR5's 149 mm foot; the
           flange 0.70 m above the floor, 0.75 m ahead of the footprint's centre. -->
      <geom name="arm_bracket" class="chassis" type="box" size="0.08 0.14 0.02" pos="0 0.67 0.22" rgba="0.3 0.3 0.32 1"/>
      <geom name="arm_post" class="chassis" type="box" size="0.05 0.05 0.2225" pos="0 0.75 0.4625" rgba="0.3 0.3 0.32 1"/>
      <geom name="arm_plate" class="chassis" type="box" size="0.09 0.09 0.0075" pos="0 0.75 0.6925" rgba="0.3 0.3 0.32 1"/>
      <geom name="post_left" class="chassis" type="capsule" size="0.018" fromto="-0.315 0.42 0.24 -0.315 0.42 1.54" rgba="0.25 0.25 0.25 1"/>
      <geom name="post_right" class="chassis" type="capsule" size="0.018" fromto="0.315 0.42 0.24 0.315 0.42 1.49" rgba="0.25 0.25 0.25 1"/>
      <geom name="crossbar" class="chassis" type="capsule" size="0.015" fromto="-0.315 0.42 1.48 0.315 0.42 1.48" rgba="0.25 0.25 0.25 1"/>

      <!-- Handlebar basket: the drop target of pick-and-drop. Inner volume 0.33 x 0.21 x 0.18 m
           (between the walls' inner faces, x +-0.165, y 0.415 .. 0.625; basket_volume is that
           volume: the judge's "inside the walls"). -->
      <geom name="basket_bottom" class="chassis" type="box" size="0.165 0.105 0.004" pos="0 0.52 0.704" rgba="0.55 0.5 0.4 1"/>
      <geom name="basket_front" class="chassis" type="box" size="0.165 0.004 0.09" pos="0 0.629 0.79" rgba="0.55 0.5 0.4 1"/>
      <geom name="basket_back" class="chassis" type="box" size="0.165 0.004 0.09" pos="0 0.411 0.79" rgba="0.55 0.5 0.4 1"/>
      <geom name="basket_left" class="chassis" type="box" size="0.004 0.105 0.09" pos="-0.169 0.52 0.79" rgba="0.55 0.5 0.4 1"/>
      <geom name="basket_right" class="chassis" type="box" size="0.004 0.105 0.09" pos="0.169 0.52 0.79" rgba="0.55 0.5 0.4 1"/>
      <site name="basket_volume" type="box" size="0.165 0.105 0.09" pos="0 0.52 0.79" group="5" rgba="0 0 0 0"/>

      <!-- The seated user (visual only). -->

      <!-- Five Structure sensors (DESIGN §2): two mirrored groups 0.63 m apart at 1.14 m, 25 and
           55 deg down; one at 1.56 m, 44 deg down; all turned 20 deg inward. fovy 45 deg at
           640x480 gives 57.8 x 45 deg. Camera frames look along -z with y up (MuJoCo). -->
      <camera name="sensor_left_25" pos="-0.34 0.44 1.14" fovy="45" xyaxes="0.939693 -0.342020 0 0.144544 0.397131 0.906308"/>
      <camera name="sensor_left_55" pos="-0.29 0.44 1.14" fovy="45" xyaxes="0.939693 -0.342020 0 0.280166 0.769751 0.573576"/>
      <camera name="sensor_right_25" pos="0.34 0.44 1.14" fovy="45" xyaxes="0.939693 0.342020 0 -0.144544 0.397131 0.906308"/>
      <camera name="sensor_right_55" pos="0.29 0.44 1.14" fovy="45" xyaxes="0.939693 0.342020 0 -0.280166 0.769751 0.573576"/>
      <camera name="sensor_high_44" pos="-0.315 0.44 1.56" fovy="45" xyaxes="0.939693 -0.342020 0 0.237587 0.652765 0.719340"/>

      <!-- Projector (EPSON H801A class, 1920x1080, throw ratio ~1.4: fovy 22.5 deg), 52.5 deg down:
           its image spans 0.5 to 1.15 m ahead of the arm's base on a 46 cm table (35 deg, as
           before, lit only the table's far edge and beyond). -->
      <camera name="projector" pos="0 0.44 1.46" fovy="22.5" xyaxes="1 0 0 0 0.793353 0.608761"/>

      <!-- What is only seen (wheels, the seated user, sensor and projector housings), in a body
           of its own: MuJoCo 2.2 pairs every geom of a body whose box meets another's, so these
           18 made the scooter's 32 geoms, and a body with no colliding geom leaves the
           broadphase. At the scooter's origin; its geoms are massless, and MuJoCo wants a body
           to weigh something: 1 g (the scooter is 110 kg). -->
      <body name="scooter_shell">
        <inertial pos="0 0 0" mass="0.001" diaginertia="1e-7 1e-7 1e-7"/>
        <geom class="robot_visual" type="cylinder" size="0.13 0.04" pos="-0.27 0.42 0.13" quat="0.7071068 0 0.7071068 0" rgba="0.05 0.05 0.05 1"/>
        <geom class="robot_visual" type="cylinder" size="0.13 0.04" pos="0.27 0.42 0.13" quat="0.7071068 0 0.7071068 0" rgba="0.05 0.05 0.05 1"/>
        <geom class="robot_visual" type="cylinder" size="0.13 0.04" pos="-0.27 -0.42 0.13" quat="0.7071068 0 0.7071068 0" rgba="0.05 0.05 0.05 1"/>
        <geom class="robot_visual" type="cylinder" size="0.13 0.04" pos="0.27 -0.42 0.13" quat="0.7071068 0 0.7071068 0" rgba="0.05 0.05 0.05 1"/>
        <geom class="robot_visual" type="capsule" size="0.15" fromto="0 -0.36 0.75 0 -0.38 1.12" rgba="0.3 0.45 0.3 1"/>
        <geom class="robot_visual" type="sphere" size="0.1" pos="0 -0.32 1.43" rgba="0.85 0.7 0.6 1"/>
        <geom class="robot_visual" type="capsule" size="0.065" fromto="-0.1 -0.32 0.69 -0.1 0.0 0.69" rgba="0.2 0.2 0.35 1"/>
        <geom class="robot_visual" type="capsule" size="0.065" fromto="0.1 -0.32 0.69 0.1 0.0 0.69" rgba="0.2 0.2 0.35 1"/>
        <geom class="robot_visual" type="capsule" size="0.05" fromto="-0.1 0.02 0.66 -0.1 0.1 0.28" rgba="0.2 0.2 0.35 1"/>
        <geom class="robot_visual" type="capsule" size="0.05" fromto="0.1 0.02 0.66 0.1 0.1 0.28" rgba="0.2 0.2 0.35 1"/>
        <geom class="robot_visual" type="capsule" size="0.04" fromto="0.20 -0.34 1.235 0.22 0.26 0.93" rgba="0.3 0.45 0.3 1"/>
        <geom class="robot_visual" type="box" size="0.06 0.012 0.015" pos="-0.34 0.43 1.14" rgba="0.6 0.6 0.65 1"/>
        <geom class="robot_visual" type="box" size="0.06 0.012 0.015" pos="-0.29 0.43 1.11" rgba="0.6 0.6 0.65 1"/>
        <geom class="robot_visual" type="box" size="0.06 0.012 0.015" pos="0.34 0.43 1.14" rgba="0.6 0.6 0.65 1"/>
        <geom class="robot_visual" type="box" size="0.06 0.012 0.015" pos="0.29 0.43 1.11" rgba="0.6 0.6 0.65 1"/>
        <geom class="robot_visual" type="box" size="0.06 0.012 0.015" pos="-0.315 0.43 1.56" rgba="0.6 0.6 0.65 1"/>
        <geom class="robot_visual" type="box" size="0.15 0.11 0.045" pos="0 0.36 1.50" rgba="0.92 0.92 0.9 1"/>
      </body>

      <!-- UR5, mounted on the plate with its base x axis pointing forward (vehicle +y). -->
      <body name="ur5_base" pos="0 0.75 0.70" quat="0.7071068 0 0 0.7071068" childclass="robot">
        <inertial pos="0 0 0.03" mass="4.0" diaginertia="0.0061 0.0061 0.0056"/>
        <geom name="ur5_base_geom" type="cylinder" size="0.075 0.043" pos="0 0 0.043" rgba="0.7 0.7 0.72 1"/>
        <body name="shoulder_link" pos="0 0 0.089159">
          <joint name="shoulder_pan" axis="0 0 1" range="-360 360"/>
          <inertial pos="0 0 0" mass="3.7" diaginertia="0.010267 0.010267 0.00666"/>
          <geom type="cylinder" size="0.06 0.06" pos="0 0 0" rgba="0.35 0.55 0.75 1"/>
          <geom type="cylinder" size="0.06 0.07" pos="0 0.07 0" quat="0.7071068 0.7071068 0 0" rgba="0.7 0.7 0.72 1"/>
          <body name="upper_arm_link" pos="0 0.13585 0" quat="0.7071068 0 0.7071068 0">
            <joint name="shoulder_lift" axis="0 1 0" range="-360 360"/>
            <inertial pos="0 0 0.28" mass="8.393" diaginertia="0.2269 0.2269 0.0151"/>
            <geom type="capsule" size="0.054" fromto="0 0 0.06 0 0 0.38" rgba="0.7 0.7 0.72 1"/>
            <geom type="cylinder" size="0.058 0.065" pos="0 -0.06 0.425" quat="0.7071068 0.7071068 0 0" rgba="0.35 0.55 0.75 1"/>
            <body name="forearm_link" pos="0 -0.1197 0.425">
              <joint name="elbow" axis="0 1 0" range="-180 180"/>  <!-- ur_description: the elbow folds into itself beyond +-180 -->
              <inertial pos="0 0 0.25" mass="2.275" diaginertia="0.0494 0.0494 0.004095"/>
              <geom type="capsule" size="0.04" fromto="0 0 0.05 0 0 0.35" rgba="0.7 0.7 0.72 1"/>
              <geom type="cylinder" size="0.045 0.05" pos="0 0.03 0.39225" quat="0.7071068 0.7071068 0 0" rgba="0.35 0.55 0.75 1"/>
              <body name="wrist_1_link" pos="0 0 0.39225" quat="0.7071068 0 0.7071068 0">
                <joint name="wrist_1" axis="0 1 0" range="-360 360"/>
                <inertial pos="0 0.093 0" mass="1.219" diaginertia="0.0021942 0.0021942 0.0021942"/>
                <geom type="cylinder" size="0.045 0.045" pos="0 0.093 0" rgba="0.7 0.7 0.72 1"/>
                <body name="wrist_2_link" pos="0 0.093 0">
                  <joint name="wrist_2" axis="0 0 1" range="-360 360"/>
                  <inertial pos="0 0 0.09465" mass="1.219" diaginertia="0.0021942 0.0021942 0.0021942"/>
                  <geom type="cylinder" size="0.045 0.045" pos="0 0 0.09465" quat="0.7071068 0.7071068 0 0" rgba="0.35 0.55 0.75 1"/>
                  <body name="wrist_3_link" pos="0 0 0.09465">
                    <joint name="wrist_3" axis="0 1 0" range="-360 360"/>
                    <inertial pos="0 0.0650 0" mass="0.1879" diaginertia="0.000132 0.000132 0.0001845"/>
                    <geom type="cylinder" size="0.0375 0.0165" pos="0 0.0658 0" quat="0.7071068 0.7071068 0 0" rgba="0.6 0.6 0.62 1"/>

                    <!-- Robotiq 2F-85 on the tool flange (tool0): z = approach, y = closing
                         direction, x = hand axis. Force-limited parallel closing: both fingers on
                         slide joints coupled by an equality; the twin's GripperDriver limits the
                         motor force. Stroke 0-85 mm between the pads. -->
                    <body name="gripper_base" pos="0 0.0823 0" quat="0.7071068 -0.7071068 0 0">
                      <inertial pos="0 0 0.05" mass="0.7" diaginertia="0.0012 0.0012 0.0008"/>
                      <site name="tool0" pos="0 0 0" size="0.005" group="5"/>
                      <geom type="cylinder" size="0.0375 0.006" pos="0 0 0.006" rgba="0.1 0.1 0.1 1"/>
                      <geom name="gripper_body" type="box" size="0.034 0.044 0.045" pos="0 0 0.057" rgba="0.15 0.15 0.16 1"/>
                      <site name="tcp" pos="0 0 0.1425" size="0.004" group="5"/>
                      <body name="finger_left">
                        <joint name="finger_left" type="slide" solreflimit="0.004 1" solimplimit="0.95 0.99 0.001" axis="0 1 0" range="0 0.0425" armature="0.01" damping="5"/>
                        <inertial pos="0 0.015 0.13" mass="0.1" diaginertia="3e-5 3e-5 1e-5"/>
                        <geom name="knuckle_left" type="box" size="0.011 0.006 0.0125" pos="0 0.026 0.1145" rgba="0.2 0.2 0.22 1"/>
                        <geom name="finger_left_plate" type="box" size="0.011 0.004 0.0215" pos="0 0.012 0.1385" rgba="0.3 0.3 0.32 1"/>
                        <geom name="pad_left_a" class="pad" fromto="-0.0065 0.004 0.1265 -0.0065 0.004 0.1585"/>
                        <geom name="pad_left_b" class="pad" fromto="0.0065 0.004 0.1265 0.0065 0.004 0.1585"/>
                      </body>
                      <body name="finger_right">
                        <joint name="finger_right" type="slide" solreflimit="0.004 1" solimplimit="0.95 0.99 0.001" axis="0 -1 0" range="0 0.0425" armature="0.01" damping="5"/>
                        <inertial pos="0 -0.015 0.13" mass="0.1" diaginertia="3e-5 3e-5 1e-5"/>
                        <geom name="knuckle_right" type="box" size="0.011 0.006 0.0125" pos="0 -0.026 0.1145" rgba="0.2 0.2 0.22 1"/>
                        <geom name="finger_right_plate" type="box" size="0.011 0.004 0.0215" pos="0 -0.012 0.1385" rgba="0.3 0.3 0.32 1"/>
                        <geom name="pad_right_a" class="pad" fromto="-0.0065 -0.004 0.1265 -0.0065 -0.004 0.1585"/>
                        <geom name="pad_right_b" class="pad" fromto="0.0065 -0.004 0.1265 0.0065 -0.004 0.1585"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- The user's left arm, holding the laser device: a mocap body the twin puts at the
         shoulder, its +y towards the device (LaserDevice::set; models/README.md, "The seated
         user": the pointing reach 0.60 m). In the device's group (4): drawn in the overview
         camera with it, never by the sensors, never met by the beams. -->
    <body name="user_arm" mocap="true" pos="-0.20 -0.34 1.235">
      <geom type="capsule" size="0.04" fromto="0 0 0 0 0.56 0" contype="0" conaffinity="0" group="4" mass="0" rgba="0.3 0.45 0.3 1"/>
    </body>

    <!-- Dual laser pointer held by the user: two parallel 650 nm beams along the device's +y,
         0.03 m apart along its x. A mocap body the Operator moves; ray casts skip group 4. -->
    <body name="laser_pointer" mocap="true" pos="0.2 0.1 1.0">
      <geom name="laser_pointer_body" type="box" size="0.025 0.07 0.012" contype="0" conaffinity="0" group="4" mass="0" rgba="0.8 0.1 0.1 1"/>
      <site name="laser_beam_a" pos="-0.015 0.07 0" size="0.003" group="5"/>
      <site name="laser_beam_b" pos="0.015 0.07 0" size="0.003" group="5"/>
    </body>
  </worldbody>

  <contact>
    <exclude body1="scooter" body2="ur5_base"/>
  </contact>

  <equality>
    <!-- Parallel closing: the right finger mirrors the left. The linkage, like the fingers'
         stops (their joints' solreflimit), is rigid: MuJoCo's default solimp let the mirror lag
         2.2 mm and the stops give way 21-28 mm a finger under the 2 x 100 N squeeze (widths of
         -42 to -56 mm read). -->
    <joint joint1="finger_right" joint2="finger_left" polycoef="0 1 0 0 0" solref="0.004 1" solimp="0.95 0.99 0.001"/>
  </equality>

  <actuator>
    <!-- Planar drive of the scooter base: velocity servos (ctrl in m/s, rad/s, world axes). -->
    <velocity name="base_x_vel" joint="base_x" kv="20000" ctrlrange="-3 3"/>
    <velocity name="base_y_vel" joint="base_y" kv="20000" ctrlrange="-3 3"/>
    <velocity name="base_yaw_vel" joint="base_yaw" kv="4000" ctrlrange="-3 3"/>
    <!-- UR5 joint torques (rated 150 Nm for the base joints, 28 Nm for the wrists); the twin's
         ArmDriver closes a PD loop with gravity compensation around them. -->
    <motor name="shoulder_pan_motor" joint="shoulder_pan" ctrlrange="-150 150"/>
    <motor name="shoulder_lift_motor" joint="shoulder_lift" ctrlrange="-150 150"/>
    <motor name="elbow_motor" joint="elbow" ctrlrange="-150 150"/>
    <motor name="wrist_1_motor" joint="wrist_1" ctrlrange="-28 28"/>
    <motor name="wrist_2_motor" joint="wrist_2" ctrlrange="-28 28"/>
    <motor name="wrist_3_motor" joint="wrist_3" ctrlrange="-28 28"/>
    <!-- Finger drive (force on the left finger's joint; the grip force is half of it, the
         equality carries the other half to the right finger). 2 x 235 N at most. -->
    <motor name="gripper_motor" joint="finger_left" ctrlrange="-470 470"/>
  </actuator>
</mujoco>
