# mtp-bench: every benchmark of the project in one Google Benchmark binary (never run by ctest).
find_package(benchmark REQUIRED)
file(GLOB MTP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Bench.cpp)
add_executable(mtp-bench ${MTP_BENCH_SOURCES})
set(MTP_BENCH_LIBS)
foreach(area IN LISTS MTP_CORE_AREAS)
  if(TARGET mtp_${area})
    list(APPEND MTP_BENCH_LIBS mtp_${area})
  endif()
endforeach()
target_link_libraries(mtp-bench PRIVATE ${MTP_BENCH_LIBS} benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(mtp-bench PRIVATE MTP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mtp_target_defaults(mtp-bench)
# Not installed: a development tool, run from the build tree (keeps libbenchmark out of the .deb).
