add_library(kytoon_linear
  quadratic_eigen.cc
  real_schur6.cc
  axis_model.cc
  sweep.cc
  mode_tracking.cc
  mode_names.cc
  stability_events.cc
  stability_margins.cc
  complex_modes.cc
  frequency_response.cc
  component_synthesis.cc
  spectral.cc
  gust_response.cc)
add_library(kytoon::linear ALIAS kytoon_linear)
target_link_libraries(kytoon_linear PUBLIC kytoon::models Eigen3::Eigen PRIVATE kytoon_warnings)
