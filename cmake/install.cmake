# cmake --install: the kernel's headers, the reference library and its header, the rayform
# tool, and a CMake package exporting rayform::kernel, rayform::certified, rayform::reference.
include(CMakePackageConfigHelpers)

install(DIRECTORY kernel/include/rayform DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/rayform/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rayform)

set(rayform_exported rayform_kernel)
if(TARGET rayform_certified)
  list(APPEND rayform_exported rayform_certified)
endif()
if(TARGET rayform_parallel)
  list(APPEND rayform_exported rayform_parallel)
endif()
if(TARGET rayform_reference)
  list(APPEND rayform_exported rayform_reference)
  install(DIRECTORY reference/include/rayform DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(TARGETS ${rayform_exported} EXPORT rayformTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET rayform)
  install(TARGETS rayform RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

set(rayform_config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/rayform)
install(EXPORT rayformTargets NAMESPACE rayform:: DESTINATION ${rayform_config_dir})
configure_package_config_file(cmake/rayformConfig.cmake.in ${PROJECT_BINARY_DIR}/rayformConfig.cmake
                              INSTALL_DESTINATION ${rayform_config_dir})
# Within a major version, newer minor versions keep the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rayformConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rayformConfig.cmake ${PROJECT_BINARY_DIR}/rayformConfigVersion.cmake
        DESTINATION ${rayform_config_dir})
