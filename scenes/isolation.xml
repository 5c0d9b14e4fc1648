<mujoco model="isolation">
  <!-- Conventions read by the twin (see scenes/README.md):
       * start_point*: site on the floor (z = 0); its position and yaw (euler, degrees) are the
         robot's start pose; its local +y is the robot's forward direction.
       * surface_<id>: invisible box site (group 5) at the centre of the usable top area of a
         surface, axis-aligned with the furniture; size = half extents (x, y, 0.001); its z is
         exactly the top face. In the site's frame the FRONT edge (the side a parked scooter
         faces) is at local -y, so a scooter parked at that surface has the site's yaw.
       * tag_<id>_<k> (kitchen_pnp): k = 1..4 from the scooter's left to right, 7 cm apart along
         the site's local x, 4 cm behind the front edge; each has a 1 mm visual geom
         tag_<id>_<k>_geom (group 1, non-colliding) lying on the surface.
       * Furniture: static boxes in joint-less bodies (group 0). Sites and tag geoms are in
         the worldbody in WORLD coordinates: move them together with their furniture. -->
  <include file="../models/robot.xml"/>

  <asset>
    <material name="isolation_wood" rgba="0.62 0.44 0.26 1" specular="0.2" shininess="0.3"/>
  </asset>

  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" rgba=".55 .55 .5 1" friction="0.8 0.005 0.0001"/>
    <light name="isolation_sun" directional="true" pos="0.5 -0.5 3" dir="-0.2 0.35 -1" diffuse="0.6 0.6 0.6" specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="isolation_fill" directional="true" pos="-0.5 2 3" dir="0.25 -0.3 -1" diffuse="0.35 0.35 0.35" specular="0 0 0" castshadow="false"/>

    <!-- robot start pose = world origin, facing +y (stationary in 8.1) -->
    <site name="start_point" type="cylinder" group="5" rgba="0.2 0.8 0.2 0.5" pos="0 0 0" euler="0 0 0" size="0.05 0.001"/>

    <!-- 46 cm table: top x in [-0.55, 0.55], y in [0.87, 1.47], top face z = 0.46 -->
    <body name="table46" pos="0 1.17 0" euler="0 0 0">
      <geom name="table46_top" type="box" pos="0 0 0.4475" size="0.55 0.3 0.0125" material="isolation_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table46_leg_fl" type="box" pos="-0.4975 -0.2475 0.2175" size="0.0225 0.0225 0.2175" material="isolation_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table46_leg_fr" type="box" pos="0.4975 -0.2475 0.2175" size="0.0225 0.0225 0.2175" material="isolation_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table46_leg_bl" type="box" pos="-0.4975 0.2475 0.2175" size="0.0225 0.0225 0.2175" material="isolation_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table46_leg_br" type="box" pos="0.4975 0.2475 0.2175" size="0.0225 0.0225 0.2175" material="isolation_wood" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_table46" type="box" group="5" rgba="0 0 0 0" pos="0 1.17 0.46" euler="0 0 0" size="0.55 0.3 0.001"/>

  </worldbody>
</mujoco>
