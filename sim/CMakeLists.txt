find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

# The libraries that come both shared and static, as the program being linked asks
# (its property KYTOON_STATIC_LINK, set by kytoon_static_runtime in the top-level
# CMakeLists.txt): the archives for the kytoon executable, the shared libraries otherwise.
set(_kytoon_static "$<BOOL:$<TARGET_PROPERTY:KYTOON_STATIC_LINK>>")
set(_kytoon_shared "$<NOT:${_kytoon_static}>")

# ODE's archive needs libccd (a C library), which Debian ships as a shared library only
# (libccd2, a dependency of libode-dev).
add_library(kytoon_ode INTERFACE)
if(KYTOON_STATIC_RUNTIME)
  find_library(KYTOON_ODE_ARCHIVE NAMES libode.a HINTS ${ODE_LIBDIR} NO_DEFAULT_PATH REQUIRED)
  find_library(KYTOON_CCD_LIBRARY NAMES ccd libccd.so.2 HINTS ${ODE_LIBDIR} REQUIRED)
  target_include_directories(kytoon_ode SYSTEM INTERFACE
    $<TARGET_PROPERTY:PkgConfig::ODE,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_options(kytoon_ode INTERFACE
    $<TARGET_PROPERTY:PkgConfig::ODE,INTERFACE_COMPILE_OPTIONS>)
  target_link_libraries(kytoon_ode INTERFACE
    $<${_kytoon_static}:${KYTOON_ODE_ARCHIVE}> $<${_kytoon_static}:${KYTOON_CCD_LIBRARY}>
    $<${_kytoon_shared}:PkgConfig::ODE>)
else()
  target_link_libraries(kytoon_ode INTERFACE PkgConfig::ODE)
endif()

add_library(kytoon_sim ground_contact.cc banded_lu.cc lumped_tether.cc)
add_library(kytoon::sim ALIAS kytoon_sim)
target_link_libraries(kytoon_sim PUBLIC kytoon::models Eigen3::Eigen PRIVATE kytoon_ode kytoon_warnings)

# The balloon's rigid-body model, loads, equilibrium and the CVODE integrator.
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense
  sunmatrixband)
target_sources(kytoon_sim PRIVATE
  balloon_body.cc
  balloon_loads.cc
  balloon_dynamics.cc
  neumark_tether.cc
  static_equilibrium.cc
  ode_integrator.cc
  sundials_kernels.cc
  response_fit.cc
  tethered_system.cc
  linearization.cc
  gust_linearization.cc
  linearized_sweep.cc
  crosscheck.cc
  simulation.cc
  turbulence_ensemble.cc)
target_include_directories(kytoon_sim PUBLIC ${PROJECT_SOURCE_DIR})
set(_kytoon_sundials cvode nvecserial sunmatrixdense sunlinsoldense sunmatrixband)
add_library(kytoon_sundials INTERFACE)
foreach(c IN LISTS _kytoon_sundials)
  if(KYTOON_STATIC_RUNTIME)
    # The archive itself: Debian's SUNDIALS::sunlinsol*_static bring the shared sunmatrix
    # libraries with them.
    target_link_libraries(kytoon_sundials INTERFACE
      $<${_kytoon_static}:$<TARGET_FILE:SUNDIALS::${c}_static>> $<${_kytoon_shared}:SUNDIALS::${c}>)
  else()
    target_link_libraries(kytoon_sundials INTERFACE SUNDIALS::${c})
  endif()
endforeach()
target_link_libraries(kytoon_sim PUBLIC kytoon::linear fmt::fmt-header-only
  PRIVATE kytoon_sundials)
