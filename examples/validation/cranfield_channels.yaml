# Channel map of the Cranfield linear-actuator fault data set (trapezoidal profile CSV files:
# set_point, position_error, current, profile, load, run, fault_type, group, time). The same map
# is bundled in libs/io/src/cranfield_import.cc; pass another with --channel-map to import a
# recording whose columns are named differently. Every value becomes SI (m, A, N, s).
# Grouping columns (run, group, fault_type) are read by the importer itself.
channel_map:
  time: {column: time, unit: s}
  channels:
    cmd.position: {column: set_point, unit: mm}
    test.sensor.ram_position:              # measured position = set_point - position_error
      combine: {set_point: 1.0, position_error: -1.0}
      unit: mm
    test.control.position_error: {column: position_error, unit: mm}
    test.sensor.bus_current: {column: current, unit: A}   # Hall-effect drive current
    cmd.load: {column: load, unit: kgf}                   # external load commanded to the load EMA
