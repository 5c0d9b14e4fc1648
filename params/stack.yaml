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
    min_peak: 250              # the spot saturates the IR camera
    min_area_px: 6
    max_area_px: 200
    depth_window_px: 3
    agree_m: 0.02              # positions that agree across sensors
    min_sensors: 2
    accept_single_if_unique: true
    pair_min_m: 0.01           # the two beams' spots
    pair_max_m: 0.10
  segment:                     # paper §5.3
    plane_distance_m: 0.015
    plane_max_angle_deg: 5
    plane_min_inliers: 13000
    max_removed_fraction: 0.7  # no new plane once 70% is removed
    max_planes: 5
    ransac_sample_points: 20000
    ransac_iterations: 300
    cluster_tolerance_m: 0.005
    min_cluster_points: 500
    ball_radius_m: 0.1
    crop_half_extent_m: 0.3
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
  push_step_m: 0.005
  min_closing_points: 10
  width_margin_m: 0.004
  collision_voxel_m: 0.003
  occlusion_check: true        # fingers stay in space a sensor saw free (needs calibration)
  occlusion_margin_m: 0.006
  approach_sweep_m: 0.06
  friction: 0.5
  hidden_contact: 0.15         # a jaw's contact counts as unseen (not bad) above this hidden share
  min_score: 0.3
  dedupe_distance_m: 0.01
  dedupe_angle_deg: 20
  max_grasps: 100
  normals: toward_viewpoint    # or outward_from_centroid (a complete object scan)
