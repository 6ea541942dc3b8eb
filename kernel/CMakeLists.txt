find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(rayform_kernel INTERFACE)
add_library(rayform::kernel ALIAS rayform_kernel)
set_target_properties(rayform_kernel PROPERTIES EXPORT_NAME kernel)
target_include_directories(rayform_kernel INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rayform_kernel INTERFACE Eigen3::Eigen)
target_compile_features(rayform_kernel INTERFACE cxx_std_17)
# The kernel's error bounds count every rounding: GCC and Clang must not contract a*b + c into
# an FMA on their own (GNU dialects do by default), so every user of the headers gets this.
target_compile_options(rayform_kernel INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
# batch.hpp passes 64-byte vectors between its always-inlined helpers; without AVX-512, GCC
# notes (as a warning, at the end of each translation unit, past any pragma) that such an
# argument's ABI differs. No such function is ever called across translation units.
target_compile_options(rayform_kernel INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-psabi>)

# rayform::<name>: the kernel plus one optional dependency, a target of its own so that a plain
# kernel user does not need it (exported under that name).
function(rayform_kernel_with name dependency)
  add_library(rayform_${name} INTERFACE)
  add_library(rayform::${name} ALIAS rayform_${name})
  set_target_properties(rayform_${name} PROPERTIES EXPORT_NAME ${name})
  target_link_libraries(rayform_${name} INTERFACE rayform_kernel ${dependency})
endfunction()

# The certified mode's exact fallback needs Boost.Multiprecision (header-only) and GMP, whose
# rationals it uses (linked by name, as the reference links it: libgmp-dev puts it on the
# default paths).
find_package(Boost 1.74 QUIET)
find_path(RAYFORM_GMP_INCLUDE_DIR gmp.h)
find_library(RAYFORM_GMP_LIBRARY gmp)
if(Boost_FOUND AND RAYFORM_GMP_INCLUDE_DIR AND RAYFORM_GMP_LIBRARY)
  rayform_kernel_with(certified "Boost::headers;gmp")
endif()

# Parallel batches need oneTBB.
find_package(TBB QUIET)
if(TBB_FOUND)
  rayform_kernel_with(parallel TBB::tbb)
endif()
