<mujoco model="sugar_bag">
  <!-- A 1 kg paper bag of granulated sugar standing upright, 70 x 105 x 160 mm: 1.18 l, the
       volume of 1 kg at granulated sugar's bulk density of about 0.85 g/cm3. Mass 1.0 kg (the
       bag's 10 g aside). Friction 0.5: paper on wood (assumed, not measured). -->
  <worldbody>
    <body name="sugar_bag">
      <freejoint name="sugar_bag_free"/>
      <geom type="box" size="0.035 0.0525 0.08" mass="1.0" friction="0.5 0.005 0.0001" condim="4" rgba="0.95 0.95 0.92 1"/>
    </body>
  </worldbody>
</mujoco>
