cmake_minimum_required(VERSION 3.16)
project(virtual_finishing LANGUAGES CXX)

# Release with -O3 unless the caller asks for something else.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp rosbag std_msgs geometry_msgs visualization_msgs rosgraph_msgs tf2_ros)
find_package(Eigen3 REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenMP REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES vf_dem
  CATKIN_DEPENDS roscpp rosbag std_msgs geometry_msgs visualization_msgs rosgraph_msgs tf2_ros
)

# ---- ROS-free core: Eigen, assimp, yaml-cpp, OpenMP; never roscpp ----
add_library(vf_dem
  src/dem/bodies.cpp
  src/dem/clump_builder.cpp
  src/dem/contact_forces.cpp
  src/dem/integrator.cpp
  src/dem/mass_properties.cpp
  src/dem/materials.cpp
  src/dem/media_config.cpp
  src/dem/media_shape.cpp
  src/dem/mesh.cpp
  src/dem/mesh_body.cpp
  src/dem/mesh_grid.cpp
  src/dem/neighbor_list.cpp
  src/dem/scene.cpp
  src/dem/settings.cpp
  src/dem/state_file.cpp
  src/dem/simulation.cpp
  src/dem/wall_contacts.cpp
  src/dem/yaml_reader.cpp
)
target_include_directories(vf_dem PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_link_libraries(vf_dem PUBLIC yaml-cpp assimp::assimp OpenMP::OpenMP_CXX)
target_compile_options(vf_dem PRIVATE -Wall -Wextra)

# Virtual experiments (calibration tests, bowl fill), also ROS-free.
add_library(vf_experiments
  src/experiments/bowl_fill.cpp
  src/experiments/drop_test.cpp
  src/experiments/experiment.cpp
  src/experiments/incline.cpp
  src/experiments/machine.cpp
  src/experiments/machine_setup.cpp
  src/experiments/pendulum.cpp
)
target_link_libraries(vf_experiments PUBLIC vf_dem)
target_compile_options(vf_experiments PRIVATE -Wall -Wextra)

# ---- Offline runner: runs an experiment config, writes results and a bag ----
add_executable(vf_run src/runner/run_experiment.cpp src/runner/bag_writer.cpp)
target_include_directories(vf_run PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(vf_run vf_experiments ${catkin_LIBRARIES})

# ---- Benchmark (bench/, not a test) ----
if(EXISTS ${PROJECT_SOURCE_DIR}/bench/bench_spheres.cpp)
add_executable(vf_bench_spheres bench/bench_spheres.cpp)
target_link_libraries(vf_bench_spheres vf_dem)
endif()

# ---- Tests ----
if(CATKIN_ENABLE_TESTING)
  set(VF_TESTS
    test_materials
    test_contact_law
    test_mesh_contact
    test_mass_properties
    test_mesh_body
    test_media_shapes
    test_state_file
    test_conservation
    test_pile_and_disc
    test_timestep_and_stability
    test_determinism
    test_machine_run
    test_calibration
  )
  foreach(t ${VF_TESTS})
    catkin_add_gtest(${t} test/${t}.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    target_link_libraries(${t} vf_experiments gtest_main)
    target_compile_definitions(${t} PRIVATE VF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
  catkin_add_gtest(test_runner_cli test/test_runner_cli.cpp WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  target_include_directories(test_runner_cli PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_runner_cli ${catkin_LIBRARIES} gtest_main)
  target_compile_definitions(test_runner_cli PRIVATE VF_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VF_RUN="$<TARGET_FILE:vf_run>")
  add_dependencies(test_runner_cli vf_run)
endif()
