<mujoco model="coffee_table40">
  <!-- Validation scene (scenes/validation/README.md): a low 40 cm coffee table
       (1.0 x 0.5 m) in a living room, a sofa behind it.
       Conventions as scenes/README.md; the robot starts at the world origin facing +y, its
       front-most part (the arm mount's plate) at y = 0.84 m, so the furniture's front is 3 cm
       beyond it, as 8.1's table. Nothing of the stack is tuned on this scene. -->
  <include file="../../models/robot.xml"/>

  <asset>
    <material name="coffee_table40_wood" rgba="0.35 0.24 0.16 1" specular="0.2" shininess="0.3"/>
    <material name="coffee_table40_fabric" rgba="0.4 0.45 0.35 1" specular="0.05" shininess="0.1"/>
  </asset>

  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" rgba=".55 .55 .5 1" friction="0.8 0.005 0.0001"/>
    <light name="coffee_table40_sun" directional="true" pos="0.5 -0.5 3" dir="-0.2 0.35 -1" diffuse="0.6 0.6 0.6" specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="coffee_table40_fill" directional="true" pos="-0.5 2 3" dir="0.25 -0.3 -1" diffuse="0.35 0.35 0.35" specular="0 0 0" castshadow="false"/>
    <site name="start_point" type="cylinder" group="5" rgba="0.2 0.8 0.2 0.5" pos="0 0 0" euler="0 0 0" size="0.05 0.001"/>

    <!-- 40 cm coffee table: top x in [-0.5, 0.5], y in [0.87, 1.37], top face z = 0.40 -->
    <body name="coffee_table" pos="0 1.12 0">
      <geom name="coffee_table_top" type="box" pos="0 0 0.3875" size="0.5 0.25 0.0125" material="coffee_table40_wood" friction="0.6 0.005 0.0001"/>
      <geom name="coffee_table_leg_fl" type="box" pos="-0.4725 -0.2225 0.1875" size="0.0225 0.0225 0.1875" material="coffee_table40_wood" friction="0.6 0.005 0.0001"/>
      <geom name="coffee_table_leg_fr" type="box" pos="0.4725 -0.2225 0.1875" size="0.0225 0.0225 0.1875" material="coffee_table40_wood" friction="0.6 0.005 0.0001"/>
      <geom name="coffee_table_leg_bl" type="box" pos="-0.4725 0.2225 0.1875" size="0.0225 0.0225 0.1875" material="coffee_table40_wood" friction="0.6 0.005 0.0001"/>
      <geom name="coffee_table_leg_br" type="box" pos="0.4725 0.2225 0.1875" size="0.0225 0.0225 0.1875" material="coffee_table40_wood" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_coffee_table40" type="box" group="5" rgba="0 0 0 0" pos="0 1.12 0.40" euler="0 0 0" size="0.5 0.25 0.001"/>

    <!-- the sofa behind it: x in [-1.0, 1.0], seat y in [1.75, 2.45] at 0.45 m, back to 0.85 m -->
    <body name="sofa" pos="0 2.1 0">
      <geom name="sofa_seat" type="box" pos="0 0 0.225" size="1.0 0.35 0.225" material="coffee_table40_fabric" friction="0.6 0.005 0.0001"/>
      <geom name="sofa_back" type="box" pos="0 0.45 0.425" size="1.0 0.1 0.425" material="coffee_table40_fabric" friction="0.6 0.005 0.0001"/>
    </body>
  </worldbody>
</mujoco>
