cmake_minimum_required(VERSION 3.16)
# C is needed for the DDS code idlc_generate emits.
project(rendezvous VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra)
# scripts/fuzz.sh: clang with libFuzzer, AddressSanitizer and UBSan everywhere.
option(RENDEZVOUS_FUZZ "Build the fuzz targets for libFuzzer (clang)" OFF)
if(RENDEZVOUS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(doctest REQUIRED)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)

# Debian's split OpenCV packages ship no CMake config: find the three modules.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc imgcodecs)
  find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
endforeach()
add_library(opencv INTERFACE)
target_include_directories(opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
target_link_libraries(opencv INTERFACE ${OPENCV_imgcodecs_LIBRARY} ${OPENCV_imgproc_LIBRARY}
                                       ${OPENCV_core_LIBRARY})

# Value types shared by every module, and the worker pool (TBB).
add_library(rendezvous_common STATIC common/worker_pool.cpp)
target_include_directories(rendezvous_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rendezvous_common PUBLIC Eigen3::Eigen PRIVATE TBB::tbb)

# The robot: mapping, frontiers, costmap, planning, exploration. No transport, no GL.
add_library(rendezvous_agent STATIC
  agent/agent_node.cpp
  agent/costmap.cpp
  agent/exploration_trace.cpp
  agent/explorer.cpp
  agent/frame_matcher.cpp
  agent/frontier_detector.cpp
  agent/leader_election.cpp
  agent/occupancy_map.cpp
  agent/path_follower.cpp
  agent/path_planner.cpp
  agent/team_agent.cpp)
target_link_libraries(rendezvous_agent PUBLIC rendezvous_common)

# ROS 2 messages (CDR) and MCAP recordings, written without ROS: what
# Foxglove, rviz2 and rosbag2 read.
find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
add_library(rendezvous_ros2 STATIC ros2/conversions.cpp ros2/mcap_writer.cpp ros2/messages.cpp)
target_link_libraries(rendezvous_ros2 PUBLIC rendezvous_agent PRIVATE PkgConfig::ZSTD ZLIB::ZLIB)

# The simulated world: maps and buildings, physics, lidar, the radio model.
# It depends on the agents' types only, never on the experiment harness.
add_library(rendezvous_world STATIC
  simulator/world/building_generator.cpp
  simulator/world/cluster_tracker.cpp
  simulator/world/communication_links.cpp
  simulator/world/floor_plan_tracer.cpp
  simulator/world/lidar.cpp
  simulator/world/live_world.cpp
  simulator/world/map_description.cpp
  simulator/world/map_io.cpp
  simulator/world/robot_motion.cpp
  simulator/world/start_poses.cpp)
target_link_libraries(rendezvous_world PUBLIC rendezvous_agent nlohmann_json::nlohmann_json PRIVATE yaml-cpp opencv)

# The experiment harness: configs, the referee (episode), batch runs and the
# in-process team, campaigns, statistics, the oracle and coverage.
add_library(rendezvous_simulator STATIC
  simulator/experiment/batch_run.cpp
  simulator/experiment/campaign.cpp
  simulator/experiment/campaign_runner.cpp
  simulator/experiment/config_reference.cpp
  simulator/experiment/coverage_tracker.cpp
  simulator/experiment/episode.cpp
  simulator/experiment/explorable_area.cpp
  simulator/experiment/oracle_meeting.cpp
  simulator/experiment/run_config.cpp
  simulator/experiment/run_recording.cpp
  simulator/experiment/run_result.cpp
  simulator/experiment/statistics.cpp
  simulator/experiment/team.cpp
  simulator/experiment/world_analyses.cpp)
target_link_libraries(rendezvous_simulator PUBLIC rendezvous_world rendezvous_ros2 nlohmann_json::nlohmann_json
                                                   Threads::Threads)
target_compile_definitions(rendezvous_simulator PRIVATE RENDEZVOUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Pictures of runs and campaigns, rendered offscreen with OpenGL: OSMesa always,
# EGL when found. GL stays private to this library (its headers name no GL type).
# Only their headers are used here: the libraries are opened when a picture is
# first drawn (visualizer/gl_context.cpp), so processes that never draw do not
# load Mesa and LLVM.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL IMPORTED_TARGET egl)
add_library(rendezvous_visualizer STATIC
  visualizer/campaign_report.cpp
  visualizer/canvas.cpp
  visualizer/gl_context.cpp
  visualizer/line_plot.cpp
  visualizer/trajectory_report.cpp)
target_link_libraries(rendezvous_visualizer PUBLIC rendezvous_simulator opencv PRIVATE ${CMAKE_DL_LIBS})
target_include_directories(rendezvous_visualizer PRIVATE ${OSMESA_INCLUDE_DIRS})
if(EGL_FOUND)
  target_include_directories(rendezvous_visualizer PRIVATE ${EGL_INCLUDE_DIRS})
  target_compile_definitions(rendezvous_visualizer PRIVATE RENDEZVOUS_HAVE_EGL)
endif()

# The deployment's transport: IDL types compiled by idlc (C), RAII wrappers
# over the Cyclone DDS C API, and the adapter between IDL and core types.
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET rendezvous_idl FILES idl/rendezvous.idl)
idlc_generate(TARGET rendezvous_ros2_idl FILES idl/ros2.idl)
add_library(rendezvous_transport STATIC transport/dds.cpp transport/dds_security.cpp transport/topics.cpp
                                        transport/wire.cpp)
# Debian's libddsc keeps the DDS Security plugins off the library path.
find_path(DDS_SECURITY_DIR libdds_security_auth.so
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib
          NO_DEFAULT_PATH)
if(NOT DDS_SECURITY_DIR)
  message(FATAL_ERROR "Cyclone DDS's security plugins (libdds_security_auth.so) not found: install libddsc0debian")
endif()
target_link_libraries(rendezvous_transport PUBLIC rendezvous_agent CycloneDDS::ddsc PRIVATE rendezvous_idl ZLIB::ZLIB)
target_include_directories(rendezvous_transport PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(rendezvous_transport PRIVATE RENDEZVOUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                         RENDEZVOUS_DDS_SECURITY_DIR="${DDS_SECURITY_DIR}")

# The ROS 2 view's DDS side: idl/ros2.idl compiled in (its header and
# descriptors are this library's, for the view and the tests' probe).
add_library(rendezvous_ros2_dds STATIC deployment/ros2_publisher.cpp)
target_link_libraries(rendezvous_ros2_dds PUBLIC rendezvous_ros2 rendezvous_transport PRIVATE rendezvous_ros2_idl)

add_library(rendezvous_deployment STATIC
  deployment/agent_process.cpp
  deployment/launcher.cpp
  deployment/process_group.cpp
  deployment/sim_process.cpp
  deployment/team_radio.cpp
  deployment/view_process.cpp)
target_link_libraries(rendezvous_deployment PUBLIC rendezvous_visualizer rendezvous_simulator rendezvous_transport
                                            rendezvous_ros2_dds Threads::Threads)

add_executable(rendezvous apps/rendezvous_main.cpp apps/bench_command.cpp apps/campaign_command.cpp apps/deployment_commands.cpp
                          apps/map_commands.cpp
                          apps/run_command.cpp apps/subcommand_hint.cpp apps/trace_map_command.cpp)
target_link_libraries(rendezvous PRIVATE rendezvous_deployment CLI11::CLI11)
target_compile_definitions(rendezvous PRIVATE RENDEZVOUS_VERSION="${PROJECT_VERSION}")

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# Benchmarks of the incremental mapping stack and the renderer (Google Benchmark), when installed.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(incremental_costs_bench bench/incremental_costs_bench.cpp)
  target_link_libraries(incremental_costs_bench PRIVATE rendezvous_simulator benchmark::benchmark)
  add_executable(render_bench bench/render_bench.cpp)
  target_link_libraries(render_bench PRIVATE rendezvous_visualizer benchmark::benchmark)
endif()
