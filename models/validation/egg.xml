<mujoco model="egg">
  <!-- A large hen's egg lying on its side, 57 x 44 mm (a typical large egg's length and
       breadth). Mass: the USDA's "large" grade is at least 24 oz a dozen (56.7 g an egg;
       USDA AMS 56, Egg-Grading Manual); 60 g is a typical large egg. Friction 0.4: assumed, as
       the catalogue's smooth hard objects (not measured). -->
  <worldbody>
    <body name="egg">
      <freejoint name="egg_free"/>
      <geom type="ellipsoid" size="0.0285 0.022 0.022" mass="0.06" friction="0.4 0.005 0.0001" condim="4" rgba="0.93 0.86 0.74 1"/>
    </body>
  </worldbody>
</mujoco>
