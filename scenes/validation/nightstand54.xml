<mujoco model="nightstand54">
  <!-- Validation scene (scenes/validation/README.md): a 54 cm bedside table, one
       solid box from the floor (0.45 x 0.40 m top), against the bedroom wall, the bed to its
       left.
       Conventions as scenes/README.md; the robot starts at the world origin facing +y, its
       front-most part (the arm mount's plate) at y = 0.84 m, so the furniture's front is 3 cm
       beyond it, as 8.1's table. Nothing of the stack is tuned on this scene. -->
  <include file="../../models/robot.xml"/>

  <asset>
    <material name="nightstand54_wood" rgba="0.5 0.34 0.22 1" specular="0.2" shininess="0.3"/>
    <material name="nightstand54_wall" rgba="0.86 0.86 0.9 1" specular="0.1" shininess="0.1"/>
    <material name="nightstand54_linen" rgba="0.75 0.8 0.88 1" specular="0.05" shininess="0.1"/>
  </asset>

  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" rgba=".55 .55 .5 1" friction="0.8 0.005 0.0001"/>
    <light name="nightstand54_sun" directional="true" pos="0.5 -0.5 3" dir="-0.2 0.35 -1" diffuse="0.6 0.6 0.6" specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="nightstand54_fill" directional="true" pos="-0.5 2 3" dir="0.25 -0.3 -1" diffuse="0.35 0.35 0.35" specular="0 0 0" castshadow="false"/>
    <site name="start_point" type="cylinder" group="5" rgba="0.2 0.8 0.2 0.5" pos="0 0 0" euler="0 0 0" size="0.05 0.001"/>

    <!-- the wall: front face y = 1.28, 1.5 m high -->
    <body name="wall" pos="0 1.33 0">
      <geom name="wall_panel" type="box" pos="0 0 0.75" size="2.2 0.05 0.75" material="nightstand54_wall" friction="0.6 0.005 0.0001"/>
    </body>

    <!-- 54 cm nightstand, solid to the floor: top x in [-0.225, 0.225], y in [0.87, 1.27],
         top face z = 0.54 (a 2 cm top on a 52 cm carcass) -->
    <body name="nightstand" pos="0 1.07 0">
      <geom name="nightstand_carcass" type="box" pos="0 0 0.26" size="0.225 0.2 0.26" material="nightstand54_wood" friction="0.6 0.005 0.0001"/>
      <geom name="nightstand_top" type="box" pos="0 0 0.53" size="0.225 0.2 0.01" material="nightstand54_wood" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_nightstand54" type="box" group="5" rgba="0 0 0 0" pos="0 1.07 0.54" euler="0 0 0" size="0.225 0.2 0.001"/>

    <!-- the bed to the scooter's left, its head at the wall: x in [-1.95, -0.45], y in
         [-0.72, 1.28], mattress top 0.5 m; headboard 1.1 m -->
    <body name="bed" pos="-1.2 0 0">
      <geom name="bed_base" type="box" pos="0 0.28 0.25" size="0.75 1.0 0.25" material="nightstand54_linen" friction="0.6 0.005 0.0001"/>
      <geom name="bed_headboard" type="box" pos="0 1.25 0.55" size="0.75 0.03 0.55" material="nightstand54_wood" friction="0.6 0.005 0.0001"/>
    </body>
  </worldbody>
</mujoco>
