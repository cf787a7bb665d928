# Generic electro-mechanical actuator (EMA): PHM design model (FMECA extended for PHM).
#
# Consolidated from the architecture common to flight-control EMAs (270 VDC supply, PWM inverter,
# brushless PM motor with resolver, reduction gearbox, ball screw, LVDT on the ram). The
# functional model, failure modes, symptoms and effects are in this file; the PHM design
# (sensors, algorithms, maintenance tasks) is in ema-generic-phm.yaml, included below.
#
# FAILURE RATES ARE REPRESENTATIVE VALUES, NOT QUALIFIED DATA. They are per 10^6 operating
# hours and sit at the order of magnitude of published part-class rates (MIL-HDBK-217F and the
# RIAC/Quanterion FMD-2016 / NPRD-2016 compilations for motors, bearings, power semiconductors,
# capacitors, connectors and LVDTs); no single value is quoted from a table. Mode ratios (alpha)
# split a part's rate between its modes. Replace them with programme data before use.
#
# The four failure modes simulated in the reference study (winding short, bearing friction/wear,
# position sensor fault, loss of motor power) carry `simulator` links to the fault targets of
# libs/ema (see `emaphm targets`) and all four fall in the high-risk region of the criticality
# matrix below (severity II, occurrence level C).
#
#   emaphm design check   examples/models/ema-generic.yaml
#   emaphm design analyze examples/models/ema-generic.yaml --analysis criticality
#   emaphm design analyze examples/models/ema-generic.yaml --analysis all --format json -o ema.json

model:
  name: ema-generic
  description: Generic flight-control EMA (single lane), representative rates

include: [ema-generic-phm.yaml]

analysis:
  criticality:
    operating_time_h: 1          # t in Cm = beta * alpha * lambda_p * t (one flight hour)
    reference_time_h: 10000      # T for the Weibull equivalent rate 1e6 * H(T) / T
    occurrence:
      method: rate_limits        # mode rate alpha * lambda_p, failures per 10^6 h
      levels:
        - {name: A, label: Frequent, min: 100}
        - {name: B, label: Reasonably probable, min: 10}
        - {name: C, label: Occasional, min: 1}
        - {name: D, label: Remote, min: 0.1}
        - {name: E, label: Extremely unlikely, min: 0}
    risk_matrix:                 # rows: severity I..IV; columns: levels A..E
      1: [high, high, high, high, medium]
      2: [high, high, high, medium, low]
      3: [high, medium, medium, low, low]
      4: [medium, low, low, low, low]
  reliability: {horizon_h: 50000, steps: 10}
  coverage:
    required_lead_time_h: 100
    critical: {ok: 0.8, warning: 0.4}
    other: {ok: 0.5, warning: 0.2}
  trade:
    budget_cost: 6000
    # false_alarm: the objective loses this much per expected false alarm in the operating time
    # (the sum of the chosen tests' false-alarm probabilities; docs/campaigns.md §5).
    weights: {detection: 1, isolation: 1, coverage: 1, false_alarm: 1}

blocks:
  - {id: ema, name: Electro-mechanical actuator}
  - {id: power_supply, name: 270 VDC supply interface, parent: ema, lru: true}
  - {id: harness, name: Connectors and wiring, parent: ema, lru: true}
  - {id: controller, name: Actuator controller (ECU), parent: ema, lru: true}
  - {id: drive, name: Power drive electronics, parent: ema, lru: true}
  - {id: drive.switches, name: Inverter switches and gate drivers, parent: drive}
  - {id: drive.dc_link, name: DC-link capacitor, parent: drive}
  - {id: drive.current_sensors, name: Phase current sensors, parent: drive}
  - {id: motor, name: Brushless PM motor, parent: ema, lru: true}
  - {id: motor.windings, name: Stator windings and insulation, parent: motor}
  - {id: motor.magnets, name: Rotor magnets, parent: motor}
  - {id: motor.bearings, name: Motor bearings, parent: motor}
  - {id: motor.resolver, name: Motor angle sensor (resolver), parent: motor}
  - {id: motor.thermal_sensor, name: Winding temperature sensor, parent: motor}
  - {id: mechanics, name: Mechanical transmission, parent: ema, lru: true}
  - {id: gearbox, name: Reduction gearbox, parent: mechanics}
  - {id: ballscrew, name: Ball screw and nut, parent: mechanics}
  - {id: seals, name: Rod seals and wiper, parent: mechanics}
  - {id: end_stops, name: Mechanical end stops, parent: mechanics}
  - {id: lvdt, name: Ram position sensor (LVDT), parent: ema, lru: true}

