<mujoco model="honey_jar">
  <!-- A full glass jar of honey, 76 mm across and 127 mm high with its lid. Mass: 427 cm3 of
       honey at 1.42 g/cm3 (honey is 1.38-1.45 g/cm3 at 17-18% water) 607 g, a soda-lime glass
       jar of that size about 230 g (typical of 340 g honey jars; not weighed here), the lid
       15 g: 852 g. Friction 0.4: glass on wood (assumed, as the catalogue's jars). -->
  <worldbody>
    <body name="honey_jar">
      <freejoint name="honey_jar_free"/>
      <geom type="cylinder" size="0.038 0.0575" pos="0 0 -0.006" mass="0.837" friction="0.4 0.005 0.0001" condim="4" rgba="0.85 0.6 0.1 1"/>
      <geom type="cylinder" size="0.036 0.006" pos="0 0 0.0575" mass="0.015" friction="0.4 0.005 0.0001" condim="4" rgba="0.9 0.9 0.85 1"/>
    </body>
  </worldbody>
</mujoco>
