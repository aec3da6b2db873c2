find_package(benchmark REQUIRED)
# benchmark targets are added by each component

add_executable(bench_estimator estimator_bench.cpp)
target_link_libraries(bench_estimator PRIVATE gimbal_estimator benchmark::benchmark gimbal_warnings)

add_executable(bench_plant plant_bench.cpp)
target_link_libraries(bench_plant PRIVATE gimbal_plant benchmark::benchmark gimbal_warnings)

# control: one Stabilizer::step()
add_executable(bench_control control_bench.cpp)
target_link_libraries(bench_control PRIVATE benchmark::benchmark gimbal_control gimbal_warnings)

add_executable(bench_closed_loop closed_loop_bench.cpp)
target_link_libraries(bench_closed_loop PRIVATE gimbal_closed_loop benchmark::benchmark gimbal_warnings)
add_executable(bench_dtg dtg_bench.cpp)
target_link_libraries(bench_dtg PRIVATE gimbal_driver_dtg benchmark::benchmark gimbal_warnings)
add_executable(bench_can can_bench.cpp)
target_link_libraries(bench_can PRIVATE gimbal_driver_can benchmark::benchmark gimbal_warnings)
add_executable(bench_encoder encoder_bench.cpp)
target_link_libraries(bench_encoder PRIVATE gimbal_driver_encoder benchmark::benchmark gimbal_warnings)
add_executable(bench_fusion fusion_bench.cpp)
target_link_libraries(bench_fusion PRIVATE gimbal_fw_estimation benchmark::benchmark gimbal_warnings)
# firmware: the tasks' execution times on the running firmware (lock-step, SimBoard)
add_executable(bench_firmware firmware_tasks_bench.cpp)
target_link_libraries(bench_firmware PRIVATE gimbal_lockstep gimbal_fw_app benchmark::benchmark gimbal_warnings)
# tools/replay: gimbal-replay on a 10-minute capture (issue 5: under 5 s)
add_executable(bench_replay replay_bench.cpp)
target_link_libraries(bench_replay PRIVATE gimbal_replay gimbal_lockstep gimbal_capture_recorder
  gimbal_fw_config benchmark::benchmark gimbal_warnings)
