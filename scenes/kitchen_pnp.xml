<mujoco model="kitchen_pnp">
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
       * Furniture: static boxes in joint-less bodies (group 0). Sites (in the worldbody)
         and tag geoms (in the body tag_markers, at the origin) are in WORLD coordinates: move
         them together with their furniture. -->
  <include file="../models/robot.xml"/>

  <asset>
    <material name="kitchen_pnp_wood" rgba="0.62 0.44 0.26 1" specular="0.2" shininess="0.3"/>
    <material name="kitchen_pnp_darkwood" rgba="0.42 0.28 0.17 1" specular="0.2" shininess="0.3"/>
    <material name="kitchen_pnp_laminate" rgba="0.92 0.92 0.89 1" specular="0.3" shininess="0.4"/>
    <material name="kitchen_pnp_metal" rgba="0.32 0.33 0.36 1" specular="0.5" shininess="0.6"/>
    <material name="kitchen_pnp_granite" rgba="0.30 0.30 0.32 1" specular="0.4" shininess="0.5"/>
    <material name="kitchen_pnp_wall" rgba="0.88 0.86 0.80 1" specular="0.1" shininess="0.1"/>
    <material name="kitchen_pnp_tape" rgba="0.96 0.96 0.92 1" specular="0.1" shininess="0.1"/>
    <material name="kitchen_pnp_tag1" rgba="0.9 0.1 0.1 1" specular="0.1" shininess="0.1"/>
    <material name="kitchen_pnp_tag2" rgba="0.1 0.75 0.2 1" specular="0.1" shininess="0.1"/>
    <material name="kitchen_pnp_tag3" rgba="0.1 0.3 0.95 1" specular="0.1" shininess="0.1"/>
    <material name="kitchen_pnp_tag4" rgba="0.95 0.8 0.05 1" specular="0.1" shininess="0.1"/>
  </asset>

  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" rgba=".55 .55 .5 1" friction="0.8 0.005 0.0001"/>
    <light name="kitchen_pnp_sun" directional="true" pos="1 -1 4" dir="-0.25 0.3 -1" diffuse="0.6 0.6 0.6" specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="kitchen_pnp_fill" directional="true" pos="-1 1 4" dir="0.3 -0.2 -1" diffuse="0.35 0.35 0.35" specular="0 0 0" castshadow="false"/>

    <!-- room: floor inside x in [-3, 3], y in [-2.5, 2.5]; low walls (1.2 m) on all four sides -->
    <body name="room">
      <geom name="room_wall_north" type="box" pos="0 2.55 0.6" size="3.1 0.05 0.6" material="kitchen_pnp_wall" friction="0.6 0.005 0.0001"/>
      <geom name="room_wall_south" type="box" pos="0 -2.55 0.6" size="3.1 0.05 0.6" material="kitchen_pnp_wall" friction="0.6 0.005 0.0001"/>
      <geom name="room_wall_east" type="box" pos="3.05 0 0.6" size="0.05 2.5 0.6" material="kitchen_pnp_wall" friction="0.6 0.005 0.0001"/>
      <geom name="room_wall_west" type="box" pos="-3.05 0 0.6" size="0.05 2.5 0.6" material="kitchen_pnp_wall" friction="0.6 0.005 0.0001"/>
    </body>

    <!-- Start Point 1 (8.2): open floor, >= 1.5 m from every piece of furniture, facing +y -->
    <site name="start_point_1" type="cylinder" group="5" rgba="0.2 0.8 0.2 0.5" pos="0.2 -0.3 0" euler="0 0 0" size="0.05 0.001"/>

    <!-- Start Point 2 (8.3): open floor, >= 1.5 m from every piece of furniture, facing -x -->
    <site name="start_point_2" type="cylinder" group="5" rgba="0.2 0.8 0.2 0.5" pos="-0.2 0.95 0" euler="0 0 90" size="0.05 0.001"/>

    <!-- 73 cm table near the west wall, front (long side) facing +x: x in [-2.7, -2.1], y in [-0.95, -0.05] -->
    <body name="table73" pos="-2.4 -0.5 0" euler="0 0 90">
      <geom name="table73_top" type="box" pos="0 0 0.7175" size="0.45 0.3 0.0125" material="kitchen_pnp_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table73_leg_fl" type="box" pos="-0.3975 -0.2475 0.3525" size="0.0225 0.0225 0.3525" material="kitchen_pnp_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table73_leg_fr" type="box" pos="0.3975 -0.2475 0.3525" size="0.0225 0.0225 0.3525" material="kitchen_pnp_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table73_leg_bl" type="box" pos="-0.3975 0.2475 0.3525" size="0.0225 0.0225 0.3525" material="kitchen_pnp_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table73_leg_br" type="box" pos="0.3975 0.2475 0.3525" size="0.0225 0.0225 0.3525" material="kitchen_pnp_wood" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_table73" type="box" group="5" rgba="0 0 0 0" pos="-2.4 -0.5 0.73" euler="0 0 90" size="0.45 0.3 0.001"/>
    <site name="tag_table73_1" type="box" group="3" rgba="0.9 0.1 0.1 1" pos="-2.14 -0.605 0.7305" euler="0 0 90" size="0.02 0.02 0.0005"/>
    <site name="tag_table73_2" type="box" group="3" rgba="0.1 0.75 0.2 1" pos="-2.14 -0.535 0.7305" euler="0 0 90" size="0.02 0.02 0.0005"/>
    <site name="tag_table73_3" type="box" group="3" rgba="0.1 0.3 0.95 1" pos="-2.14 -0.465 0.7305" euler="0 0 90" size="0.02 0.02 0.0005"/>
    <site name="tag_table73_4" type="box" group="3" rgba="0.95 0.8 0.05 1" pos="-2.14 -0.395 0.7305" euler="0 0 90" size="0.02 0.02 0.0005"/>

    <!-- 31 cm coffee table near the east wall, front (long side) facing -x: x in [2.2, 2.7], y in [-0.9, -0.1] -->
    <body name="table31" pos="2.45 -0.5 0" euler="0 0 -90">
      <geom name="table31_top" type="box" pos="0 0 0.2975" size="0.4 0.25 0.0125" material="kitchen_pnp_laminate" friction="0.6 0.005 0.0001"/>
      <geom name="table31_leg_fl" type="box" pos="-0.345 -0.195 0.1425" size="0.025 0.025 0.1425" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="table31_leg_fr" type="box" pos="0.345 -0.195 0.1425" size="0.025 0.025 0.1425" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="table31_leg_bl" type="box" pos="-0.345 0.195 0.1425" size="0.025 0.025 0.1425" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="table31_leg_br" type="box" pos="0.345 0.195 0.1425" size="0.025 0.025 0.1425" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_table31" type="box" group="5" rgba="0 0 0 0" pos="2.45 -0.5 0.31" euler="0 0 -90" size="0.4 0.25 0.001"/>
    <site name="tag_table31_1" type="box" group="3" rgba="0.9 0.1 0.1 1" pos="2.24 -0.395 0.3105" euler="0 0 -90" size="0.02 0.02 0.0005"/>
    <site name="tag_table31_2" type="box" group="3" rgba="0.1 0.75 0.2 1" pos="2.24 -0.465 0.3105" euler="0 0 -90" size="0.02 0.02 0.0005"/>
    <site name="tag_table31_3" type="box" group="3" rgba="0.1 0.3 0.95 1" pos="2.24 -0.535 0.3105" euler="0 0 -90" size="0.02 0.02 0.0005"/>
    <site name="tag_table31_4" type="box" group="3" rgba="0.95 0.8 0.05 1" pos="2.24 -0.605 0.3105" euler="0 0 -90" size="0.02 0.02 0.0005"/>

    <!-- bookshelf 0.80 x 0.32 x 1.00 against the north wall, open front facing -y; top board 0.98-1.00, middle board 0.67-0.69 (clear height 0.29), lower boards 0.36-0.38, 0.06-0.08 -->
    <body name="shelf" pos="-1.8 2.32 0" euler="0 0 0">
      <geom name="shelf_side_left" type="box" pos="-0.391 0 0.49" size="0.009 0.16 0.49" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_side_right" type="box" pos="0.391 0 0.49" size="0.009 0.16 0.49" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_back" type="box" pos="0 0.156 0.49" size="0.382 0.004 0.49" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_top" type="box" pos="0 0 0.99" size="0.4 0.16 0.01" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_middle" type="box" pos="0 -0.004 0.68" size="0.382 0.156 0.01" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_lower" type="box" pos="0 -0.004 0.37" size="0.382 0.156 0.01" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_bottom" type="box" pos="0 -0.004 0.07" size="0.382 0.156 0.01" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="shelf_plinth" type="box" pos="0 -0.131 0.03" size="0.382 0.009 0.03" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_shelf_top" type="box" group="5" rgba="0 0 0 0" pos="-1.8 2.32 1" euler="0 0 0" size="0.4 0.16 0.001"/>
    <site name="tag_shelf_top_1" type="box" group="3" rgba="0.9 0.1 0.1 1" pos="-1.905 2.2 1.0005" euler="0 0 0" size="0.02 0.02 0.0005"/>
    <site name="tag_shelf_top_2" type="box" group="3" rgba="0.1 0.75 0.2 1" pos="-1.835 2.2 1.0005" euler="0 0 0" size="0.02 0.02 0.0005"/>
    <site name="tag_shelf_top_3" type="box" group="3" rgba="0.1 0.3 0.95 1" pos="-1.765 2.2 1.0005" euler="0 0 0" size="0.02 0.02 0.0005"/>
    <site name="tag_shelf_top_4" type="box" group="3" rgba="0.95 0.8 0.05 1" pos="-1.695 2.2 1.0005" euler="0 0 0" size="0.02 0.02 0.0005"/>
    <site name="surface_shelf_middle" type="box" group="5" rgba="0 0 0 0" pos="-1.8 2.316 0.69" euler="0 0 0" size="0.382 0.156 0.001"/>
    <site name="tag_shelf_middle_1" type="box" group="3" rgba="0.9 0.1 0.1 1" pos="-1.905 2.2 0.6905" euler="0 0 0" size="0.02 0.02 0.0005"/>
    <site name="tag_shelf_middle_2" type="box" group="3" rgba="0.1 0.75 0.2 1" pos="-1.835 2.2 0.6905" euler="0 0 0" size="0.02 0.02 0.0005"/>
    <site name="tag_shelf_middle_3" type="box" group="3" rgba="0.1 0.3 0.95 1" pos="-1.765 2.2 0.6905" euler="0 0 0" size="0.02 0.02 0.0005"/>
    <site name="tag_shelf_middle_4" type="box" group="3" rgba="0.95 0.8 0.05 1" pos="-1.695 2.2 0.6905" euler="0 0 0" size="0.02 0.02 0.0005"/>

    <!-- 108 cm high (bar) table near the south wall, front facing +y: x in [0.5, 1.3], y in [-2.45, -1.85] -->
    <body name="table108" pos="0.9 -2.15 0" euler="0 0 180">
      <geom name="table108_top" type="box" pos="0 0 1.0675" size="0.4 0.3 0.0125" material="kitchen_pnp_wood" friction="0.6 0.005 0.0001"/>
      <geom name="table108_leg_fl" type="box" pos="-0.345 -0.245 0.5275" size="0.025 0.025 0.5275" material="kitchen_pnp_metal" friction="0.6 0.005 0.0001"/>
      <geom name="table108_leg_fr" type="box" pos="0.345 -0.245 0.5275" size="0.025 0.025 0.5275" material="kitchen_pnp_metal" friction="0.6 0.005 0.0001"/>
      <geom name="table108_leg_bl" type="box" pos="-0.345 0.245 0.5275" size="0.025 0.025 0.5275" material="kitchen_pnp_metal" friction="0.6 0.005 0.0001"/>
      <geom name="table108_leg_br" type="box" pos="0.345 0.245 0.5275" size="0.025 0.025 0.5275" material="kitchen_pnp_metal" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_table108" type="box" group="5" rgba="0 0 0 0" pos="0.9 -2.15 1.08" euler="0 0 180" size="0.4 0.3 0.001"/>
    <site name="tag_table108_1" type="box" group="3" rgba="0.9 0.1 0.1 1" pos="1.005 -1.89 1.0805" euler="0 0 180" size="0.02 0.02 0.0005"/>
    <site name="tag_table108_2" type="box" group="3" rgba="0.1 0.75 0.2 1" pos="0.935 -1.89 1.0805" euler="0 0 180" size="0.02 0.02 0.0005"/>
    <site name="tag_table108_3" type="box" group="3" rgba="0.1 0.3 0.95 1" pos="0.865 -1.89 1.0805" euler="0 0 180" size="0.02 0.02 0.0005"/>
    <site name="tag_table108_4" type="box" group="3" rgba="0.95 0.8 0.05 1" pos="0.795 -1.89 1.0805" euler="0 0 180" size="0.02 0.02 0.0005"/>

    <!-- 87 cm kitchen counter 1.2 x 0.6 against the north wall, front facing -y: x in [1.1, 2.3], y in [1.9, 2.5] -->
    <body name="counter87" pos="1.7 2.2 0" euler="0 0 0">
      <geom name="counter87_top" type="box" pos="0 0 0.855" size="0.6 0.3 0.015" material="kitchen_pnp_granite" friction="0.6 0.005 0.0001"/>
      <geom name="counter87_carcass" type="box" pos="0 0.019 0.47" size="0.6 0.281 0.37" material="kitchen_pnp_laminate" friction="0.6 0.005 0.0001"/>
      <geom name="counter87_plinth" type="box" pos="0 0.035 0.05" size="0.59 0.265 0.05" material="kitchen_pnp_darkwood" friction="0.6 0.005 0.0001"/>
      <geom name="counter87_door_left" type="box" pos="-0.3015 -0.271 0.47" size="0.2985 0.009 0.365" material="kitchen_pnp_laminate" friction="0.6 0.005 0.0001"/>
      <geom name="counter87_door_right" type="box" pos="0.3015 -0.271 0.47" size="0.2985 0.009 0.365" material="kitchen_pnp_laminate" friction="0.6 0.005 0.0001"/>
      <geom name="counter87_handle_left" type="box" pos="-0.05 -0.2885 0.72" size="0.006 0.0085 0.075" material="kitchen_pnp_metal" friction="0.6 0.005 0.0001"/>
      <geom name="counter87_handle_right" type="box" pos="0.05 -0.2885 0.72" size="0.006 0.0085 0.075" material="kitchen_pnp_metal" friction="0.6 0.005 0.0001"/>
    </body>
    <site name="surface_counter87" type="box" group="5" rgba="0 0 0 0" pos="1.7 2.2 0.87" euler="0 0 0" size="0.6 0.3 0.001"/>
    <site name="tag_counter87_1" type="box" group="3" rgba="0.9 0.1 0.1 1" pos="1.595 1.94 0.8705" euler="0 0 0" size="0.02 0.02 0.0005"/>
    <site name="tag_counter87_2" type="box" group="3" rgba="0.1 0.75 0.2 1" pos="1.665 1.94 0.8705" euler="0 0 0" size="0.02 0.02 0.0005"/>
    <site name="tag_counter87_3" type="box" group="3" rgba="0.1 0.3 0.95 1" pos="1.735 1.94 0.8705" euler="0 0 0" size="0.02 0.02 0.0005"/>
    <site name="tag_counter87_4" type="box" group="3" rgba="0.95 0.8 0.05 1" pos="1.805 1.94 0.8705" euler="0 0 0" size="0.02 0.02 0.0005"/>

    <!-- ground area: 0.8 x 0.5 m of floor near the south wall, outlined by 3 cm tape (visual only) outside the usable area, front facing +y: x in [-1.4, -0.6], y in [-2.3, -1.8] -->
    <body name="ground" pos="-1 -2.05 0" euler="0 0 180">
      <geom name="ground_tape_front" type="box" pos="0 -0.265 0.0005" size="0.43 0.015 0.0005" material="kitchen_pnp_tape" contype="0" conaffinity="0" group="1"/>
      <geom name="ground_tape_back" type="box" pos="0 0.265 0.0005" size="0.43 0.015 0.0005" material="kitchen_pnp_tape" contype="0" conaffinity="0" group="1"/>
      <geom name="ground_tape_left" type="box" pos="-0.415 0 0.0005" size="0.015 0.25 0.0005" material="kitchen_pnp_tape" contype="0" conaffinity="0" group="1"/>
      <geom name="ground_tape_right" type="box" pos="0.415 0 0.0005" size="0.015 0.25 0.0005" material="kitchen_pnp_tape" contype="0" conaffinity="0" group="1"/>
    </body>
    <site name="surface_ground" type="box" group="5" rgba="0 0 0 0" pos="-1 -2.05 0" euler="0 0 180" size="0.4 0.25 0.001"/>
    <site name="tag_ground_1" type="box" group="3" rgba="0.9 0.1 0.1 1" pos="-0.895 -1.84 0.0005" euler="0 0 180" size="0.02 0.02 0.0005"/>
    <site name="tag_ground_2" type="box" group="3" rgba="0.1 0.75 0.2 1" pos="-0.965 -1.84 0.0005" euler="0 0 180" size="0.02 0.02 0.0005"/>
    <site name="tag_ground_3" type="box" group="3" rgba="0.1 0.3 0.95 1" pos="-1.035 -1.84 0.0005" euler="0 0 180" size="0.02 0.02 0.0005"/>
    <site name="tag_ground_4" type="box" group="3" rgba="0.95 0.8 0.05 1" pos="-1.105 -1.84 0.0005" euler="0 0 180" size="0.02 0.02 0.0005"/>

    <!-- The tags' visual geoms, in WORLD coordinates (this body sits at the origin). Not in the
         worldbody itself: MuJoCo 2.2 pairs every worldbody geom with every geom of every body
         (28 tags x 250 geoms = 7,000 filter calls a step); a body whose geoms cannot collide
         leaves the broadphase. -->
    <body name="tag_markers">
      <geom name="tag_table73_1_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag1" pos="-2.14 -0.605 0.7305" euler="0 0 90" size="0.02 0.02 0.0005"/>
      <geom name="tag_table73_2_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag2" pos="-2.14 -0.535 0.7305" euler="0 0 90" size="0.02 0.02 0.0005"/>
      <geom name="tag_table73_3_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag3" pos="-2.14 -0.465 0.7305" euler="0 0 90" size="0.02 0.02 0.0005"/>
      <geom name="tag_table73_4_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag4" pos="-2.14 -0.395 0.7305" euler="0 0 90" size="0.02 0.02 0.0005"/>
      <geom name="tag_table31_1_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag1" pos="2.24 -0.395 0.3105" euler="0 0 -90" size="0.02 0.02 0.0005"/>
      <geom name="tag_table31_2_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag2" pos="2.24 -0.465 0.3105" euler="0 0 -90" size="0.02 0.02 0.0005"/>
      <geom name="tag_table31_3_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag3" pos="2.24 -0.535 0.3105" euler="0 0 -90" size="0.02 0.02 0.0005"/>
      <geom name="tag_table31_4_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag4" pos="2.24 -0.605 0.3105" euler="0 0 -90" size="0.02 0.02 0.0005"/>
      <geom name="tag_shelf_top_1_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag1" pos="-1.905 2.2 1.0005" euler="0 0 0" size="0.02 0.02 0.0005"/>
      <geom name="tag_shelf_top_2_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag2" pos="-1.835 2.2 1.0005" euler="0 0 0" size="0.02 0.02 0.0005"/>
      <geom name="tag_shelf_top_3_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag3" pos="-1.765 2.2 1.0005" euler="0 0 0" size="0.02 0.02 0.0005"/>
      <geom name="tag_shelf_top_4_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag4" pos="-1.695 2.2 1.0005" euler="0 0 0" size="0.02 0.02 0.0005"/>
      <geom name="tag_shelf_middle_1_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag1" pos="-1.905 2.2 0.6905" euler="0 0 0" size="0.02 0.02 0.0005"/>
      <geom name="tag_shelf_middle_2_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag2" pos="-1.835 2.2 0.6905" euler="0 0 0" size="0.02 0.02 0.0005"/>
      <geom name="tag_shelf_middle_3_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag3" pos="-1.765 2.2 0.6905" euler="0 0 0" size="0.02 0.02 0.0005"/>
      <geom name="tag_shelf_middle_4_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag4" pos="-1.695 2.2 0.6905" euler="0 0 0" size="0.02 0.02 0.0005"/>
      <geom name="tag_table108_1_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag1" pos="1.005 -1.89 1.0805" euler="0 0 180" size="0.02 0.02 0.0005"/>
      <geom name="tag_table108_2_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag2" pos="0.935 -1.89 1.0805" euler="0 0 180" size="0.02 0.02 0.0005"/>
      <geom name="tag_table108_3_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag3" pos="0.865 -1.89 1.0805" euler="0 0 180" size="0.02 0.02 0.0005"/>
      <geom name="tag_table108_4_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag4" pos="0.795 -1.89 1.0805" euler="0 0 180" size="0.02 0.02 0.0005"/>
      <geom name="tag_counter87_1_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag1" pos="1.595 1.94 0.8705" euler="0 0 0" size="0.02 0.02 0.0005"/>
      <geom name="tag_counter87_2_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag2" pos="1.665 1.94 0.8705" euler="0 0 0" size="0.02 0.02 0.0005"/>
      <geom name="tag_counter87_3_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag3" pos="1.735 1.94 0.8705" euler="0 0 0" size="0.02 0.02 0.0005"/>
      <geom name="tag_counter87_4_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag4" pos="1.805 1.94 0.8705" euler="0 0 0" size="0.02 0.02 0.0005"/>
      <geom name="tag_ground_1_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag1" pos="-0.895 -1.84 0.0005" euler="0 0 180" size="0.02 0.02 0.0005"/>
      <geom name="tag_ground_2_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag2" pos="-0.965 -1.84 0.0005" euler="0 0 180" size="0.02 0.02 0.0005"/>
      <geom name="tag_ground_3_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag3" pos="-1.035 -1.84 0.0005" euler="0 0 180" size="0.02 0.02 0.0005"/>
      <geom name="tag_ground_4_geom" type="box" contype="0" conaffinity="0" group="1" material="kitchen_pnp_tag4" pos="-1.105 -1.84 0.0005" euler="0 0 180" size="0.02 0.02 0.0005"/>
    </body>
  </worldbody>
</mujoco>
