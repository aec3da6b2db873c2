# platform/sim/ins: the INS node's frames and its own faults (stale time tags, frozen counter),
# read back by the gimbal's CAN receiver.
gimbal_add_test(sim_ins_node_test SOURCES sim_ins_node_test.cpp
  LIBS gimbal::sim_ins gimbal::sim_can gimbal::driver_can)
