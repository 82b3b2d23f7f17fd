cmake_minimum_required(VERSION 3.22)
project(consumer CXX)
set(CMAKE_CXX_STANDARD 20)

# the planner alone (Eigen only)
find_package(pathwarp REQUIRED COMPONENTS planner sim)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE pathwarp::planner)

# plan and replay in MuJoCo through pathwarp::sim
add_executable(consumer_sim replay_main.cc)
target_link_libraries(consumer_sim PRIVATE pathwarp::sim)

# read a scenario file and write plan.json through pathwarp::tools
find_package(pathwarp REQUIRED COMPONENTS tools)
add_executable(consumer_tools tools_main.cc)
target_link_libraries(consumer_tools PRIVATE pathwarp::tools)
