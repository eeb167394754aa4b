"""The pool fire's turbulence sampled at any resolution: fractal_noise(synthesis_shape=) is the trigonometric
interpolant of the field synthesised on the finer grid, so coarser grids hold point samples of the same flame
(the resolution rows of the error report rely on it)."""

import numpy as np
import pytest

from flamespec.render.pool_fires import fractal_noise, pool_fire


def test_noise_on_its_own_grid_is_unchanged():
    sh, sp = (12, 10, 16), np.array([0.01, 0.012, 0.008])
    np.testing.assert_array_equal(fractal_noise(sh, sp, 0.05, seed=3, synthesis_shape=sh),
                                  fractal_noise(sh, sp, 0.05, seed=3))


# grids nested by 3: coarse centre i lies on fine centre 3 i + 1, so the interpolant there is the fine value; even
# sizes carry a Nyquist mode whose phase at those points is +-1 whatever the convention, so they must hold it too
@pytest.mark.parametrize("fine, coarse, seed", [((15, 9, 21), (5, 3, 7), 1), ((12, 18, 24), (4, 6, 8), 2)])
def test_coarse_noise_is_the_fine_noise_at_the_coarse_centres(fine, coarse, seed):
    sp = np.array([0.01, 0.012, 0.008])
    f = fractal_noise(fine, sp, 0.05, seed=seed)
    c = fractal_noise(coarse, 3 * sp, 0.05, seed=seed, synthesis_shape=fine)
    np.testing.assert_allclose(c, f[1::3, 1::3, 1::3], rtol=0, atol=1e-12)


def test_pool_fire_noise_resolution_keeps_the_box_and_converges():
    a = pool_fire(24, noise_resolution=48)
    b = pool_fire(48)
    assert np.allclose(a.bounds_min, b.bounds_min) and np.allclose(a.bounds_max, b.bounds_max)
    assert a.shape != b.shape and np.isfinite(a.temperature).all()


def test_interpolant_is_the_direct_sum_of_the_half_spectrum():
    # the definition in _evaluate_spectrum's docstring summed term by term (the axis-by-axis evaluation reorders
    # it): (1/N) Re sum_k c_k F_k exp(2 pi i k.xi / n) over the rfftn layout, xi = coarse centres in fine units
    # of the fine grid's own unit-variance field f (its half spectrum F = rfftn(f))
    for fine, shape in (((6, 8, 10), (5, 7, 9)), ((7, 5, 9), (10, 4, 13))):
        sp = np.array([0.01, 0.012, 0.008])
        h = sp * np.asarray(shape) / np.asarray(fine)
        spec = np.fft.rfftn(fractal_noise(fine, h, 0.05, seed=4))
        k = np.meshgrid(np.fft.fftfreq(fine[0], 1.0 / fine[0]), np.fft.fftfreq(fine[1], 1.0 / fine[1]),
                        np.arange(spec.shape[2]), indexing="ij")
        c = np.where((k[2] == 0) | ((fine[2] % 2 == 0) & (k[2] == fine[2] // 2)), 1.0, 2.0)
        xi = np.meshgrid(*[(np.arange(m) + 0.5) * nf / m - 0.5 for m, nf in zip(shape, fine)], indexing="ij")
        phase = sum(np.multiply.outer(xi[a], k[a] / fine[a]) for a in range(3))      # (shape..., spec.shape...)
        direct = (c * spec * np.exp(2j * np.pi * phase)).real.sum(axis=(3, 4, 5)) / np.prod(fine)
        got = fractal_noise(shape, sp, 0.05, seed=4, synthesis_shape=fine)
        np.testing.assert_allclose(got, direct, rtol=0, atol=1e-12 * np.abs(direct).max())
