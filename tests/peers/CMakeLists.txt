# Built only with UAVPLAN_WITH_PEERS.
uavplan_add_test(uavplan_peers_tests peers_test.cpp)
target_link_libraries(uavplan_peers_tests PRIVATE uavplan::peers)
