# core: plain C++20 + Eigen + OpenCV, no Qt. Areas in dependency order (an area uses only those
# before it; the list is MTP_CORE_AREAS in the top-level CMakeLists.txt). Each area's CMakeLists.txt declares mtp_<area> through mtp_core_library().
foreach(area IN LISTS MTP_CORE_AREAS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
