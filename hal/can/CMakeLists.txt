# hal/can: the CAN bus layer. Moves raw classical CAN frames; knows nothing of the protocol
# (hal/protocol) above it. excavator_can holds the interface, the in-process virtual bus, the
# scripted bus of trace replays, the fault-injecting decorator and the candump log format, and
# on Linux the SocketCAN backend.
add_library(excavator_can STATIC
  bus_health.cpp
  can_bus.cpp
  candump_log.cpp
  fault_injecting_bus.cpp
  frame_ring.cpp
  id_filter.cpp
  scripted_bus.cpp
  virtual_bus.cpp)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_sources(excavator_can PRIVATE linux/raw_can_socket.cpp linux/socket_can_bus.cpp linux/socket_can_capture.cpp)
endif()
target_include_directories(excavator_can PUBLIC ${PROJECT_SOURCE_DIR})
# VirtualBus locks a std::mutex and waits on a std::condition_variable.
target_link_libraries(excavator_can PUBLIC Threads::Threads)
excavator_target_defaults(excavator_can)
