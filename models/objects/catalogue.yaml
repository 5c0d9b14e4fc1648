# Object catalogue: one entry per MJCF file in this folder. size_m is the axis-aligned bounding
# box (x, y, z) of the object in its own frame, upright; mass_kg the sum of its geoms' masses.
objects:
  - name: water_bottle
    file: water_bottle.xml
    size_m: [0.066, 0.066, 0.21]
    mass_kg: 0.55
    top_down_only: false
  - name: soda_can
    file: soda_can.xml
    size_m: [0.066, 0.066, 0.122]
    mass_kg: 0.385
    top_down_only: false
  - name: soup_can
    file: soup_can.xml
    size_m: [0.068, 0.068, 0.1]
    mass_kg: 0.35
    top_down_only: false
  - name: cereal_box
    file: cereal_box.xml
    size_m: [0.05, 0.13, 0.19]
    mass_kg: 0.3
    top_down_only: false
  - name: cracker_box
    file: cracker_box.xml
    size_m: [0.06, 0.16, 0.21]
    mass_kg: 0.41
    top_down_only: false
  - name: tea_box
    file: tea_box.xml
    size_m: [0.065, 0.075, 0.125]
    mass_kg: 0.1
    top_down_only: false
  - name: mustard_bottle
    file: mustard_bottle.xml
    size_m: [0.058, 0.095, 0.19]
    mass_kg: 0.6
    top_down_only: false
  - name: ketchup_bottle
    file: ketchup_bottle.xml
    size_m: [0.055, 0.08, 0.195]
    mass_kg: 0.44
    top_down_only: false
  - name: spray_bottle
    file: spray_bottle.xml
    size_m: [0.098, 0.045, 0.245]
    mass_kg: 0.59
    top_down_only: false
  - name: shampoo_bottle
    file: shampoo_bottle.xml
    size_m: [0.045, 0.085, 0.2]
    mass_kg: 0.45
    top_down_only: false
  - name: mug
    file: mug.xml
    size_m: [0.107, 0.08, 0.095]
    mass_kg: 0.34
    top_down_only: false
  - name: plastic_cup
    file: plastic_cup.xml
    size_m: [0.08, 0.08, 0.11]
    mass_kg: 0.02
    top_down_only: false
  - name: bowl
    file: bowl.xml
    size_m: [0.14, 0.14, 0.06]
    mass_kg: 0.3
    top_down_only: true
  - name: toothpaste_box
    file: toothpaste_box.xml
    size_m: [0.035, 0.045, 0.19]
    mass_kg: 0.13
    top_down_only: false
  - name: medicine_bottle
    file: medicine_bottle.xml
    size_m: [0.044, 0.044, 0.08]
    mass_kg: 0.06
    top_down_only: false
  - name: deodorant
    file: deodorant.xml
    size_m: [0.05, 0.035, 0.14]
    mass_kg: 0.1
    top_down_only: false
  - name: glasses_case
    file: glasses_case.xml
    size_m: [0.16, 0.06, 0.04]
    mass_kg: 0.08
    top_down_only: false
  - name: tv_remote
    file: tv_remote.xml
    size_m: [0.18, 0.05, 0.022]
    mass_kg: 0.15
    top_down_only: false
  - name: sponge
    file: sponge.xml
    size_m: [0.07, 0.045, 0.03]
    mass_kg: 0.016
    top_down_only: true
  - name: banana
    file: banana.xml
    size_m: [0.1922, 0.0469, 0.036]
    mass_kg: 0.12
    top_down_only: false
  - name: apple
    file: apple.xml
    size_m: [0.076, 0.076, 0.0763]
    mass_kg: 0.2
    top_down_only: false
  - name: orange
    file: orange.xml
    size_m: [0.072, 0.072, 0.0685]
    mass_kg: 0.15
    top_down_only: false
  - name: tennis_ball
    file: tennis_ball.xml
    size_m: [0.066, 0.066, 0.066]
    mass_kg: 0.058
    top_down_only: false
  - name: toy_block
    file: toy_block.xml
    size_m: [0.05, 0.05, 0.05]
    mass_kg: 0.075
    top_down_only: false
  - name: puzzle_cube
    file: puzzle_cube.xml
    size_m: [0.057, 0.057, 0.057]
    mass_kg: 0.0902
    top_down_only: false
  - name: tape_roll
    file: tape_roll.xml
    size_m: [0.11, 0.11, 0.05]
    mass_kg: 0.12
    top_down_only: true
  - name: marker
    file: marker.xml
    size_m: [0.018, 0.018, 0.14]
    mass_kg: 0.015
    top_down_only: false
  - name: peanut_butter_jar
    file: peanut_butter_jar.xml
    size_m: [0.082, 0.082, 0.11]
    mass_kg: 0.5
    top_down_only: false
  - name: salt_shaker
    file: salt_shaker.xml
    size_m: [0.05, 0.05, 0.09]
    mass_kg: 0.16
    top_down_only: false
  - name: juice_box
    file: juice_box.xml
    size_m: [0.04, 0.065, 0.105]
    mass_kg: 0.22
    top_down_only: false
