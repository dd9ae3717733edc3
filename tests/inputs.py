"""Vehicle parameter sets several test modules share (SI units: kg, N/m, N s/m).

Module-level constants: tests pass them into scenarios and never change them.
"""

#: A heavy quarter car (9 t sprung, 1 t unsprung): bounce 1.00 Hz, axle hop 9.29 Hz.
QUARTER_CAR = {
    "sprung_mass": 9000.0,
    "unsprung_mass": 1000.0,
    "suspension_stiffness": 4.0e5,
    "suspension_damping": 1.0e4,
    "tyre_stiffness": 3.0e6,
    "tyre_damping": 0.0,
}

#: A light quarter car (4 t sprung, 0.4 t unsprung) with tyre damping: bounce 1.45 Hz, axle hop 12.3 Hz.
LIGHT_QUARTER_CAR = {
    "sprung_mass": 4000.0,
    "unsprung_mass": 400.0,
    "suspension_stiffness": 4e5,
    "suspension_damping": 1e4,
    "tyre_stiffness": 2e6,
    "tyre_damping": 1e3,
}
