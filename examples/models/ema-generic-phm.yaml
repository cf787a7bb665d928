# PHM design of the generic EMA: sensors, BIT / diagnostic / prognostic algorithms and
# maintenance tasks. Included by ema-generic.yaml (ids refer to its failure modes, symptoms,
# effects and blocks).
#
# `baseline: true` marks what every EMA of this class already has for control and protection
# (position loop on the LVDT, commutation on the resolver, current loop on the phase current
# sensors, bus-voltage monitoring, gate-driver and processor BIT). Everything else is a choice
# for the trade study; costs are representative unit costs (sensors: hardware + integration;
# algorithms: development and qualification spread over the fleet), in one currency unit.
# Sensor failure rates are representative values per 10^6 h.

sensors:
  - {id: se.lvdt, name: LVDT ram position, block: lvdt, baseline: true, cost: 2500, weight_kg: 0.30,
     rate: 10, observes: [ef.position_tracking_error, sy.overtravel]}
  - {id: se.resolver, name: Resolver motor angle, block: motor.resolver, baseline: true, cost: 1500,
     weight_kg: 0.20, rate: 4, observes: [ef.rate_reduced]}
  - {id: se.phase_currents, name: Phase current sensors (3), block: drive.current_sensors,
     baseline: true, cost: 600, weight_kg: 0.10, rate: 6,
     observes: [sy.phase_current_loss, sy.phase_current_imbalance]}
  - {id: se.bus_voltage, name: DC bus voltage, block: drive, baseline: true, cost: 100,
     weight_kg: 0.02, rate: 1, observes: [sy.bus_voltage_low]}
  - {id: se.drive_temperature, name: Heat-sink thermistor, block: drive, baseline: true, cost: 50,
     weight_kg: 0.01, rate: 1, observes: [sy.power_stage_temperature_high]}
  - {id: se.bus_current, name: DC bus current (shunt), block: drive, cost: 400, weight_kg: 0.05,
     rate: 2, observes: [sy.bus_overcurrent]}
  - {id: se.winding_temperature, name: Winding RTD, block: motor.thermal_sensor, cost: 300,
     weight_kg: 0.01, rate: 3, observes: [sy.winding_temperature_high]}
  - {id: se.accelerometer, name: Housing accelerometer, block: mechanics, cost: 1800,
     weight_kg: 0.08, rate: 5, observes: [sy.bearing_vibration, sy.gear_vibration, sy.screw_vibration]}

