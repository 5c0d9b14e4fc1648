<mujoco model="desk75_wall">
  <!-- Validation scene (scenes/validation/README.md): a 75 cm desk, 1.2 x 0.6 m, its back
       against a wall (a home office): objects at the desk's back edge stand at the wall.
       Conventions as scenes/README.md; the robot starts at the world origin facing +y, its
       front-most part at 0.70-0.85 m high (the UR5's shoulder at home) at about y = 0.90 m,
       so the furniture's front, at that height, is at y = 0.92 m (at 0.87 m the start check
       found the shoulder in it). Nothing of the stack is tuned on this scene. -->
  <include file="../../models/robot.xml"/>

  <asset>
    <material name="desk75_wall_wood" rgba="0.78 0.66 0.5 1" specular="0.2" shininess="0.3"/>
    <material name="desk75_wall_wall" rgba="0.88 0.86 0.80 1" specular="0.1" shininess="0.1"/>
  </asset>

  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" rgba=".55 .55 .5 1" friction="0.8 0.005 0.0001"/>
    <light name="desk75_wall_sun" directional="true" pos="0.5 -0.5 3" dir="-0.2 0.35 -1" diffuse="0.6 0.6 0.6" specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="desk75_wall_fill" directional="true" pos="-0.5 2 3" dir="0.25 -0.3 -1" diffuse="0.35 0.35 0.35" specular="0 0 0" castshadow="false"/>
    <site name="start_point" type="cylinder" group="5" rgba="0.2 0.8 0.2 0.5" pos="0 0 0" euler="0 0 0" size="0.05 0.001"/>

    <!-- the wall: front face y = 1.52, 1.5 m high -->
    <body name="wall" pos="0 1.57 0">
      <geom name="wall_panel" type="box" pos="0 0 0.75" size="1.5 0.05 0.75" material="desk75_wall_wall" friction="0.6 0.005 0.0001"/>
    </body>

    <!-- 75 cm desk: top x in [-0.6, 0.6], y in [0.92, 1.52], top face z = 0.75 -->
    <body name="desk" pos="0 1.22 0">
      <geom name="desk_top" type="box" pos="0 0 0.7375" size="0.6 0.3 0.0125" material="desk75_wall_wood" friction="0.6 0.005 0.0001"/>
      <geom name="desk_leg_fl" type="box" pos="-0.5775 -0.2775 0.3625" size="0.0225 0.0225 0.3625" material="desk75_wall_wood" friction="0.6 0.005 0.0001"/>
      <geom name="desk_leg_fr" type="box" pos="0.5775 -0.2775 0.3625" size="0.0225 0.0225 0.3625" material="desk75_wall_wood" friction="0.6 0.005 0.0001"/>
      <geom name="desk_leg_bl" type="box" pos="-0.5775 0.2775 0.3625" size="0.0225 0.0225 0.3625" material="desk75_wall_wood" friction="0.6 0.005 0.0001"/>
      <geom name="desk_leg_br" type="box" pos="0.5775 0.2775 0.3625" size="0.0225 0.0225 0.3625" material="desk75_wall_wood" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_desk75" type="box" group="5" rgba="0 0 0 0" pos="0 1.22 0.75" euler="0 0 0" size="0.6 0.3 0.001"/>
  </worldbody>
</mujoco>
