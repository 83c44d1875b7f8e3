mtp_core_library(NAME base)
