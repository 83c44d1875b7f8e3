mtp_core_library(NAME io
  SOURCES JsonFields.cpp Setup.cpp
  DEPS mtp::optics mtp::target nlohmann_json::nlohmann_json)
