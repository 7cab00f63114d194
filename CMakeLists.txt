cmake_minimum_required(VERSION 3.16)
# C too: PCL pulls in VTK, whose MPI target needs the C language when built standalone (colcon).
project(active_pose_estimation C CXX)

# Layers (doc/design.md section 4): core < pomcp < search < pose; core < perception, sim;
# config; hierarchy; tools; nodes. Each library links only the layers below it, and nothing
# below the nodes layer includes a ROS header or links ${catkin_LIBRARIES}: scripts/
# check_layers.sh checks the includes of the sources and the links of ape_links.tsv (below).
# Include folders and definitions are set per target; nothing is set directory-wide.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)
# The planners count cells with popcount: use the instruction (every x86-64 CPU since 2008
# has it) rather than libgcc's software loop. Turn off for older CPUs.
option(APE_USE_POPCNT "compile with -mpopcnt on x86-64" ON)
if(APE_USE_POPCNT AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_compile_options(-mpopcnt)
endif()

set(APE_ROS_DEPS
  roscpp std_msgs geometry_msgs sensor_msgs visualization_msgs diagnostic_msgs actionlib_msgs
  actionlib message_generation tf2 tf2_ros tf2_eigen image_transport cv_bridge pcl_ros
  pcl_conversions urdf kdl_parser)

find_package(catkin REQUIRED COMPONENTS ${APE_ROS_DEPS})
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(benchmark QUIET)

# Messages and services of the ROS interface (README "ROS", doc/design.md section 10).
add_message_files(FILES Particle.msg BeliefArray.msg GroundTruth.msg ObjectCells.msg
  EpisodeProgress.msg)
add_service_files(FILES Move.srv Reset.srv)
add_action_files(FILES FindObject.action SearchObject.action EstimatePose.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)


# What users of the package need at run time: the build dependencies, with the message
# runtime in the place of the message generator.
set(APE_RUNTIME_DEPS ${APE_ROS_DEPS})
list(REMOVE_ITEM APE_RUNTIME_DEPS message_generation)
list(APPEND APE_RUNTIME_DEPS message_runtime)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ape_core ape_search ape_pose ape_config ape_hierarchy ape_perception ape_sim ape_nodes
    ape_estimator_nodes
  # Every package whose headers the installed headers include, and the message runtime.
  CATKIN_DEPENDS ${APE_RUNTIME_DEPS}
  DEPENDS EIGEN3 YAML_CPP)

# The package's headers, for the targets that include them (each adds it itself).
set(APE_INCLUDE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)

# ---------------------------------------------------------------- core (ROS-free)
add_library(ape_core
  src/core/grid.cpp
  src/core/shape.cpp
  src/core/object_library.cpp
  src/core/scene.cpp
  src/core/placement.cpp
  src/core/ray_box.cpp
  src/core/camera.cpp
  src/core/grid_moves.cpp
  src/core/observation.cpp
  src/core/view_raster.cpp
  src/core/shared_options.cpp
  src/core/yaml_util.cpp
  src/core/rng.cpp)
target_include_directories(ape_core PUBLIC ${APE_INCLUDE})
target_include_directories(ape_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR})
target_link_libraries(ape_core PUBLIC yaml-cpp)

add_library(ape_search
  src/search/search_options.cpp
  src/search/pose_space.cpp
  src/search/search_model.cpp
  src/search/rollout_policies.cpp
  src/search/baseline_policies.cpp
  src/search/grid_world.cpp
  src/search/search_episode.cpp)
target_include_directories(ape_search PUBLIC ${APE_INCLUDE})
target_link_libraries(ape_search PUBLIC ape_core)

add_library(ape_pose
  src/pose/pose_model.cpp
  src/pose/hand_off.cpp
  src/pose/pose_episode.cpp)
target_include_directories(ape_pose PUBLIC ${APE_INCLUDE})
target_link_libraries(ape_pose PUBLIC ape_search)

# ---------------------------------------------------------------- simulator (ROS-free)
# cmake/sim.cmake defines ape_sim (Bullet, KDL, urdf) and appends to APE_BENCH_SOURCES,
# APE_BENCH_LIBRARIES and APE_INSTALL_TARGETS; cmake/nodes.cmake the ROS layer.
# src/tools/package_files.cpp: where every tool finds the package's files at run time.
set(APE_BENCH_SOURCES src/tools/bench_main.cpp src/tools/bench_search.cpp src/tools/bench_pose.cpp
  src/tools/package_files.cpp)
