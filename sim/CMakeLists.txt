find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
add_library(kytoon_sim ground_contact.cc banded_lu.cc lumped_tether.cc)
add_library(kytoon::sim ALIAS kytoon_sim)
target_link_libraries(kytoon_sim PUBLIC kytoon::models Eigen3::Eigen PRIVATE PkgConfig::ODE kytoon_warnings)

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
target_link_libraries(kytoon_sim PUBLIC kytoon::linear fmt::fmt
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
  SUNDIALS::sunmatrixband)
