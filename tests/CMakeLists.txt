find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# One test binary per module. Labels: `quick` (no rendering, no long physics), `render` (needs
# OSMesa), `physics` (seconds of simulated time). `ctest -L quick` runs the fast subset.
function(scooter_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${SCOOTER_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

scooter_test(wire_test SOURCES wire/camera_model_test.cpp LIBS wire LABELS quick)
scooter_test(projector_test SOURCES interface/projector_test.cpp LIBS interface twin LABELS quick)
scooter_test(monitor_test SOURCES interface/monitor_test.cpp LIBS interface LABELS quick)
scooter_test(video_test SOURCES interface/video_test.cpp LIBS interface opencv_core opencv_videoio LABELS quick)
scooter_test(motion_test SOURCES motion/kinematics_test.cpp motion/collision_world_test.cpp
  motion/selection_test.cpp motion/planner_test.cpp LIBS motion LABELS quick)
scooter_test(grasping_test SOURCES grasping/grasp_test.cpp grasping/grasp_detector_test.cpp
             LIBS grasping LABELS quick)
scooter_test(catalogue_test SOURCES twin/object_catalogue_test.cpp LIBS twin LABELS quick)
scooter_test(scene_test SOURCES twin/scene_model_test.cpp LIBS twin LABELS quick)
scooter_test(kinematics_twin_test SOURCES twin/kinematics_cross_test.cpp
             LIBS twin motion mujoco::mujoco LABELS quick)
scooter_test(depth_noise_test SOURCES twin/depth_noise_test.cpp LIBS twin LABELS quick)
scooter_test(ir_model_test SOURCES twin/ir_model_test.cpp LIBS twin perception LABELS quick)
scooter_test(sensor_test SOURCES twin/sensor_rig_test.cpp LIBS twin perception mujoco::mujoco
             LABELS render)
scooter_test(physics_test SOURCES twin/physics_test.cpp LIBS twin motion LABELS physics)
scooter_test(driver_test SOURCES twin/driver_test.cpp LIBS twin LABELS physics)
scooter_test(midphase_test SOURCES twin/midphase_test.cpp LIBS twin mujoco::mujoco LABELS physics)
scooter_test(perception_test
             SOURCES perception/cloud_fusion_test.cpp perception/laser_detector_test.cpp
                     perception/segmenter_test.cpp
             LIBS perception scooter_pcl LABELS quick)
scooter_test(perception_eval_test SOURCES experiment/perception_eval_test.cpp LIBS experiment
             LABELS render)
scooter_test(grasp_eval_test SOURCES experiment/grasp_eval_test.cpp LIBS experiment LABELS render)
scooter_test(grasp_physics_test SOURCES experiment/grasp_physics_test.cpp LIBS experiment motion mujoco::mujoco
             LABELS physics)
scooter_test(task_plan_test SOURCES experiment/task_plan_test.cpp LIBS experiment motion LABELS physics)
scooter_test(workflow_test SOURCES experiment/workflow_test.cpp LIBS experiment workflow LABELS physics)
scooter_test(lit_scene_test SOURCES experiment/lit_scene_test.cpp LIBS experiment LABELS render)
scooter_test(place_test SOURCES experiment/place_test.cpp LIBS experiment workflow LABELS physics)
scooter_test(failure_types_test SOURCES experiment/failure_types_test.cpp LIBS experiment workflow mujoco::mujoco
  LABELS physics)
scooter_test(report_test SOURCES experiment/report_test.cpp LIBS experiment LABELS quick)
scooter_test(protocol_test SOURCES experiment/protocol_test.cpp LIBS experiment nlohmann_json::nlohmann_json LABELS physics)
scooter_test(cli_test SOURCES app/cli_test.cpp LIBS wire LABELS render)
target_compile_definitions(cli_test PRIVATE SCOOTER_TWIN_BIN="$<TARGET_FILE:scooter-twin>")
add_dependencies(cli_test scooter-twin)

add_executable(scooter_bench bench/twin_bench.cpp)
target_link_libraries(scooter_bench PRIVATE twin perception grasping motion mujoco::mujoco benchmark::benchmark)
