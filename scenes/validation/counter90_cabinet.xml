<mujoco model="counter90_cabinet">
  <!-- Validation scene (scenes/validation/README.md): a 90 cm kitchen counter (0.6 m
       deep, solid to the floor) under a wall cabinet whose bottom board is 40 cm above the
       worktop.
       Conventions as scenes/README.md; the robot starts at the world origin facing +y, its
       front-most part at 0.70-0.85 m high (the UR5's shoulder at home) at about y = 0.90 m,
       so the furniture's front, at that height, is at y = 0.92 m (at 0.87 m the start check
       found the shoulder in it). Nothing of the stack is tuned on this scene. -->
  <include file="../../models/robot.xml"/>

  <asset>
    <material name="counter90_cabinet_laminate" rgba="0.92 0.92 0.89 1" specular="0.3" shininess="0.4"/>
    <material name="counter90_cabinet_door" rgba="0.45 0.55 0.6 1" specular="0.2" shininess="0.3"/>
    <material name="counter90_cabinet_wall" rgba="0.88 0.86 0.80 1" specular="0.1" shininess="0.1"/>
  </asset>

  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" rgba=".55 .55 .5 1" friction="0.8 0.005 0.0001"/>
    <light name="counter90_cabinet_sun" directional="true" pos="0.5 -0.5 3" dir="-0.2 0.35 -1" diffuse="0.6 0.6 0.6" specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="counter90_cabinet_fill" directional="true" pos="-0.5 2 3" dir="0.25 -0.3 -1" diffuse="0.35 0.35 0.35" specular="0 0 0" castshadow="false"/>
    <site name="start_point" type="cylinder" group="5" rgba="0.2 0.8 0.2 0.5" pos="0 0 0" euler="0 0 0" size="0.05 0.001"/>

    <!-- the wall: front face y = 1.52, 2.4 m high -->
    <body name="wall" pos="0 1.57 0">
      <geom name="wall_panel" type="box" pos="0 0 1.2" size="1.5 0.05 1.2" material="counter90_cabinet_wall" friction="0.6 0.005 0.0001"/>
    </body>

    <!-- 90 cm counter: worktop x in [-0.6, 0.6], y in [0.92, 1.52], top face z = 0.90 (a 3 cm
         worktop on an 87 cm base cabinet) -->
    <body name="counter" pos="0 1.22 0">
      <geom name="counter_base" type="box" pos="0 0 0.435" size="0.6 0.3 0.435" material="counter90_cabinet_door" friction="0.6 0.005 0.0001"/>
      <geom name="counter_top" type="box" pos="0 0 0.885" size="0.6 0.3 0.015" material="counter90_cabinet_laminate" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_counter90" type="box" group="5" rgba="0 0 0 0" pos="0 1.22 0.90" euler="0 0 0" size="0.6 0.3 0.001"/>

    <!-- the wall cabinet: x in [-0.6, 0.6], y in [1.17, 1.52] (35 cm deep), z in [1.30, 2.00] -->
    <body name="wall_cabinet" pos="0 1.345 0">
      <geom name="wall_cabinet_box" type="box" pos="0 0 1.65" size="0.6 0.175 0.35" material="counter90_cabinet_door" friction="0.6 0.005 0.0001"/>
    </body>
  </worldbody>
</mujoco>
