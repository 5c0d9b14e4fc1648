<mujoco model="l_block">
  <!-- A wooden L-shaped toy block (four 30 mm cubes: three in a row, one on an end), standing
       as an L. Mass from beech at about 0.72 g/cm3 (the Wood Handbook, USDA FPL-GTR-190,
       gives American beech a specific gravity of 0.64 at 12% moisture) and its 135 cm3: 97 g.
       Friction 0.4: wood on wood is 0.25-0.5 dry (Engineering ToolBox). -->
  <worldbody>
    <body name="l_block">
      <freejoint name="l_block_free"/>
      <geom type="box" size="0.045 0.015 0.015" pos="0 0 -0.03" mass="0.058" friction="0.4 0.005 0.0001" condim="4" rgba="0.85 0.2 0.2 1"/>
      <geom type="box" size="0.015 0.015 0.03" pos="-0.03 0 0.015" mass="0.039" friction="0.4 0.005 0.0001" condim="4" rgba="0.85 0.2 0.2 1"/>
    </body>
  </worldbody>
</mujoco>
