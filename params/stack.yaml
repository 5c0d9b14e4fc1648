# The robot software's parameters (DESIGN.md §3), with the paper's values. Every key is optional:
# a key left out keeps the default shown here; an unknown key is an error.
perception:
  fusion:
    voxel_leaf_m: 0.0          # 0 = keep every point (see perception/cloud_fusion.hpp)
    stride_px: 1
  laser:
    blur_sigma_px: 1.0
    background_sigma_px: 8.0
    min_contrast: 40           # grey levels above the local background, at least, and
    min_contrast_fraction: 0.6 #   this fraction of the headroom to saturation
    min_headroom: 80           # a background within this of saturation is washed out:
    washed_out_min_area_px: 15 #   a spot there must be this large (saturated dots merge)
    min_peak: 250              # the spot saturates the IR camera
    min_area_px: 6
    max_area_px: 200
    depth_window_px: 3
    agree_m: 0.02              # positions that agree across sensors
    min_sensors: 2
    accept_single_if_unique: true
    pair_min_m: 0.01           # the two beams' spots
    pair_max_m: 0.10
    robot_padding_m: 0.03      # a bright area this close to the robot itself is the robot
  segment:                     # paper §5.3
    plane_distance_m: 0.015
    plane_max_angle_deg: 5
    plane_min_inliers: 13000
    max_removed_fraction: 0.7  # no new plane once 70% is removed
    max_planes: 5              # per pass (the whole cloud, then the crop below the laser point)
    ransac_sample_points: 20000
    ransac_iterations: 300
    cluster_tolerance_m: 0.005
    min_cluster_points: 500
    ball_radius_m: 0.1
    crop_half_extent_m: 0.3
    surface_sigmas: 3          # a plane's surface: its points within 3 noise sigmas (measured)
    regrow_in_band: true       # the target grows back down into the band above that surface
    max_band_spread: 0.75      # a plane's inliers spread under 3/4 of an even band's (walls' slices fill it)
    refit_planes: true         # RANSAC's plane refitted to the surface among its inliers
grasping:                    # GPD-style detection for the Robotiq 2F-85 (grasping/grasp_detector.hpp)
  hand:
    max_opening_m: 0.085
    finger_width_m: 0.012
    finger_height_m: 0.022
    hand_depth_m: 0.038
    palm_depth_m: 0.10
    palm_width_m: 0.088
    palm_height_m: 0.068
    pad_center_m: 0.018
  seeds: 120
  seed: 0
  max_object_points: 4000
  normal_radius_m: 0.01        # GPD: 1 cm
  orientations: 8              # over [-90, 90) deg about the curvature axis
  lateral_steps: 10
  min_closing_points: 10
  width_margin_m: 0.004
  collision_voxel_m: 0.003
  occlusion_check: true        # fingers stay in space a sensor saw free (needs calibration)
  occlusion_margin_m: 0.006
  unseen_estimate: true        # ... or unseen space the estimate of what it holds leaves empty
  approach_sweep_m: 0.06
  friction: 0.5
  hidden_contact: 0.15         # a jaw's contact counts as unseen (not bad) above this hidden share
  unseen_max_tilt_deg: 45      # ... when the closing direction is within this of the support plane
  support_clearance_m: 0.005  # the hand this far above the surface the object stands on (the
                               #   URDF's fingers reach 3.5 mm past hand.pad_center_m's tips)
  # From the grasp evaluator with min_score 0 (results/grasp_eval/min_score_0/grasp_eval.md, its
  # last lines): min_score the lowest score whose fitted success is at least 50%; the score's
  # calibration ([score, chance of holding] steps), the selection's Cg.
  min_score: 0.011
  score_calibration: [[0.000, 0.327], [0.011, 0.500], [0.050, 0.667], [0.099, 0.917], [0.250, 0.970], [0.388, 0.986], [0.480, 1.000]]
  dedupe_distance_m: 0.01
  dedupe_angle_deg: 20
  max_grasps: 100
  normals: toward_viewpoint    # or outward_from_centroid (a complete object scan)
motion:                      # arm motion (motion/*.hpp): collision world, grasp selection, planner
  collision:
    voxel_m: 0.01              # octree resolution of the fused cloud
    self_filter_padding_m: 0.03  # cloud points this close to the robot are the robot
    target_padding_m: 0.015    # ... this close to the target's box are the target's: obstacles but between the fingers
    target_voxel_m: 0.003      # their own octree's resolution (the detector's collision voxel)
    held_padding_m: 0.0        # the held object's box, larger at its sides and top (<= target_padding_m - voxel_m)
    held_max_tilt_deg: 50      # held for a drive and a place: carried no more tilted than this
    min_height_m: 0.02
  selection:                   # DESIGN §3: C = Cw Cj Ca Cs Cp
    width_window_m: 0.015      # Wd
    min_width_m: 0.0           # Wmin (2F-85 closed)
    max_width_m: 0.085         # Wmax (2F-85 open)
    joint_range_rad: 6.283185307179586  # Jm
    side_axis_z: 0.8
    gripper_length_m: 0.1425   # l: flange to pad centre
    laser_threshold_m: 0.05    # th
    laser_gain: 10
    pregrasp_distance_m: 0.10
    pregrasp_margin_m: 0.013   # the fingers come in open to the grasp's width + this each side
    max_branch_jump_rad: 1.0
    cluster_distance_m: 0.02   # manual selection, complete linkage
  planner:
    max_velocity_radps: 1.0
    max_acceleration_radps2: 2.0
    sample_period_s: 0.05
    check_displacement_m: 0.01 # no robot point moves farther between collision checks
    cartesian_step_m: 0.005
    max_joint_step_rad: 0.2
    check_budget: 50000        # collision checks per OMPL query (never wall time)
    range_rad: 0.6
    max_grasps: 10
    lift_m: 0.20               # straight up after closing, as far as the space above allows,
    min_lift_m: 0.04           #   halved down to this (under a shelf's board)
    basket_rim_V: [0.0, 0.52, 0.88]
    drop_clearance_m: 0.06
    release_width_m: 0.085
    release_dwell_s: 0.5       # still after the release, before the arm moves
    grasp_force_n: 100
workflow:                      # the paper's workflow (Fig. 3) around the modules
  aim_looks: 3                 # looks for the aiming spot before the user confirms
  empty_hand_width_m: 0.004    # holding: pads closer than this hold nothing
  place_clearance_m: 0.003     # placing: let go this far above the surface (its fit's noise)
  support_gap_m: 0.04          # the plane an object stood on: at most this far below its segment
  # home: [-2.10, 0.30, 1.80, -3.6708, -1.5708, 0.0]   # the arm's rest pose (rad; the default)
