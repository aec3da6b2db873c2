# gimbal-tune: a new gimbal's bring-up from a tuning run's capture (docs/tuning.md):
#   identify  the plant, the loop and its margins from the GMB_TuneSample frames, with plots
#   design    PI gains, inertia and notches for a target, as a config overlay
#   report    the stabilization accuracy against a specification
# The math is tools/tune's; this folder reads captures and configs and writes JSON and PNG.
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(gimbal_tune_app tune_capture.cpp identify.cpp identify_json.cpp design_command.cpp
  report_command.cpp)
add_library(gimbal::tune_app ALIAS gimbal_tune_app)
target_include_directories(gimbal_tune_app PUBLIC .)
target_link_libraries(gimbal_tune_app
  PUBLIC gimbal::tune nlohmann_json::nlohmann_json
  PRIVATE gimbal::capture gimbal::driver_can gimbal::config fmt::fmt gimbal::warnings)
add_executable(gimbal-tune main.cpp)
target_link_libraries(gimbal-tune PRIVATE gimbal::tune_app gimbal::fw_config gimbal::platform_cli
  gimbal::driver_can gimbal::control
  gimbal::platform_process CLI11::CLI11 fmt::fmt gimbal::warnings)
target_compile_definitions(gimbal-tune PRIVATE
  GIMBAL_TUNE_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/plot_tune.py")
