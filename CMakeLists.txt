cmake_minimum_required(VERSION 3.22)
project(scooter_twin VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the twin and the stack are numerical code that runs far slower unoptimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SCOOTER_BUILD_TESTS "Build the tests and benchmarks" ON)
option(SCOOTER_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz)" OFF)

# ---- Dependencies (all from Debian 12) --------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(mujoco 2.2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(FCL REQUIRED IMPORTED_TARGET fcl octomap)
find_package(ompl REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters kdtree octree search sample_consensus segmentation features)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(Threads REQUIRED)
find_package(tinyxml2 REQUIRED)  # the twin edits MJCF in memory (SceneOptions::free_hand)

# The project root, so the executable and tests find models/ and scenes/ from any directory
# (overridable at run time with SCOOTER_ROOT).
add_compile_definitions(SCOOTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# gold links the ~30 test executables against PCL, OpenCV, VTK and MuJoCo in about half bfd's
# time (two cores: linking is a large share of a build from scratch).
include(CheckLinkerFlag)
check_linker_flag(CXX -fuse-ld=gold SCOOTER_HAVE_GOLD)
if(SCOOTER_HAVE_GOLD)
  add_link_options(-fuse-ld=gold)
endif()

# Unity builds: each target's sources compiled in batches of 8 (two cores: parsing the same
# Eigen, PCL and standard headers once per batch, not once per file, takes a build from scratch
# from ~430 s to ~250 s). Sources must not rely on what an earlier file in the batch included or
# declared; -DSCOOTER_UNITY_BUILD=OFF builds each file alone (faster for editing one file).
option(SCOOTER_UNITY_BUILD "Compile each target's sources in batches" ON)
if(SCOOTER_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

# Warnings on for our code only.
set(SCOOTER_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-deprecated-copy)

# One library per module; the link graph is the architecture (DESIGN §1), and the include path
# enforces it: a module's target sees its own headers and those of the modules it links, nothing
# else. include/scooter/<module> is staged as build/include/<module>/scooter/<module> (a symlink to
# the source folder, so editing a header needs no re-configure), and each target's include path
# holds only its own staging folder; its PUBLIC links bring theirs. Only `twin` links MuJoCo and
# OSMesa, and no stack module (wire, perception, grasping, motion, interface, workflow) links
# `twin`, so a stack source that includes a twin header does not compile (tests/wall/ checks it,
# and that no stack library references a MuJoCo or OSMesa symbol).
function(scooter_stage_headers module)
  set(dir ${CMAKE_BINARY_DIR}/include/${module})
  file(MAKE_DIRECTORY ${dir}/scooter)
  if(NOT EXISTS ${dir}/scooter/${module})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/scooter/${module} ${dir}/scooter/${module} SYMBOLIC)
  endif()
endfunction()

function(scooter_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  scooter_stage_headers(${name})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_BINARY_DIR}/include/${name})
  target_compile_options(${name} PRIVATE ${SCOOTER_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  set_target_properties(${name} PROPERTIES OUTPUT_NAME scooter_${name})
endfunction()

# Header-only helpers shared by modules that may not see each other (the twin and the stack): YAML
# loading with file:line errors, OMPL sampling from our own seed. Included only by .cpp files.
scooter_stage_headers(common)
add_library(common INTERFACE)
target_include_directories(common INTERFACE ${CMAKE_BINARY_DIR}/include/common)

# PCL's imported include dirs, without letting PCL's flags leak into other targets.
add_library(scooter_pcl INTERFACE)
target_include_directories(scooter_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(scooter_pcl INTERFACE ${PCL_LIBRARIES})
target_compile_definitions(scooter_pcl INTERFACE ${PCL_DEFINITIONS})

# ---- The wire: value types and the Robot interface ----------------------------------------------
scooter_library(wire
  SOURCES src/wire/camera_model.cpp
  PUBLIC Eigen3::Eigen)

# ---- The stack ----------------------------------------------------------------------------------
scooter_library(perception
  SOURCES
    src/perception/cloud_fusion.cpp
    src/perception/point_cloud_io.cpp
    src/perception/laser_detector.cpp
    src/perception/segmenter.cpp
    src/perception/perception.cpp
    src/perception/params.cpp
  PUBLIC wire
  PRIVATE common scooter_pcl opencv_core opencv_imgproc yaml-cpp)
scooter_library(grasping
  SOURCES src/grasping/grasp.cpp src/grasping/hand_geometry.cpp src/grasping/local_frame.cpp
    src/grasping/free_space.cpp src/grasping/unseen_estimate.cpp
    src/grasping/hand_search.cpp src/grasping/antipodal_scorer.cpp
    src/grasping/grasp_detector.cpp src/grasping/grasp_io.cpp src/grasping/external_detector.cpp
    src/grasping/params.cpp
  PUBLIC wire perception
  PRIVATE common scooter_pcl opencv_core opencv_imgproc nlohmann_json::nlohmann_json yaml-cpp)
scooter_library(motion
  SOURCES src/motion/kinematics.cpp src/motion/ur5_ik.cpp src/motion/collision_world.cpp src/motion/collision_world_cloud.cpp src/motion/reach.cpp
    src/motion/grasp_selection.cpp src/motion/planner.cpp src/motion/cartesian_path.cpp
    src/motion/time_parameterisation.cpp src/motion/task_plans.cpp src/motion/params.cpp
  PUBLIC wire perception grasping
  PRIVATE common PkgConfig::URDFDOM PkgConfig::FCL ${OMPL_LIBRARIES} yaml-cpp)
target_include_directories(motion SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
scooter_library(interface
  SOURCES src/interface/image_io.cpp src/interface/projector.cpp src/interface/monitor.cpp
          src/interface/video.cpp
  PUBLIC wire perception
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
scooter_library(workflow
  SOURCES src/workflow/stage.cpp src/workflow/pick_workflow.cpp src/workflow/place_and_home.cpp
    src/workflow/params.cpp
  PUBLIC wire perception grasping motion interface
  PRIVATE common yaml-cpp)

# ---- The twin (MuJoCo + OSMesa; the only target that sees the simulator) ------------------------
scooter_library(twin
  SOURCES
    src/twin/object_catalogue.cpp
    src/twin/scene_model.cpp
    src/twin/world.cpp
    src/twin/world_arm.cpp
    src/twin/world_physics.cpp
    src/twin/world_copy.cpp
    src/twin/model_edits.cpp
    src/twin/seated_user.cpp
    src/twin/laser_device.cpp
    src/twin/grip.cpp
    src/twin/midphase.cpp src/twin/scene_check.cpp
    src/twin/gl_context.cpp
    src/twin/renderer.cpp
    src/twin/depth_noise.cpp
    src/twin/ir_model.cpp
    src/twin/sensor_rig.cpp
    src/twin/arm_driver.cpp
    src/twin/expert_user.cpp
    src/twin/driver.cpp
    src/twin/route.cpp
    src/twin/projector.cpp
  PUBLIC wire
  PRIVATE common mujoco::mujoco PkgConfig::OSMESA tinyxml2::tinyxml2 yaml-cpp Threads::Threads ${OMPL_LIBRARIES} opencv_core opencv_imgproc)
target_include_directories(twin SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

# ---- Experiments and the executable --------------------------------------------------------------
# The results, read without the simulator: the attempt line's schema, the reports, statistics,
# regressions, failure causes, the ladder, the charts, the paper's numbers, run manifests, merges
# and a sweep's report. Its sources sit in src/experiment/ and their headers in
# include/scooter/experiment/, but it links neither the twin nor MuJoCo (the wall's nm check), and
# its include path holds no twin header.
scooter_stage_headers(experiment)
add_library(results STATIC
    src/experiment/attempt_line.cpp src/experiment/statistics.cpp src/experiment/paper_results.cpp
    src/experiment/report.cpp src/experiment/report_pnp.cpp src/experiment/regression.cpp src/experiment/chart.cpp
    src/experiment/causes.cpp src/experiment/ladder.cpp src/experiment/run_manifest.cpp
    src/experiment/sweep_report.cpp src/experiment/protocols.cpp src/experiment/html.cpp
    src/experiment/report_html.cpp src/experiment/wall_time.cpp)
target_include_directories(results PUBLIC ${CMAKE_BINARY_DIR}/include/experiment)
target_compile_options(results PRIVATE ${SCOOTER_WARNINGS})
target_link_libraries(results PUBLIC wire PRIVATE common nlohmann_json::nlohmann_json opencv_core
    opencv_imgproc opencv_imgcodecs)
set_target_properties(results PROPERTIES OUTPUT_NAME scooter_results)

scooter_library(experiment
  SOURCES src/experiment/preview.cpp src/experiment/placement.cpp src/experiment/perceive.cpp
    src/experiment/scoring.cpp src/experiment/twin_robot.cpp src/experiment/wall_ledger.cpp
    src/experiment/trial_runner.cpp src/experiment/trial.cpp
    src/experiment/artifacts.cpp src/experiment/protocol.cpp src/experiment/isolation.cpp
    src/experiment/selection.cpp src/experiment/insitu.cpp src/experiment/pnp.cpp
    src/experiment/pnp_layout.cpp src/experiment/pnp_trial_layout.cpp src/experiment/pnp_user.cpp src/experiment/trace.cpp src/experiment/oracles.cpp
    src/experiment/sweep.cpp
    src/experiment/hold.cpp
    src/experiment/grasp_eval.cpp src/experiment/grasp_eval_report.cpp
  PUBLIC results wire twin perception grasping motion interface workflow
  PRIVATE common nlohmann_json::nlohmann_json yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs
    Threads::Threads)

add_executable(scooter-twin src/app/main.cpp src/app/run_commands.cpp)
target_compile_options(scooter-twin PRIVATE ${SCOOTER_WARNINGS})
target_link_libraries(scooter-twin PRIVATE experiment common CLI11::CLI11)
target_compile_definitions(scooter-twin PRIVATE SCOOTER_VERSION="${PROJECT_VERSION}")


if(SCOOTER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SCOOTER_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
