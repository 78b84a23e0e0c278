# One Catch2 executable per layer, in the folder of the same name as its src/ layer.
add_library(pushview_catch_main STATIC catch_main.cpp)
target_link_libraries(pushview_catch_main PUBLIC Catch2::Catch2)

# pushview_add_tests(area LIBS...): tests/<area>/*.cpp into test_<area>, linked
# with the given layer targets, discovered by ctest as "<area>: ...". Every
# render is off-screen, so DISPLAY is cleared.
function(pushview_add_tests area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  add_executable(test_${area} ${sources})
  target_include_directories(test_${area} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(test_${area} PRIVATE ${ARGN} pushview_catch_main)
  target_compile_options(test_${area} PRIVATE ${PUSHVIEW_WARNINGS})
  catch_discover_tests(test_${area} TEST_PREFIX "${area}: " PROPERTIES ENVIRONMENT "DISPLAY=")
endfunction()

pushview_add_tests(core pushview_core)
pushview_add_tests(pipeline pushview_pipeline)
pushview_add_tests(dataset pushview_dataset)
# The inputs the fuzzers (fuzz/) and the bad-input review found, replayed.
target_compile_definitions(test_dataset PRIVATE PUSHVIEW_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz")
pushview_add_tests(metrics pushview_metrics)     # no VTK, no TBB: the metrics are pure
pushview_add_tests(render pushview_render)
pushview_add_tests(report pushview_report)
pushview_add_tests(pcl_lines pushview_pcl_lines)
pushview_add_tests(bench pushview_bench)
pushview_add_tests(sim pushview_sim)
# The committed benchmark scenes, for the regeneration test.
target_compile_definitions(test_sim PRIVATE PUSHVIEW_SCENES_DIR="${PROJECT_SOURCE_DIR}/benchmarks/scenes"
                           PUSHVIEW_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz")
if(PUSHVIEW_WITH_TORCH)
  pushview_add_tests(learn pushview_learn ${TORCH_LIBRARIES})
  target_compile_definitions(test_learn PRIVATE PUSHVIEW_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
endif()
# The subcommands, through CLI11 as main.cpp runs them (the same objects as the executable).
pushview_add_tests(cli pushview_cli)
# The CLI end to end: every bad input gives one line naming the file, exit 2, no result.
add_test(NAME "cli: pushview run bad inputs"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_run_bad_input.sh $<TARGET_FILE:pushview>)
add_test(NAME "cli: pushview synth bad options and seeds files"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_synth_bad_input.sh $<TARGET_FILE:pushview>)
add_test(NAME "cli: pushview crop cuts windows around the targets, bad input refused"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_crop.sh $<TARGET_FILE:pushview> ${PROJECT_SOURCE_DIR})
add_test(NAME "cli: pushview run on a raw frame and a scene"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_run_ok.sh $<TARGET_FILE:pushview> ${PROJECT_SOURCE_DIR})

# Hostile input files through the CLI: one line naming the file, exit 2, no result, no hang.
add_test(NAME "dataset: pushview on hostile input files"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dataset/cli_hostile_files.sh $<TARGET_FILE:pushview>)

# The layering rule of the README: no file includes a header of a layer above its own.
add_test(NAME "layers: includes point down only"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_includes.py ${PROJECT_SOURCE_DIR})
add_test(NAME "layers: the check catches an upward include"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_includes.py --self-test)

# scripts/slurm_bench.sh on a one-node Slurm cluster that the test starts and stops on 127.0.0.1:
# the benchmark scenes as 4 shards, the merged summary equal to the unsharded one.
add_test(NAME "slurm: sharded bench through slurm_bench.sh, merged summary exact"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_bench_test.sh $<TARGET_FILE:pushview> ${PROJECT_SOURCE_DIR})
set_tests_properties("slurm: sharded bench through slurm_bench.sh, merged summary exact" PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
# The bench on mutated benchmark scenes (bad names, bad UTF-8, a push model of an unknown version, HTML in an id),
# and killed with SIGKILL at several moments, then rerun into the same directory.
add_test(NAME "bench: bad scenes are listed as failed, the rest scored"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_bad_scenes_cli.sh $<TARGET_FILE:pushview> ${PROJECT_SOURCE_DIR})
add_test(NAME "bench: SIGKILL leaves no half-written output, a rerun works"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_kill_rerun.sh $<TARGET_FILE:pushview> ${PROJECT_SOURCE_DIR})
# The arm executor without ROS: kinematics, plan, refusals, the simulated trial.
pushview_add_tests(arm pushview_arm)
target_compile_definitions(test_arm PRIVATE PUSHVIEW_SCENES_DIR="${PROJECT_SOURCE_DIR}/benchmarks/scenes")
# The ROS backend end to end: roscore on a free port, the fake camera and
# arm of tests/arm_ros, `pushview trial --backend ros`, its bags read back.
add_executable(fake_camera arm_ros/fake_camera.cpp)
target_link_libraries(fake_camera PRIVATE pushview_arm_ros)
target_compile_options(fake_camera PRIVATE ${PUSHVIEW_WARNINGS})
add_test(NAME "arm_ros: live trial over ROS (roscore, fake arm and camera, bags)"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/arm_ros/ros_trial_test.py $<TARGET_FILE:pushview>
                 $<TARGET_FILE:fake_camera> ${PROJECT_SOURCE_DIR}/benchmarks/scenes/apple_dusk_01
                 ${CMAKE_CURRENT_SOURCE_DIR}/arm_ros/fake_arm.py)
set_tests_properties("arm_ros: live trial over ROS (roscore, fake arm and camera, bags)" PROPERTIES
                     TIMEOUT 400 ENVIRONMENT "DISPLAY=")
add_test(NAME "arm: pushview trial bad inputs and dry run"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/arm/cli_trial.sh $<TARGET_FILE:pushview> ${PROJECT_SOURCE_DIR}/benchmarks/scenes)
set_tests_properties("arm: pushview trial bad inputs and dry run" PROPERTIES ENVIRONMENT "DISPLAY=")