set(APE_BENCH_LIBRARIES ape_pose)
set(APE_INSTALL_TARGETS ape_core ape_search ape_pose)
include(cmake/sim.cmake)
include(cmake/perception.cmake)

# ---------------------------------------------------------------- configuration (ROS-free)
# The one loader of search, pose and perception options, for the tools and the nodes alike.
add_library(ape_config src/config/configuration.cpp)
target_include_directories(ape_config PUBLIC ${APE_INCLUDE})
target_link_libraries(ape_config PUBLIC ape_pose ape_perception)
list(APPEND APE_INSTALL_TARGETS ape_config)
list(APPEND APE_BENCH_LIBRARIES ape_config)

# ---------------------------------------------------------------- hierarchy (ROS-free)
# The chain search -> hand-off -> pose -> refinement, the final estimate and the one
# definition of success, for the tools and the nodes alike.
add_library(ape_hierarchy
  src/hierarchy/estimate.cpp
  src/hierarchy/success.cpp
  src/hierarchy/hierarchy.cpp)
target_include_directories(ape_hierarchy PUBLIC ${APE_INCLUDE})
target_link_libraries(ape_hierarchy PUBLIC ape_config)
list(APPEND APE_INSTALL_TARGETS ape_hierarchy)

# ---------------------------------------------------------------- nodes (ROS)
# cmake/nodes.cmake defines the ROS layer: message conversions and the *_node executables.
option(APE_BUILD_NODES "build the ROS nodes layer (off: the ROS-free libraries and tools)" ON)
if(APE_BUILD_NODES)
  include(cmake/nodes.cmake)
endif()

# ---------------------------------------------------------------- tools
# No source path is compiled in: the tools find config/ and urdf/ at run time, installed or
# not (src/tools/package_files.h).
add_executable(ape_experiment src/tools/ape_experiment.cpp src/tools/experiment.cpp
  src/tools/bullet_world.cpp src/tools/package_files.cpp)
target_include_directories(ape_experiment PRIVATE ${APE_INCLUDE})
target_link_libraries(ape_experiment ape_hierarchy ape_sim CLI11::CLI11
  nlohmann_json::nlohmann_json)
list(APPEND APE_INSTALL_TARGETS ape_experiment)

# A sensor profile's perception error rates against the ground truth (src/tools/calibration.h).
add_executable(ape_calibrate src/tools/ape_calibrate.cpp src/tools/calibration.cpp
  src/tools/package_files.cpp)
target_include_directories(ape_calibrate PRIVATE ${APE_INCLUDE})
target_link_libraries(ape_calibrate ape_config ape_sim CLI11::CLI11 nlohmann_json::nlohmann_json)
list(APPEND APE_INSTALL_TARGETS ape_calibrate)

# One view under each sensor profile (doc/sensor_profiles.png).
add_executable(ape_sensor_views src/tools/sensor_views.cpp src/tools/package_files.cpp)
target_include_directories(ape_sensor_views PRIVATE ${APE_INCLUDE})
target_include_directories(ape_sensor_views SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ape_sensor_views ape_sim opencv_core opencv_imgproc opencv_imgcodecs
  CLI11::CLI11)
list(APPEND APE_INSTALL_TARGETS ape_sensor_views)

if(benchmark_FOUND)
  add_executable(ape_bench ${APE_BENCH_SOURCES})
  target_include_directories(ape_bench PRIVATE ${APE_INCLUDE})
  target_link_libraries(ape_bench ${APE_BENCH_LIBRARIES} benchmark::benchmark)
  list(APPEND APE_INSTALL_TARGETS ape_bench)
else()
  message(WARNING "Google Benchmark not found: ape_bench is not built (apt-get install libbenchmark-dev)")
endif()