connections:
  - {from: power_supply, to: harness, type: electrical}
  - {from: harness, to: drive, type: electrical}
  - {from: harness, to: motor, type: electrical}
  - {from: harness, to: controller, type: signal}
  - {from: controller, to: drive, type: signal}
  - {from: drive.dc_link, to: drive.switches, type: electrical}
  - {from: drive.switches, to: motor.windings, type: electrical}
  - {from: drive.switches, to: drive.dc_link, type: thermal}
  - {from: drive.current_sensors, to: controller, type: signal}
  - {from: motor.windings, to: motor.magnets, type: mechanical}
  - {from: motor.windings, to: motor.thermal_sensor, type: thermal}
  - {from: motor.windings, to: drive.current_sensors, type: electrical}
  - {from: motor.magnets, to: motor.bearings, type: mechanical}
  - {from: motor.bearings, to: gearbox, type: mechanical}
  - {from: motor.resolver, to: controller, type: signal}
  - {from: motor.thermal_sensor, to: controller, type: signal}
  - {from: gearbox, to: ballscrew, type: mechanical}
  - {from: ballscrew, to: end_stops, type: mechanical}
  - {from: ballscrew, to: lvdt, type: mechanical}
  - {from: seals, to: ballscrew, type: fluid}
  - {from: lvdt, to: harness, type: signal}
  - {from: lvdt, to: controller, type: signal}

