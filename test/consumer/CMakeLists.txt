# An outside project that uses an installed pcl_decoration: built and run by the InstallConsumer test.
cmake_minimum_required(VERSION 3.16)
project(pcl_decoration_consumer C CXX)  # C too: PCL's VTK probes MPI with a C compiler
set(CMAKE_CXX_STANDARD 17)
find_package(pcl_decoration REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer pcl_decoration::pcl_decoration pcl_decoration::pcl_decoration_io)
