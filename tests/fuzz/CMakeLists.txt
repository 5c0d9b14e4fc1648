# libFuzzer targets, built by scripts/fuzz with clang into build-fuzz/ (configure with
# -DSCOOTER_FUZZ=ON; every library is compiled with -fsanitize=fuzzer-no-link,address,undefined so
# the fuzzer sees their branches). One target per file format a user hands the project: each
# feeds its input to the loader and accepts any std::exception (a clear error is the loader's
# job); a crash, a sanitizer finding, a hang or a leak is a finding. Seeds: corpus/<target>/.
function(scooter_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

scooter_fuzz_target(fuzz_pcd LIBS perception)
scooter_fuzz_target(fuzz_params LIBS workflow)
scooter_fuzz_target(fuzz_catalogue LIBS twin)
scooter_fuzz_target(fuzz_grasps_json LIBS grasping)
scooter_fuzz_target(fuzz_attempts LIBS experiment)
scooter_fuzz_target(fuzz_scene LIBS twin)