failure_modes:
  # --- power supply and harness --------------------------------------------------------------
  - id: power.loss_of_motor_power
    block: power_supply
    description: Loss of motor power (bus contactor open, supply feeder or input filter open)
    severity: 2
    rate: 4.0
    flight_critical: true
    symptoms: [sy.bus_voltage_low]
    simulator: {target: test.supply.connected, kind: gain, severity_range: [0, 0]}
    source: representative (contactor + feeder + filter)
  - id: power.bus_undervoltage
    block: power_supply
    description: Bus sag / brown-out under load, supply regulation degraded
    severity: 3
    rate: 6.0
    symptoms: [sy.bus_voltage_low]
    source: representative
  - id: harness.phase_wire_open
    block: harness
    description: Motor phase wire or crimp open
    severity: 2
    rate: 2.0
    flight_critical: true
    symptoms: [sy.phase_current_loss]
    source: representative (connector pins and crimps)
  - id: harness.connector_intermittent
    block: harness
    description: Intermittent motor connector contact (fretting, vibration)
    severity: 3
    rate: 5.0
    symptoms: [sy.phase_current_loss, sy.phase_current_imbalance]
    source: representative
  - id: harness.position_signal_open
    block: harness
    description: LVDT signal wiring open or shorted
    severity: 2
    rate: 3.0
    flight_critical: true
    symptoms: [sy.position_signal_lost]
    source: representative
  - id: harness.insulation_chafe
    block: harness
    description: Chafed insulation, phase short to structure
    severity: 2
    rate: 1.5
    safety_critical: true
    symptoms: [sy.bus_overcurrent, sy.phase_current_imbalance]
    source: representative
  # --- controller -----------------------------------------------------------------------------
  - id: controller.processing_failure
    block: controller
    description: Processor, memory or clock failure of the actuator controller
    severity: 2
    rate: 10.0
    flight_critical: true
    symptoms: [sy.watchdog_timeout]
    source: representative (digital electronics module)
  - id: controller.adc_drift
    block: controller
    description: ADC reference drift (all analogue measurements scaled)
    severity: 3
    rate: 2.0
    symptoms: [sy.measurement_inconsistent]
    source: representative
  # --- drive electronics ----------------------------------------------------------------------
  - id: drive.switch_open
    block: drive.switches
    description: Power switch open circuit (bond-wire lift-off)
    severity: 2
    rate: 10.0
    mode_ratio: 0.6
    flight_critical: true
    symptoms: [sy.phase_current_loss]
    source: representative (power semiconductor module)
  - id: drive.switch_short
    block: drive.switches
    description: Power switch short circuit (shoot-through, gate oxide breakdown)
    severity: 2
    rate: 10.0
    mode_ratio: 0.4
    safety_critical: true
    symptoms: [sy.switch_desaturation, sy.bus_overcurrent]
    source: representative (power semiconductor module)
  - id: drive.gate_driver_fault
    block: drive.switches
    description: Gate driver supply or isolator failure (one leg not switching)
    severity: 2
    rate: 3.0
    flight_critical: true
    symptoms: [sy.phase_current_loss]
    source: representative
  - id: drive.power_stage_overheating
    block: drive.switches
    description: Loss of heat sinking (thermal interface degradation)
    severity: 3
    weibull: {shape: 2.0, scale_h: 60000}
    causes: [drive.switch_short]
    symptoms: [sy.power_stage_temperature_high]
    source: representative wear-out
  - id: drive.dc_link_degradation
    block: drive.dc_link
    description: DC-link capacitor ESR rise and capacitance loss (electrolyte loss / film self-healing)
    severity: 3
    weibull: {shape: 3.0, scale_h: 60000}
    causes: [drive.switch_short]
    symptoms: [sy.bus_voltage_ripple]
    source: representative wear-out (capacitor life models)
  - id: drive.current_sensor_offset
    block: drive.current_sensors
    description: Phase current sensor offset or gain error
    severity: 3
    rate: 3.0
    symptoms: [sy.phase_current_offset, ef.torque_ripple]
    simulator: {target: test.sensor.phase_a_current, kind: bias, severity_range: [0.5, 5.0]}
    source: representative (Hall-effect current sensor)
  # --- motor ----------------------------------------------------------------------------------
  - id: motor.winding_short
    block: motor.windings
    description: Inter-turn short in one phase winding
    severity: 2
    rate: 20.0
    mode_ratio: 0.3
    flight_critical: true
    symptoms: [sy.phase_current_imbalance, sy.winding_temperature_high, ef.torque_ripple]
    simulator: {target: test.motor.phase_a.turns_fraction, kind: gain, severity_range: [0.7, 0.98]}
    source: representative (motor rate 20 per 1e6 h, 30% insulation/short modes)
  - id: motor.winding_open
    block: motor.windings
    description: Open phase winding (lead break)
    severity: 2
    rate: 20.0
    mode_ratio: 0.05
    flight_critical: true
    symptoms: [sy.phase_current_loss]
    source: representative
  - id: motor.insulation_aging
    block: motor.windings
    description: Thermal aging of the winding insulation (precursor of the turn short)
    severity: 3
    weibull: {shape: 2.5, scale_h: 80000}
    causes: [motor.winding_short]
    symptoms: [sy.insulation_resistance_low]
    source: representative wear-out (Arrhenius thermal life)
  - id: motor.demagnetization
    block: motor.magnets
    description: Partial demagnetization of the rotor magnets (over-temperature, fault currents)
    severity: 3
    rate: 20.0
    mode_ratio: 0.05
    symptoms: [sy.back_emf_reduced]
    simulator: {target: test.motor.flux_fraction, kind: gain, severity_range: [0.8, 0.97]}
    source: representative
  - id: motor.bearing_lubricant_loss
    block: motor.bearings
    description: Bearing grease dry-out / loss
    severity: 3
    weibull: {shape: 2.0, scale_h: 40000}
    causes: [motor.bearing_wear]
    symptoms: [sy.bearing_vibration]
    source: representative wear-out
  - id: motor.bearing_wear
    block: motor.bearings
    description: Bearing wear and friction increase
    severity: 2
    rate: 15.0
    mode_ratio: 0.6
    flight_critical: true
    causes: [motor.bearing_seizure]
    symptoms: [sy.friction_torque_increase, sy.bearing_vibration]
    simulator: {target: test.bearing.friction, kind: offset, severity_range: [0.02, 0.3]}
    source: representative (ball bearing pair)
  - id: motor.bearing_seizure
    block: motor.bearings
    description: Bearing seizure (motor jam)
    severity: 1
    rate: 15.0
    mode_ratio: 0.03
    safety_critical: true
    flight_critical: true
    symptoms: [ef.actuator_jam]
    source: representative
  - id: motor.resolver_fault
    block: motor.resolver
    description: Resolver winding or excitation fault (angle error)
    severity: 2
    rate: 4.0
    flight_critical: true
    symptoms: [sy.angle_discrepancy, ef.torque_ripple]
    simulator: {target: test.sensor.motor_angle, kind: bias, severity_range: [0.05, 0.5]}
    source: representative
  - id: motor.temperature_sensor_fault
    block: motor.thermal_sensor
    description: Winding temperature sensor drift or open
    severity: 4
    rate: 3.0
    symptoms: [sy.temperature_implausible]
    simulator: {target: test.sensor.winding_temperature, kind: bias, severity_range: [-40, 40]}
    source: representative (RTD / thermocouple)
  # --- mechanical transmission ----------------------------------------------------------------
  - id: gearbox.tooth_wear
    block: gearbox
    description: Gear tooth surface wear (pitting, scuffing)
    severity: 3
    weibull: {shape: 2.5, scale_h: 60000}
    causes: [gearbox.tooth_breakage]
    symptoms: [sy.gear_vibration, sy.backlash_increase]
    source: representative wear-out
  - id: gearbox.tooth_breakage
    block: gearbox
    description: Gear tooth crack and breakage (load path lost or jammed)
    severity: 1
    rate: 0.3
    safety_critical: true
    flight_critical: true
    symptoms: [ef.load_path_lost]
    source: representative
  - id: ballscrew.lubrication_loss
    block: ballscrew
    description: Loss or degradation of ball-screw lubricant
    severity: 3
    weibull: {shape: 2.0, scale_h: 30000}
    causes: [ballscrew.track_wear, ballscrew.spalling]
    symptoms: [sy.screw_efficiency_loss]
    source: representative wear-out
  - id: ballscrew.track_wear
    block: ballscrew
    description: Ball and track wear (preload loss, backlash)
    severity: 3
    rate: 5.0
    causes: [ballscrew.backlash_excessive]
    symptoms: [sy.screw_efficiency_loss, sy.screw_vibration]
    simulator: {target: test.screw.backlash, kind: offset, severity_range: [1.0e-4, 1.0e-3]}
    source: representative
  - id: ballscrew.spalling
    block: ballscrew
    description: Rolling-contact fatigue spalling of the tracks
    severity: 2
    rate: 2.0
    flight_critical: true
    causes: [ballscrew.jam]
    symptoms: [sy.screw_vibration, sy.friction_torque_increase]
    source: representative
  - id: ballscrew.backlash_excessive
    block: ballscrew
    description: Excessive backlash (limit cycling, loss of surface stiffness)
    severity: 3
    rate: 1.0
    symptoms: [sy.backlash_increase]
    source: representative
  - id: ballscrew.ball_return_failure
    block: ballscrew
    description: Ball recirculation (return tube) damage
    severity: 2
    rate: 0.5
    causes: [ballscrew.jam]
    symptoms: [sy.screw_vibration]
    source: representative
  - id: ballscrew.jam
    block: ballscrew
    description: Ball screw jam
    severity: 1
    rate: 0.2
    safety_critical: true
    flight_critical: true
    symptoms: [ef.actuator_jam]
    simulator: {target: test.screw.jam_force, kind: offset, severity_range: [5000, 50000]}
    source: representative
  - id: seals.seal_wear
    block: seals
    description: Rod seal and wiper wear (contamination ingress, lubricant loss)
    severity: 4
    rate: 8.0
    causes: [ballscrew.lubrication_loss]
    symptoms: [sy.contamination_ingress]
    source: representative
  - id: end_stops.damage
    block: end_stops
    description: End-stop damage after an over-travel impact
    severity: 3
    rate: 1.0
    symptoms: [sy.overtravel]
    source: representative
  # --- ram position sensor --------------------------------------------------------------------
  - id: lvdt.bias
    block: lvdt
    description: LVDT offset / null shift (core or electronics drift)
    severity: 2
    rate: 10.0
    mode_ratio: 0.5
    flight_critical: true
    symptoms: [sy.position_discrepancy]
    simulator: {target: test.sensor.ram_position, kind: bias, severity_range: [5.0e-4, 5.0e-3]}
    source: representative (LVDT)
  - id: lvdt.coil_open
    block: lvdt
    description: LVDT secondary coil open (signal invalid)
    severity: 2
    rate: 10.0
    mode_ratio: 0.3
    flight_critical: true
    symptoms: [sy.position_signal_lost]
    simulator: {target: test.sensor.ram_position, kind: stuck, severity_range: [0, 0]}
    source: representative (LVDT)
  - id: lvdt.noise
    block: lvdt
    description: LVDT signal noise (shield or demodulator degradation)
    severity: 3
    rate: 10.0
    mode_ratio: 0.2
    symptoms: [sy.position_noise]
    simulator: {target: test.sensor.ram_position, kind: noise, severity_range: [1.0e-4, 1.0e-3]}
    source: representative (LVDT)

