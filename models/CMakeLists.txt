add_library(kytoon_models
  balloon_parameters.cc
  aero_coefficients.cc
  neumark_cable.cc
  trim.cc
  equilibrium.cc
  rail_vehicle.cc
  wind.cc
  turbulence.cc)
add_library(kytoon::models ALIAS kytoon_models)
target_include_directories(kytoon_models PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(kytoon_models PUBLIC Boost::headers fmt::fmt-header-only Eigen3::Eigen Threads::Threads
                      PRIVATE kytoon_warnings)
