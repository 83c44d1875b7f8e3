add_subdirectory(mtp)
if(MTP_BUILD_GUI)
  add_subdirectory(workbench)
endif()
