"""contacto.interval_minimum against closed forms and a second method (NumPy's roots of p')."""
import numpy as np
import pytest

import contacto


def test_closed_form_parabola():
    value, argmin = contacto.interval_minimum([1 + 0.09, -0.6, 1.0], 0.0, 1.0)  # (t - 0.3)^2 + 1
    assert value == pytest.approx(1.0, abs=1e-15)
    assert argmin == pytest.approx(0.3, abs=1e-12)
    # The minimum at an end when the vertex is outside.
    assert contacto.interval_minimum([1 + 0.09, -0.6, 1.0], 0.5, 2.0) == pytest.approx((1.04, 0.5))


def brute_force(c, a, b):
    # Candidates: the ends and the real roots of p' in [a, b] (np.roots wants descending powers).
    d = np.polynomial.polynomial.polyder(c)
    candidates = [a, b]
    if len(d) > 1 and np.any(d[1:] != 0):
        r = np.roots(d[::-1])
        candidates += [x.real for x in r if abs(x.imag) < 1e-9 and a <= x.real <= b]
    values = np.polynomial.polynomial.polyval(candidates, c)
    return values.min()


@pytest.mark.parametrize("seed", range(20))
def test_random_polynomials_match_numpy_and_dense_sampling(seed):
    rng = np.random.default_rng(seed)
    c = rng.normal(size=rng.integers(2, 8))
    a, b = sorted(rng.uniform(-2, 2, size=2))
    value, argmin = contacto.interval_minimum(c, a, b)
    assert a <= argmin <= b
    assert value == pytest.approx(np.polynomial.polynomial.polyval(argmin, c), abs=1e-12)
    assert value == pytest.approx(brute_force(c, a, b), abs=1e-9 * max(1, abs(value)))
    samples = np.polynomial.polynomial.polyval(np.linspace(a, b, 20001), c)
    assert value <= samples.min() + 1e-12


def test_bad_input_raises():
    with pytest.raises(contacto.NumericError):
        contacto.interval_minimum([1.0, np.nan], 0.0, 1.0)
    with pytest.raises(ArithmeticError):
        contacto.interval_minimum([1.0, 2.0], 1.0, 0.0)
    with pytest.raises(ValueError, match="coefficients"):
        contacto.interval_minimum([], 0.0, 1.0)
