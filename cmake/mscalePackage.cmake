# `cmake --install build --prefix P`: the headers, the module libraries, the CLI, the CMake
# package (P/lib/cmake/mscale) and the pkg-config file (P/lib/pkgconfig/mscale.pc). Both files
# locate P from where they are, so that the prefix can be chosen at install time.
include(CMakePackageConfigHelpers)
set(MSCALE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mscale)

install(DIRECTORY ${CMAKE_SOURCE_DIR}/lib/mscale DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(TARGETS mscale EXPORT mscaleTargets)
install(TARGETS mscale_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT mscaleTargets NAMESPACE mscale:: DESTINATION ${MSCALE_CMAKE_DIR})

configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/mscaleConfig.cmake.in ${CMAKE_BINARY_DIR}/mscaleConfig.cmake
                              INSTALL_DESTINATION ${MSCALE_CMAKE_DIR})
# 0.x: a minor version may break the API.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/mscaleConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/mscaleConfig.cmake ${CMAKE_BINARY_DIR}/mscaleConfigVersion.cmake
              ${CMAKE_SOURCE_DIR}/cmake/FindMETIS.cmake
        DESTINATION ${MSCALE_CMAKE_DIR})

# pkg-config: the modules, each before the ones it uses (they are declared in dependency order),
# then the libraries without a .pc file by the paths the build found. OpenVDB is not among them:
# it is linked into the loaded module LIBDIR/mscale/libmscale_vdb.so alone.
file(RELATIVE_PATH MSCALE_PC_PREFIX /P/${CMAKE_INSTALL_LIBDIR}/pkgconfig /P)
string(REGEX REPLACE "/$" "" MSCALE_PC_PREFIX "${MSCALE_PC_PREFIX}")
set(MSCALE_PC_LIBS ${MSCALE_MODULES})
list(REVERSE MSCALE_PC_LIBS)
list(TRANSFORM MSCALE_PC_LIBS PREPEND -lmscale_)
list(APPEND MSCALE_PC_LIBS ${HDF5_C_LIBRARY_hdf5} ${METIS_LIBRARY} ${CMAKE_THREAD_LIBS_INIT})
if(CMAKE_DL_LIBS)  # volume loads the OpenVDB module with dlopen (in libc itself since glibc 2.34)
  list(APPEND MSCALE_PC_LIBS -l${CMAKE_DL_LIBS})
endif()
if(MSCALE_SANITIZE)
  list(APPEND MSCALE_PC_LIBS -fsanitize=address,undefined)
endif()
list(JOIN MSCALE_PC_LIBS " " MSCALE_PC_LIBS)
configure_file(${CMAKE_SOURCE_DIR}/cmake/mscale.pc.in ${CMAKE_BINARY_DIR}/mscale.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/mscale.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
