find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

# The case format and the variants, shared by the tool and the tests of the eval contract.
add_library(rayform_cases STATIC cases.cpp variants.cpp example.cpp suites.cpp)
target_include_directories(rayform_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rayform_cases
  PUBLIC rayform::certified nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt rayform_build_settings)
if(TARGET rayform_reference)
  find_package(TBB REQUIRED)
  target_sources(rayform_cases PRIVATE bench.cpp check.cpp parallel.cpp report.cpp)
  target_link_libraries(rayform_cases PRIVATE TBB::tbb rayform::parallel)
  target_link_libraries(rayform_cases PUBLIC rayform::reference)
  target_compile_definitions(rayform_cases PUBLIC RAYFORM_HAVE_REFERENCE)
endif()

# Embree 3, a peer in the report and the benchmark, when it is installed (libembree-dev).
find_package(embree 3 QUIET)
if(embree_FOUND)
  target_sources(rayform_cases PRIVATE embree_peer.cpp)
  target_link_libraries(rayform_cases PRIVATE embree)
  target_compile_definitions(rayform_cases PUBLIC RAYFORM_HAVE_EMBREE)
  set_property(GLOBAL PROPERTY RAYFORM_EMBREE ON)
  message(STATUS "rayform: Embree ${embree_VERSION} found: the embree peer is built")
else()
  message(STATUS "rayform: Embree 3 not found: no embree peer in the report and bench")
endif()

add_executable(rayform main.cpp)
target_link_libraries(rayform PRIVATE rayform_cases CLI11::CLI11 rayform_build_settings)
