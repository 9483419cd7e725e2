"""The standard atmosphere against the printed tables of the U.S. Standard Atmosphere, 1976 (NOAA, NASA,
USAF; Table I, geopotential altitudes: temperature, pressure, density, speed of sound), and the airspeed
conversions against their definitions."""

from __future__ import annotations

import numpy as np
import pytest

from wingrs.aero.atmosphere import (
    A0,
    FOOT,
    RHO0,
    density_altitude,
    equivalent_airspeed,
    isa,
    mach_number,
    true_airspeed,
)
from wingrs.errors import InputError

# altitude (m), T (K), p (Pa), rho (kg/m^3), a (m/s, as printed: the tolerance is half its last digit)
TABLE = [
    (0.0, 288.150, 101325.0, 1.225000, "340.294"),
    (11000.0, 216.650, 22632.06, 0.3639176, "295.07"),
    (20000.0, 216.650, 5474.889, 0.08803480, "295.07"),
    (32000.0, 228.650, 868.0187, 0.01322500, "303.13"),
    (47000.0, 270.650, 110.9063, 0.001427530, "329.80"),
    (-5000.0, 320.650, 177687.0, 1.930467, "358.97"),
]


@pytest.mark.parametrize("h, T, p, rho, a", TABLE)
def test_the_printed_1976_table(h, T, p, rho, a):
    air = isa(h)
    assert air.temperature[0] == pytest.approx(T, abs=5e-4)
    assert air.pressure[0] == pytest.approx(p, rel=5e-6)  # the printed digits and R* / M0 = 287.05287 J/(kg K)
    assert air.density[0] == pytest.approx(rho, rel=5e-6)
    half = 0.5 * 10.0 ** -len(a.split(".")[1])
    assert air.speed_of_sound[0] == pytest.approx(float(a), abs=half)


def test_sea_level_constants_and_conversions():
    assert RHO0 == pytest.approx(1.225, rel=1e-7) and A0 == pytest.approx(340.294, abs=5e-4)
    h = np.array([0.0, 3000.0, 10000.0])
    sigma = isa(h).density / RHO0
    eas = equivalent_airspeed([100.0, 100.0, 100.0], h)
    np.testing.assert_allclose(eas, 100.0 * np.sqrt(sigma), rtol=1e-15)
    np.testing.assert_allclose(true_airspeed(eas, h), 100.0, rtol=1e-14)
    np.testing.assert_allclose(equivalent_airspeed(50.0, density=0.6), 50.0 * np.sqrt(0.6 / RHO0), rtol=1e-15)
    np.testing.assert_allclose(mach_number(295.070, 11000.0), 1.0, rtol=2e-6)
    assert density_altitude(float(isa(7777.0).density[0])) == pytest.approx(7777.0, abs=1e-6)
    assert isa(36089.0 * FOOT).temperature[0] == pytest.approx(216.65, abs=1e-3)  # the tropopause in feet
    assert isa(11019.0, geometric=True).altitude[0] == pytest.approx(11000.0, abs=0.1)


@pytest.mark.parametrize("call, match", [
    (lambda: isa(90000.0), "outside the standard atmosphere"),
    (lambda: isa(float("nan")), "non-finite"),
    (lambda: equivalent_airspeed(10.0), "exactly one of"),
    (lambda: true_airspeed(10.0, density=-1.0), "`density` must be > 0"),
    (lambda: density_altitude(5.0), "outside the standard atmosphere"),
])
def test_bad_input(call, match):
    with pytest.raises(InputError, match=match):
        call()
