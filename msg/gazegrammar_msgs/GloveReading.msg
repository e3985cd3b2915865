# The glove's sensors.
std_msgs/Header header
# The session clock's exact seconds (the header's stamp is this to the nanosecond).
float64 time_s
# Tendon tension, newtons.
float64 tendon_tension_n
# Motor voltage, volts.
float64 motor_voltage_v
# Fingertip forces, newtons: thumb, middle, ring.
float64[3] fingertip_force_n
