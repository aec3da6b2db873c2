find_package(benchmark REQUIRED)
find_package(fmt REQUIRED)
# benchmark targets are added by each component

add_executable(bench_estimator estimator_bench.cpp)
target_link_libraries(bench_estimator PRIVATE gimbal::estimator benchmark::benchmark gimbal::warnings)

add_executable(bench_plant plant_bench.cpp)
target_link_libraries(bench_plant PRIVATE gimbal::plant benchmark::benchmark gimbal::warnings)

# control: one Stabilizer::step()
add_executable(bench_control control_bench.cpp)
target_link_libraries(bench_control PRIVATE benchmark::benchmark gimbal::control gimbal::warnings)

add_executable(bench_closed_loop closed_loop_bench.cpp)
target_link_libraries(bench_closed_loop PRIVATE gimbal::closed_loop benchmark::benchmark gimbal::warnings)
add_executable(bench_dtg dtg_bench.cpp)
target_link_libraries(bench_dtg PRIVATE gimbal::driver_dtg benchmark::benchmark gimbal::warnings)
add_executable(bench_can can_bench.cpp)
target_link_libraries(bench_can PRIVATE gimbal::driver_can benchmark::benchmark gimbal::warnings)
add_executable(bench_encoder encoder_bench.cpp)
target_link_libraries(bench_encoder PRIVATE gimbal::driver_encoder benchmark::benchmark gimbal::warnings)
add_executable(bench_fusion fusion_bench.cpp)
target_link_libraries(bench_fusion PRIVATE gimbal::fw_estimation benchmark::benchmark gimbal::warnings)
# firmware: the tasks' execution times on the running firmware (lock-step, SimBoard)
add_executable(bench_firmware firmware_tasks_bench.cpp)
target_link_libraries(bench_firmware PRIVATE gimbal::lockstep gimbal::fw_app benchmark::benchmark gimbal::warnings)
# tools/replay: gimbal-replay on a 10-minute capture (issue 5: under 5 s), in memory and streaming
# (a 1-hour capture file too, with GIMBAL_REPLAY_BENCH_CAPTURE)
add_executable(bench_replay replay_bench.cpp)
target_link_libraries(bench_replay PRIVATE gimbal::replay gimbal::lockstep gimbal::capture_recorder
  gimbal::fw_config benchmark::benchmark gimbal::warnings)
# tools/tune: identification and fit of a 60-s tuning record (under 1 s)
add_executable(bench_tune tune_bench.cpp)
target_link_libraries(bench_tune PRIVATE gimbal::tune gimbal::tune_app gimbal::driver_can fmt::fmt Eigen3::Eigen
  benchmark::benchmark gimbal::warnings)
