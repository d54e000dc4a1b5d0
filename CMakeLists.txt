cmake_minimum_required(VERSION 3.16)
project(cemrl_ros CXX)

# Release unless asked otherwise: the default build type is unoptimised and the
# network and physics code is 10x slower without optimisation.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# On (the default for now): the whole build for this machine's CPU only (a binary dies
# with SIGILL on an older one). Off: baseline x86-64, so that a binary built here (a
# Debian package, a CI Docker image) runs on any x86-64 CPU; our float kernels are
# compiled per instruction set below and picked at run time from the CPU's features
# (sgemm_blocked.cpp), but Eigen's own code drops to SSE2, which makes training steps
# 1.3-1.45x slower on Zen 5 (docs/benchmarks.md), hence not yet the default.
option(CEMRL_NATIVE "Optimise for the building machine's CPU only (-march=native)" ON)
if(CEMRL_NATIVE)
  add_compile_options(-march=native)
endif()
# The instruction-set variants of the float kernel: only these files get the flags, and they
# hold only their kernel's code (no shared inline code that the linker could pick for a
# baseline caller); scripts/check_isa.sh checks both.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(src/core/nn/sgemm_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(src/core/nn/sgemm_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx2;-mfma")
  # This test runs the AVX-512 kernel's logic on emulated lanes through the AVX2 blocking:
  # a test binary, never shipped, so it may need AVX2 + FMA (every machine we test on).
  set_source_files_properties(test/unit/nn/test_sgemm_avx512_kernel.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mfma")
endif()
add_compile_options(-Wall -Wextra)

# pluginlib: the nodelets' class_list_macros; xmlrpcpp: included by our installed headers;
# dynamic_reconfigure: cfg/*.cfg, the nodes' live settings; nav_msgs: the sim's odom.
set(CEMRL_CATKIN_COMPONENTS
  roscpp message_generation std_msgs sensor_msgs geometry_msgs nav_msgs std_srvs
  rosgraph_msgs diagnostic_msgs diagnostic_updater dynamic_reconfigure tf2 tf2_ros urdf
  rosbag nodelet pluginlib xmlrpcpp)
find_package(catkin REQUIRED COMPONENTS ${CEMRL_CATKIN_COMPONENTS})
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# MuJoCo's CMake config needs libqhull-dev and libgl-dev (scripts/debian_packages.txt).
find_package(mujoco REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

file(GLOB CEMRL_MSG_FILES RELATIVE ${PROJECT_SOURCE_DIR}/msg CONFIGURE_DEPENDS msg/*.msg)
file(GLOB CEMRL_SRV_FILES RELATIVE ${PROJECT_SOURCE_DIR}/srv CONFIGURE_DEPENDS srv/*.srv)
add_message_files(FILES ${CEMRL_MSG_FILES})
add_service_files(FILES ${CEMRL_SRV_FILES})
generate_messages(DEPENDENCIES std_msgs sensor_msgs geometry_msgs)
# cemrl_ros/<Name>Config.h and the Python cfg module: the live settings of policy_node,
# sim_node and gait_node (Debian's dynamic_reconfigure macro; before catkin_package).
generate_dynamic_reconfigure_options(cfg/Policy.cfg cfg/Sim.cfg cfg/Gait.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES cemrl_core cemrl_ros
  CATKIN_DEPENDS roscpp message_runtime std_msgs sensor_msgs geometry_msgs nav_msgs std_srvs
                 rosgraph_msgs diagnostic_msgs diagnostic_updater dynamic_reconfigure tf2
                 tf2_ros urdf rosbag nodelet pluginlib xmlrpcpp
  DEPENDS EIGEN3)

# ---------------------------------------------------------------- core (no ROS)
file(GLOB_RECURSE CEMRL_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
add_library(cemrl_core ${CEMRL_CORE_SOURCES})
target_include_directories(cemrl_core PUBLIC include)
target_link_libraries(cemrl_core PUBLIC Eigen3::Eigen mujoco::mujoco yaml-cpp Threads::Threads)
# packageDir() finds an install space's share/cemrl_ros from its own library (dladdr).
target_link_libraries(cemrl_core PRIVATE ${CMAKE_DL_LIBS})
# packageDir()'s last resort, for the devel space and the tests: this source tree. An
# install space never needs it (share/cemrl_ros beside its lib/ comes first).
target_compile_definitions(cemrl_core PUBLIC
  CEMRL_PACKAGE_DIR="${PROJECT_SOURCE_DIR}")

# ---------------------------------------------------------------- ROS glue
file(GLOB_RECURSE CEMRL_ROS_SOURCES CONFIGURE_DEPENDS src/ros/*.cpp)
# A directory-wide include path (catkin_lint: a target must not export an external one),
# set after cemrl_core so that the core still cannot see ROS headers.
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})
add_library(cemrl_ros ${CEMRL_ROS_SOURCES})
target_include_directories(cemrl_ros PUBLIC include)
target_link_libraries(cemrl_ros PUBLIC cemrl_core ${catkin_LIBRARIES})
add_dependencies(cemrl_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg
  ${catkin_EXPORTED_TARGETS})

# ---------------------------------------------------------------- executables
file(GLOB CEMRL_NODE_SOURCES CONFIGURE_DEPENDS src/nodes/*_node.cpp)
foreach(src ${CEMRL_NODE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} cemrl_ros)
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

# The same node classes as nodelets (nodelet_plugins.xml), for graph.launch nodelets:=true.
add_library(cemrl_nodelets src/nodelets/graph_nodelets.cpp)
target_link_libraries(cemrl_nodelets cemrl_ros)

file(GLOB CEMRL_TOOL_SOURCES CONFIGURE_DEPENDS src/tools/*.cpp)
foreach(src ${CEMRL_TOOL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} cemrl_core CLI11::CLI11)
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

# Benchmarks: bench/*_bench.cpp are ROS-free, bench/*_bench_node.cpp use ROS.
file(GLOB CEMRL_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
foreach(src ${CEMRL_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(name MATCHES "_node$")
    target_link_libraries(${name} cemrl_ros)
    # bench/*.launch start these: installed with them, so an installed robot can be
    # benchmarked too.
    install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  else()
    target_link_libraries(${name} cemrl_core)
  endif()
endforeach()

install(TARGETS cemrl_core cemrl_ros cemrl_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# share/cemrl_ros: what $(find cemrl_ros)/... in the launch files names and what
# packageDir() looks for (models/ and config/) in an install space.
install(DIRECTORY launch config models weights DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES bench/graph_bench.launch bench/lockstep_bench.launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/bench)
# The Python tools users run on their runs, bags and traces (rosrun cemrl_ros X.py); the
# check_*.py and test_summary.py ones check this repository and stay in it. Installed
# beside them, the two modules they import (the script's folder is on sys.path).
catkin_install_python(PROGRAMS
  scripts/buffer_direction_stats.py scripts/diagnose_holds.py scripts/plot_bag.py
  scripts/plot_compare.py scripts/plot_encoding.py scripts/plot_training.py
  scripts/seed_curves.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES scripts/rank_correlation.py scripts/trace_csv.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---------------------------------------------------------------- tests
if(CATKIN_ENABLE_TESTING)
  # Only the unit tests parse the URDF twins with urdfdom directly.
  find_package(urdfdom REQUIRED)
  # One gtest binary per test/unit/<area>/test_<thing>.cpp, linked to the core only:
  # the unit tests must run without a ROS master. Area `ros` tests the node library's
  # master-free helpers and links it too.
  file(GLOB_RECURSE CEMRL_UNIT_TESTS CONFIGURE_DEPENDS test/unit/*/test_*.cpp)
  foreach(src ${CEMRL_UNIT_TESTS})
    get_filename_component(name ${src} NAME_WE)
    get_filename_component(dir ${src} DIRECTORY)
    get_filename_component(area ${dir} NAME)
    catkin_add_gtest(${area}_${name} ${src})
    target_include_directories(${area}_${name} PRIVATE ${urdfdom_INCLUDE_DIRS})
    target_link_libraries(${area}_${name} cemrl_core ${urdfdom_LIBRARIES} gtest_main)
    if(area STREQUAL "ros")
      target_link_libraries(${area}_${name} cemrl_ros)
    endif()
  endforeach()
  # The pearl-mode test runs the real cemrl_eval on the checkpoint it trains.
  if(TARGET train_test_pearl_mode)
    add_dependencies(train_test_pearl_mode cemrl_eval)
  endif()
  # So does the select_model.sh test, through the script.
  if(TARGET train_test_select_model)
    add_dependencies(train_test_select_model cemrl_eval)
  endif()
  # And the seed-protocol test, for cemrl_eval's refusal of a seed.
  if(TARGET train_test_eval_seeds)
    add_dependencies(train_test_eval_seeds cemrl_eval)
  endif()
  # The diagnosis tools' test runs cemrl_eval's ablation trace and cemrl_probe.
  if(TARGET train_test_diagnosis_tools)
    add_dependencies(train_test_diagnosis_tools cemrl_eval cemrl_probe)
  endif()

  # test/ros/<name>.test with a test/ros/<name>.cpp is a rostest driven by that gtest
  # node; a .test without one (hztest and the like) runs as it is.
  find_package(rostest REQUIRED)
  file(GLOB CEMRL_ROS_TESTS CONFIGURE_DEPENDS test/ros/*.test)
  foreach(launch ${CEMRL_ROS_TESTS})
    get_filename_component(name ${launch} NAME_WE)
    if(EXISTS ${PROJECT_SOURCE_DIR}/test/ros/${name}.cpp)
      add_rostest_gtest(${name}_rostest ${launch} test/ros/${name}.cpp)
      target_link_libraries(${name}_rostest cemrl_ros)
    else()
      add_rostest(${launch})
    endif()
  endforeach()
  # The results.sh test runs cemrl_eval and the demo's nodes through the script.
  add_dependencies(results_script_rostest cemrl_eval sim_node inference_node policy_node)
endif()
