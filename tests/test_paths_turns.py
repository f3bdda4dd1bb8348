"""The turn of a word's arc, ``delta mod 2 pi``, without ``fmod`` where it need not.

:func:`~motioncone.planning.paths.mod_two_pi` must be NumPy's ``np.mod(x, 2 pi)`` bit for
bit (the shortest paths, their lengths and the plans depend on it): on random values of
every scale, on the neighbours of each multiple of 2 pi, on signed zeros, infinities and
NaN; and ``[0, 2 pi)`` with ``x - r`` a multiple of 2 pi (60-digit mpmath reference).
"""

import mpmath
import numpy as np
import pytest

from motioncone.planning.paths import TWO_PI, mod_two_pi


def _bits(a):
    return np.asarray(a, float).view(np.int64)


@pytest.mark.parametrize("scale", [1e-300, 1e-9, 0.5, 3.0, 6.3, 12.5, 12.6, 13.0, 40.0, 1e9])
def test_random_values_are_numpys_mod_bit_for_bit(scale):
    rng = np.random.default_rng(int(scale * 1e3) % 2**32)
    x = rng.uniform(-scale, scale, 20_000)
    np.testing.assert_array_equal(_bits(mod_two_pi(x)), _bits(np.mod(x, TWO_PI)))


def test_neighbours_of_whole_turns_and_special_values_are_numpys_mod():
    values = [0.0, -0.0, np.pi, -np.pi]
    for k in range(-3, 4):
        for direction in (np.inf, -np.inf):
            v = k * TWO_PI
            for _ in range(40):
                values.append(v)
                v = np.nextafter(v, direction)
    x = np.array(values)
    np.testing.assert_array_equal(_bits(mod_two_pi(x)), _bits(np.mod(x, TWO_PI)))
    with np.errstate(invalid="ignore"):
        odd = np.array([np.inf, -np.inf, np.nan, 1e300])
        np.testing.assert_array_equal(np.isnan(mod_two_pi(odd)), np.isnan(np.mod(odd, TWO_PI)))
        assert mod_two_pi(odd)[3] == np.mod(1e300, TWO_PI)
    assert mod_two_pi(np.float64(-1.0)) == np.mod(-1.0, TWO_PI)  # one number


def test_remainders_lie_in_one_turn_and_differ_by_whole_turns():
    mpmath.mp.dps = 60
    rng = np.random.default_rng(2)
    x = rng.uniform(-12.5, 12.5, 200)
    r = mod_two_pi(x)
    assert ((r >= 0.0) & (r < TWO_PI + 1e-15)).all()
    two_pi = mpmath.mpf(TWO_PI)  # the float 2 pi the remainder is taken of
    for xi, ri in zip(x.tolist(), r.tolist(), strict=True):
        turns = (mpmath.mpf(xi) - mpmath.mpf(ri)) / two_pi
        assert abs(turns - mpmath.nint(turns)) < 1e-15
