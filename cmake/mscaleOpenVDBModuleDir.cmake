# Sets MSCALE_OPENVDB_MODULE_DIR, the folder of OpenVDB's FindOpenVDB.cmake: OpenVDB installs no
# package configuration, only Find modules beside its library (lib/<multiarch>/cmake/OpenVDB on
# Debian). Shared by the build and by mscaleConfig.cmake; set the cache variable to override.
find_path(MSCALE_OPENVDB_MODULE_DIR FindOpenVDB.cmake
  HINTS ${OpenVDB_ROOT} ENV OpenVDB_ROOT
  PATH_SUFFIXES lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB lib64/cmake/OpenVDB lib/cmake/OpenVDB
  DOC "folder of OpenVDB's FindOpenVDB.cmake")
