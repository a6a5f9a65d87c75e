# Benchmarks: programs that print figures (speed and accuracy targets live here, never in timed
# unit tests). Each benchmarks/<name>.cpp becomes pcl_decoration_bench_<name>; build Release.
file(GLOB PCL_DECORATION_BENCHMARKS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(bench_source ${PCL_DECORATION_BENCHMARKS})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(pcl_decoration_bench_${bench_name} ${bench_source})
  target_link_libraries(pcl_decoration_bench_${bench_name} PRIVATE pcl_decoration pcl_decoration_io pcl_decoration_visualization)
endforeach()

# The bare real limbs beside the source tree (the shared data); --data overrides the folder.
target_compile_definitions(pcl_decoration_bench_real_limbs PRIVATE
  PCL_DECORATION_REAL_PLAIN_DIR="${CMAKE_SOURCE_DIR}/../shared/data/real/plain")
