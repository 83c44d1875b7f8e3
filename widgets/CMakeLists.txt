# widgets: Qt6 Widgets of the workbench. One class per file; headers in include/mtp/widgets/.
set(CMAKE_AUTOMOC ON)  # Qt meta-object code for this folder only (core and its tests need none)
file(GLOB MTP_WIDGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB MTP_WIDGET_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/mtp/widgets/*.h)
add_library(mtp_widgets STATIC ${MTP_WIDGET_SOURCES} ${MTP_WIDGET_HEADERS})
target_include_directories(mtp_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set(MTP_WIDGET_CORE_LIBS)
foreach(area IN LISTS MTP_CORE_AREAS)
  if(TARGET mtp_${area})
    list(APPEND MTP_WIDGET_CORE_LIBS mtp_${area})
  endif()
endforeach()
target_link_libraries(mtp_widgets PUBLIC ${MTP_WIDGET_CORE_LIBS} Qt6::Widgets Qt6::PrintSupport Qt6::Svg
                                         QCustomPlotQt6::QCustomPlotQt6)
target_compile_definitions(mtp_widgets PUBLIC MTP_VERSION="${PROJECT_VERSION}")
target_link_libraries(mtp_widgets PUBLIC mtp_git_hash_header)
qt_add_resources(mtp_widgets "mtp_resources" PREFIX "/" BASE ${PROJECT_SOURCE_DIR}/resources
                 FILES ${MTP_RESOURCE_FILES})
mtp_target_defaults(mtp_widgets)
