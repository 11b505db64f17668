# The hardware abstraction layer: the bus protocol (generated from excavator.dbc) and the CAN
# bus backends (SocketCAN, in-process virtual bus). The firmware sees only interfaces.
add_subdirectory(protocol)
add_subdirectory(can)
