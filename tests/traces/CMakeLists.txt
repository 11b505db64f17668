# Golden traces (docs/TRACES.md): digs recorded once over vcan by tools/traces-regenerate, each
# replayed into the controller and into the plant with `excavator-trace replay`, in virtual
# time on an in-memory bus: no sandbox, about a second each. A replay that differs fails.
# Each: trace, scenario, and per node what is expected (replay_golden.py's cases): `equal`,
# every frame bit for bit; `status-counts`, a third node's frames on the bus make the plant's
# status counters depend on how it drained them (docs/TRACES.md); `realtime`, the plant's
# sensor frames bit for bit and the controller's share reported.
set(golden_traces
  "lockstep-homogeneous homogeneous equal equal"
  "lockstep-bilayered bilayered equal equal"
  "lockstep-free free equal equal"
  "lockstep-bilayered-bad-frames bilayered equal status-counts"
  "realtime-homogeneous homogeneous realtime realtime")
set(replay_golden /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/replay_golden.py" --tool $<TARGET_FILE:excavator-trace>)
foreach(entry IN LISTS golden_traces)
  separate_arguments(entry)
  list(GET entry 0 trace)
  list(GET entry 1 scenario)
  list(GET entry 2 controller_case)
  list(GET entry 3 plant_case)
  foreach(node controller plant)
    add_test(NAME trace_replay_${trace}_into_${node}
      COMMAND ${replay_golden} --work "${CMAKE_CURRENT_BINARY_DIR}/${trace}-${node}"
              ${${node}_case} "${CMAKE_CURRENT_SOURCE_DIR}/${trace}.log.xz" ${node} ${scenario})
  endforeach()
endforeach()

# The tests can fail: a changed gain (a --config overlay) makes the controller's replay differ,
# with the first difference named and decoded.
add_test(NAME trace_replay_with_changed_gain_differs
  COMMAND ${replay_golden} --work "${CMAKE_CURRENT_BINARY_DIR}/changed-gain"
          changed-gain "${CMAKE_CURRENT_SOURCE_DIR}/lockstep-homogeneous.log.xz"
          "${CMAKE_CURRENT_SOURCE_DIR}/changed_gain.toml")
# Bad input: a malformed line (file, line, column), a log without the other node, a log whose
# mode cannot be told; exit 2 and nothing replayed.
add_test(NAME trace_replay_refuses_bad_input
  COMMAND ${replay_golden} --work "${CMAKE_CURRENT_BINARY_DIR}/bad-input"
          bad-input "${CMAKE_CURRENT_SOURCE_DIR}/lockstep-homogeneous.log.xz")

get_property(trace_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${trace_tests} PROPERTIES LABELS trace TIMEOUT 120)
