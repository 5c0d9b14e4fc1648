<mujoco model="kitchen_insitu">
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
    <material name="kitchen_insitu_wood" rgba="0.62 0.44 0.26 1" specular="0.2" shininess="0.3"/>
    <material name="kitchen_insitu_darkwood" rgba="0.42 0.28 0.17 1" specular="0.2" shininess="0.3"/>
    <material name="kitchen_insitu_laminate" rgba="0.92 0.92 0.89 1" specular="0.3" shininess="0.4"/>
    <material name="kitchen_insitu_wall" rgba="0.88 0.86 0.80 1" specular="0.1" shininess="0.1"/>
  </asset>

  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" rgba=".55 .55 .5 1" friction="0.8 0.005 0.0001"/>
    <light name="kitchen_insitu_sun" directional="true" pos="1 -1 4" dir="-0.25 0.3 -1" diffuse="0.6 0.6 0.6" specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="kitchen_insitu_fill" directional="true" pos="-1 1 4" dir="0.3 -0.2 -1" diffuse="0.35 0.35 0.35" specular="0 0 0" castshadow="false"/>

    <!-- room: floor inside x in [-3, 3], y in [-2.5, 2.5]; low walls (1.2 m) on all four sides -->
    <body name="room">
      <geom name="room_wall_north" type="box" pos="0 2.55 0.6" size="3.1 0.05 0.6" material="kitchen_insitu_wall" friction="0.6 0.005 0.0001"/>
      <geom name="room_wall_south" type="box" pos="0 -2.55 0.6" size="3.1 0.05 0.6" material="kitchen_insitu_wall" friction="0.6 0.005 0.0001"/>
      <geom name="room_wall_east" type="box" pos="3.05 0 0.6" size="0.05 2.5 0.6" material="kitchen_insitu_wall" friction="0.6 0.005 0.0001"/>
      <geom name="room_wall_west" type="box" pos="-3.05 0 0.6" size="0.05 2.5 0.6" material="kitchen_insitu_wall" friction="0.6 0.005 0.0001"/>
    </body>

    <!-- Start Point 1 (8.2): open floor, >= 1.5 m from every piece of furniture, facing +y -->
    <site name="start_point_1" type="cylinder" group="5" rgba="0.2 0.8 0.2 0.5" pos="0.2 -0.3 0" euler="0 0 0" size="0.05 0.001"/>

    <!-- 73 cm table near the west wall, front (long side) facing +x: x in [-2.7, -2.1], y in [-0.95, -0.05] -->
    <body name="table73" pos="-2.4 -0.5 0" euler="0 0 90">
      <geom name="table73_top" type="box" pos="0 0 0.7175" size="0.45 0.3 0.0125" material="kitchen_insitu_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table73_leg_fl" type="box" pos="-0.3975 -0.2475 0.3525" size="0.0225 0.0225 0.3525" material="kitchen_insitu_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table73_leg_fr" type="box" pos="0.3975 -0.2475 0.3525" size="0.0225 0.0225 0.3525" material="kitchen_insitu_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table73_leg_bl" type="box" pos="-0.3975 0.2475 0.3525" size="0.0225 0.0225 0.3525" material="kitchen_insitu_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table73_leg_br" type="box" pos="0.3975 0.2475 0.3525" size="0.0225 0.0225 0.3525" material="kitchen_insitu_wood" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_table73" type="box" group="5" rgba="0 0 0 0" pos="-2.4 -0.5 0.73" euler="0 0 90" size="0.45 0.3 0.001"/>

    <!-- 31 cm coffee table near the east wall, front (long side) facing -x: x in [2.2, 2.7], y in [-0.9, -0.1] -->
    <body name="table31" pos="2.45 -0.5 0" euler="0 0 -90">
      <geom name="table31_top" type="box" pos="0 0 0.2975" size="0.4 0.25 0.0125" material="kitchen_insitu_laminate" friction="0.6 0.005 0.0001"/>
      <geom name="table31_leg_fl" type="box" pos="-0.345 -0.195 0.1425" size="0.025 0.025 0.1425" material="kitchen_insitu_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="table31_leg_fr" type="box" pos="0.345 -0.195 0.1425" size="0.025 0.025 0.1425" material="kitchen_insitu_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="table31_leg_bl" type="box" pos="-0.345 0.195 0.1425" size="0.025 0.025 0.1425" material="kitchen_insitu_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="table31_leg_br" type="box" pos="0.345 0.195 0.1425" size="0.025 0.025 0.1425" material="kitchen_insitu_darkwood" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_table31" type="box" group="5" rgba="0 0 0 0" pos="2.45 -0.5 0.31" euler="0 0 -90" size="0.4 0.25 0.001"/>

    <!-- bookshelf 0.80 x 0.32 x 1.00 against the north wall, open front facing -y; top board 0.98-1.00, middle board 0.67-0.69 (clear height 0.29), lower boards 0.36-0.38, 0.06-0.08 -->
    <body name="shelf" pos="-1.8 2.32 0" euler="0 0 0">
      <geom name="shelf_side_left" type="box" pos="-0.391 0 0.49" size="0.009 0.16 0.49" material="kitchen_insitu_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_side_right" type="box" pos="0.391 0 0.49" size="0.009 0.16 0.49" material="kitchen_insitu_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_back" type="box" pos="0 0.156 0.49" size="0.382 0.004 0.49" material="kitchen_insitu_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_top" type="box" pos="0 0 0.99" size="0.4 0.16 0.01" material="kitchen_insitu_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_middle" type="box" pos="0 -0.004 0.68" size="0.382 0.156 0.01" material="kitchen_insitu_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_lower" type="box" pos="0 -0.004 0.37" size="0.382 0.156 0.01" material="kitchen_insitu_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_bottom" type="box" pos="0 -0.004 0.07" size="0.382 0.156 0.01" material="kitchen_insitu_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_plinth" type="box" pos="0 -0.131 0.03" size="0.382 0.009 0.03" material="kitchen_insitu_darkwood" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_shelf_top" type="box" group="5" rgba="0 0 0 0" pos="-1.8 2.32 1" euler="0 0 0" size="0.4 0.16 0.001"/>
    <site name="surface_shelf_middle" type="box" group="5" rgba="0 0 0 0" pos="-1.8 2.316 0.69" euler="0 0 0" size="0.382 0.156 0.001"/>

  </worldbody>
</mujoco>