symptoms:
  - {id: sy.bus_voltage_low, block: drive, description: DC bus voltage at the drive below limit,
     leads_to: [ef.motor_torque_reduced]}
  - {id: sy.bus_overcurrent, block: drive, description: DC bus over-current trip,
     leads_to: [ef.loss_of_drive]}
  - {id: sy.bus_voltage_ripple, block: drive.dc_link, description: Increased DC-link voltage ripple}
  - {id: sy.switch_desaturation, block: drive.switches, description: Gate-driver desaturation detection,
     leads_to: [ef.loss_of_drive]}
  - {id: sy.power_stage_temperature_high, block: drive.switches, description: Heat-sink temperature above model}
  - {id: sy.phase_current_loss, block: motor.windings, description: One phase current stays at zero,
     leads_to: [ef.motor_torque_reduced, ef.torque_ripple]}
  - {id: sy.phase_current_imbalance, block: motor.windings, description: Unbalanced phase currents (negative sequence),
     leads_to: [ef.torque_ripple]}
  - {id: sy.phase_current_offset, block: drive.current_sensors, description: Phase currents do not sum to zero}
  - {id: sy.winding_temperature_high, block: motor.windings, description: Winding temperature above thermal model}
  - {id: sy.insulation_resistance_low, block: motor.windings, description: Winding-to-frame insulation resistance decreasing}
  - {id: sy.back_emf_reduced, block: motor.magnets, description: Back-EMF constant below nominal,
     leads_to: [ef.motor_torque_reduced]}
  - {id: sy.friction_torque_increase, block: motor.bearings, description: Friction torque above nominal,
     leads_to: [ef.rate_reduced]}
  - {id: sy.bearing_vibration, block: motor.bearings, description: Bearing defect frequencies in vibration}
  - {id: sy.angle_discrepancy, block: motor.resolver, description: Motor angle inconsistent with ram position}
  - {id: sy.temperature_implausible, block: motor.thermal_sensor, description: Temperature reading inconsistent with thermal model}
  - {id: sy.watchdog_timeout, block: controller, description: Watchdog / CRC / memory test failure,
     leads_to: [ef.loss_of_drive]}
  - {id: sy.measurement_inconsistent, block: controller, description: Redundant measurements disagree after scaling}
  - {id: sy.gear_vibration, block: gearbox, description: Gear-mesh sidebands in vibration}
  - {id: sy.backlash_increase, block: mechanics, description: Lost motion between motor angle and ram position,
     leads_to: [ef.position_tracking_error]}
  - {id: sy.screw_efficiency_loss, block: ballscrew, description: Motor current per unit load above nominal,
     leads_to: [ef.rate_reduced]}
  - {id: sy.screw_vibration, block: ballscrew, description: Ball-pass frequencies in vibration}
  - {id: sy.contamination_ingress, block: seals, description: Dirt or moisture inside the screw housing}
  - {id: sy.overtravel, block: end_stops, description: Ram position beyond the electrical stroke}
  - {id: sy.position_discrepancy, block: lvdt, description: LVDT position inconsistent with motor angle,
     leads_to: [ef.surface_mispositioned]}
  - {id: sy.position_signal_lost, block: lvdt, description: LVDT secondary sum out of range}
  - {id: sy.position_noise, block: lvdt, description: Position signal noise above specification,
     leads_to: [ef.position_tracking_error]}

effects:
  - {id: ef.torque_ripple, block: motor, level: local, description: Torque ripple at the motor shaft,
     leads_to: [ef.position_tracking_error]}
  - {id: ef.motor_torque_reduced, block: motor, level: local, description: Available motor torque reduced,
     leads_to: [ef.rate_reduced]}
  - {id: ef.loss_of_drive, block: drive, level: next_higher, description: Inverter disabled (protection trip),
     leads_to: [ef.loss_of_actuation]}
  - {id: ef.rate_reduced, block: ema, level: next_higher, description: Maximum surface rate reduced,
     leads_to: [ef.position_tracking_error]}
  - {id: ef.position_tracking_error, block: ema, level: next_higher, description: Ram position error above limit}
  - {id: ef.surface_mispositioned, block: ema, level: end, description: Surface held at a wrong position}
  - {id: ef.loss_of_actuation, block: ema, level: end, description: Actuator cannot move the surface (free or damped)}
  - {id: ef.actuator_jam, block: ema, level: end, description: Surface jammed,
     leads_to: [ef.position_tracking_error]}
  - {id: ef.load_path_lost, block: ema, level: end, description: Surface disconnected from the actuator,
     leads_to: [ef.position_tracking_error]}
