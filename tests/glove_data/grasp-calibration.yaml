# Grasp-state thresholds for the simulated Carbonhand (SI units).
closed_tension_n: 2.0
closed_voltage_v: 0.8
holding_force_n: 1.0
hysteresis: 0.2