# ---------------------------------------------------------------- tests (gtest, no roscore)
if(CATKIN_ENABLE_TESTING)
  # ape_add_gtest & co. (cmake/test_helpers.cmake) register a test, give it APE_SOURCE_DIR
  # (the package's files) and list it in the manifest that scripts/count_results.py checks
  # the results against.
  include(cmake/test_helpers.cmake)
  ape_add_gtest(test_core
    test/test_shape.cpp
    test/test_scene.cpp
    test/test_camera.cpp
    test/test_config_files.cpp
    test/test_bad_input.cpp
    test/test_rng.cpp)
  target_link_libraries(test_core ape_config gtest_main)
  # The planner and the episode stepper on a toy model (the tiger problem), no package model.
  ape_add_gtest(test_pomcp test/test_planner_toy.cpp)
  target_link_libraries(test_pomcp ape_core gtest_main)
  ape_add_gtest(test_search
    test/test_search_model.cpp
    test/test_planner.cpp
    test/test_baselines.cpp)
  target_link_libraries(test_search ape_hierarchy gtest_main)
  ape_add_gtest(test_pose test/test_pose_model.cpp)
  target_link_libraries(test_pose ape_hierarchy gtest_main)
  # The hierarchy: the check against a truth, the success rule, the final estimate, the seed
  # streams and the chain in the grid world.
  ape_add_gtest(test_hierarchy test/test_hierarchy.cpp)
  target_link_libraries(test_hierarchy ape_hierarchy gtest_main)
  # ape_experiment as a program (signals, write errors, refused options), run as a subprocess,
  # and the tools' package files.
  ape_add_gtest(test_experiment_tool test/test_experiment_tool.cpp
    src/tools/package_files.cpp)
  target_link_libraries(test_experiment_tool nlohmann_json::nlohmann_json gtest_main)
  target_compile_definitions(test_experiment_tool PRIVATE
    APE_EXPERIMENT_BIN="$<TARGET_FILE:ape_experiment>")
  add_dependencies(test_experiment_tool ape_experiment)
  # scripts/count_results.py, which decides what scripts/test reports, on made-up results.
  ape_add_pyunit(count_results test/test_count_results.py)
  # scripts/intervals.py, the study's intervals and paired tests.
  ape_add_pyunit(intervals test/test_intervals.py)
  # scripts/compare_policies.py, the search policies' side-by-side table.
  ape_add_pyunit(compare_policies test/test_compare_policies.py)
  # scripts/sweep.py's settings and commands (policies, starts, the planner's names kept).
  ape_add_pyunit(sweep_settings test/test_sweep_settings.py)
  # The quick sweep through two Dask workers gives the local runner's rows.
  ape_add_pyunit(sweep_dask test/test_sweep_dask.py
    ARGS --bin ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/ape_experiment)
  include(cmake/sim_tests.cmake)
  include(cmake/perception_tests.cmake)
  if(APE_BUILD_NODES)
    include(cmake/nodes_tests.cmake)
  endif()
endif()

# ---------------------------------------------------------------- fuzz targets (clang)
# libFuzzer targets of the loaders and message conversions (cmake/fuzz.cmake), built by
# scripts/test_sanitizers.sh in its own build folder; off in the catkin build.
option(APE_FUZZ "build the libFuzzer targets (clang, with the sanitizer flags)" OFF)
if(APE_FUZZ)
  include(cmake/fuzz.cmake)
endif()

# ---------------------------------------------------------------- the layers' links
# One line per library of a layer: its name and the libraries it links (direct, PUBLIC and
# PRIVATE), for scripts/check_layers.sh.
set(APE_LAYER_LIBRARIES ape_core ape_search ape_pose ape_perception ape_sim ape_config
  ape_hierarchy)
if(TARGET ape_nodes)
  list(APPEND APE_LAYER_LIBRARIES ape_nodes ape_estimator_nodes)
endif()
set(APE_LINKS "")
foreach(t ${APE_LAYER_LIBRARIES})
  string(APPEND APE_LINKS "${t}\t$<JOIN:$<TARGET_PROPERTY:${t},LINK_LIBRARIES>,;>\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/ape_links.tsv CONTENT "${APE_LINKS}")

# ---------------------------------------------------------------- install
install(TARGETS ${APE_INSTALL_TARGETS}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/active_pose_estimation/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
foreach(dir config launch rviz urdf)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir})
    install(DIRECTORY ${dir} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  endif()
endforeach()