algorithms:
  # --- BIT (baseline protection and monitoring) ----------------------------------------------
  - {id: bit.lvdt_sum, name: LVDT secondary-sum check, type: bit, baseline: true,
     sensors: [se.lvdt], detects: [sy.position_signal_lost],
     detection_probability: 0.99, false_alarm_probability: 0.001}
  - {id: bit.current_sum, name: Phase-current sum check, type: bit, baseline: true,
     sensors: [se.phase_currents], detects: [sy.phase_current_offset],
     detection_probability: 0.95, false_alarm_probability: 0.002}
  - {id: bit.desaturation, name: Gate-driver desaturation protection, type: bit, baseline: true,
     detects: [sy.switch_desaturation], detection_probability: 0.99, false_alarm_probability: 0.001}
  - {id: bit.processor, name: "Watchdog, CRC and RAM tests", type: bit, baseline: true,
     detects: [sy.watchdog_timeout], detection_probability: 0.98, false_alarm_probability: 0.0005}
  - {id: bit.tracking_monitor, name: Position tracking monitor, type: bit, baseline: true,
     sensors: [se.lvdt], detects: [ef.position_tracking_error],
     detection_probability: 0.95, false_alarm_probability: 0.005}
  # --- diagnostics (candidates) --------------------------------------------------------------
  - {id: diag.position_crosscheck, name: LVDT vs resolver-derived position, type: diagnostic,
     sensors: [se.lvdt, se.resolver], detects: [sy.position_discrepancy, sy.angle_discrepancy],
     detection_probability: 0.95, false_alarm_probability: 0.005, cost: 600}
  - {id: diag.winding_estimator, name: Model-based phase turns-fraction estimator, type: diagnostic,
     sensors: [se.phase_currents, se.resolver, se.bus_voltage],
     detects: [sy.phase_current_imbalance, sy.back_emf_reduced, sy.measurement_inconsistent],
     detection_probability: 0.9, false_alarm_probability: 0.01, cost: 1200}
  - {id: diag.temperature_plausibility, name: Winding temperature vs thermal model, type: diagnostic,
     sensors: [se.winding_temperature, se.phase_currents], detects: [sy.temperature_implausible],
     detection_probability: 0.9, false_alarm_probability: 0.01, cost: 300}
  - {id: diag.noise_monitor, name: Position-noise spectral monitor, type: diagnostic,
     sensors: [se.lvdt], detects: [sy.position_noise],
     detection_probability: 0.9, false_alarm_probability: 0.01, cost: 400}
  # --- prognostics (candidates) --------------------------------------------------------------
  - {id: prog.friction_trend, name: Model-based friction / efficiency trend, type: prognostic,
     sensors: [se.phase_currents, se.resolver, se.lvdt],
     detects: [sy.friction_torque_increase, sy.screw_efficiency_loss],
     detection_probability: 0.85, false_alarm_probability: 0.01, lead_time_h: 300, cost: 1500}
  - {id: prog.insulation_trend, name: Insulation resistance trend at power-up, type: prognostic,
     sensors: [se.bus_current, se.bus_voltage], detects: [sy.insulation_resistance_low],
     detection_probability: 0.8, false_alarm_probability: 0.01, lead_time_h: 500, cost: 800}
  - {id: prog.thermal_trend, name: Winding thermal-resistance trend, type: prognostic,
     sensors: [se.winding_temperature, se.phase_currents], detects: [sy.winding_temperature_high],
     detection_probability: 0.7, false_alarm_probability: 0.02, lead_time_h: 80, cost: 600}
  - {id: prog.vibration_trend, name: Bearing / gear / screw vibration trend, type: prognostic,
     sensors: [se.accelerometer], detects: [sy.bearing_vibration, sy.gear_vibration, sy.screw_vibration],
     detection_probability: 0.8, false_alarm_probability: 0.02, lead_time_h: 400, cost: 1000}
  - {id: prog.dc_link_esr, name: DC-link ESR / capacitance estimation, type: prognostic,
     sensors: [se.bus_voltage, se.bus_current], detects: [sy.bus_voltage_ripple],
     detection_probability: 0.85, false_alarm_probability: 0.01, lead_time_h: 1000, cost: 500}
  - {id: prog.heatsink_trend, name: Power-stage thermal-impedance trend, type: prognostic,
     sensors: [se.drive_temperature, se.phase_currents], detects: [sy.power_stage_temperature_high],
     detection_probability: 0.75, false_alarm_probability: 0.02, lead_time_h: 200, cost: 400}
  - {id: prog.backlash_trend, name: Lost-motion trend (motor angle vs ram), type: prognostic,
     sensors: [se.lvdt, se.resolver], detects: [sy.backlash_increase],
     detection_probability: 0.8, false_alarm_probability: 0.01, lead_time_h: 500, cost: 500}

maintenance:
  - {id: mt.replace_motor, description: Replace the motor LRU, lrus: [motor], duration_h: 3, cost: 15000}
  - {id: mt.replace_drive, description: Replace the drive electronics LRU, lrus: [drive], duration_h: 1.5, cost: 8000}
  - {id: mt.replace_controller, description: Replace the controller, lrus: [controller], duration_h: 1, cost: 12000}
  - {id: mt.replace_lvdt, description: Replace and rig the LVDT, lrus: [lvdt], duration_h: 1.5, cost: 2500}
  - {id: mt.repair_harness, description: Repair or replace harness and connectors, lrus: [harness], duration_h: 2, cost: 1500}
  - {id: mt.replace_supply, description: Replace the supply interface, lrus: [power_supply], duration_h: 1, cost: 3000}
  - {id: mt.replace_mechanics, description: Replace the mechanical transmission (actuator overhaul), lrus: [mechanics], duration_h: 5, cost: 40000}
  - {id: mt.relubricate, description: Re-lubricate the ball screw and motor bearings, addresses: [ballscrew.lubrication_loss, motor.bearing_lubricant_loss], duration_h: 1, cost: 200}
  - {id: mt.replace_seals, description: Replace rod seals and wiper, addresses: [seals.seal_wear], duration_h: 1, cost: 400}
