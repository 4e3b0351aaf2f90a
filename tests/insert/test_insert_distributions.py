"""Size distributions of inserted particles match what the template asks for.

The expected moments are written out here independently of the engine: a LIGGGHTS gaussian
radius is a normal N(mu, sigma) truncated at mu ± 3 sigma, a lognormal one exp(N(mu, sigma))
truncated at exp(mu ± 3 sigma) (mu, sigma of ln r). Tolerance: 4 standard errors of the sample
statistic (mean: s/√n; standard deviation: s·√((κ − 1)/(4n)) with κ the sample kurtosis), so a
correct engine fails by chance with probability below 1e-4 per check.
"""
import math

import numpy as np
import pytest

from insert_helpers import box_sim, commands

N = 3000


def _phi(z):
    return 0.5 * (1.0 + math.erf(z / math.sqrt(2.0)))


def truncated_gaussian(mu, sigma):
    z = 3.0
    pdf = math.exp(-0.5 * z * z) / math.sqrt(2 * math.pi)
    var = sigma ** 2 * (1.0 - 2 * z * pdf / (2 * _phi(z) - 1))
    return mu, math.sqrt(var)


def truncated_lognormal(mu, sigma):
    def moment(k):
        return (math.exp(k * mu + 0.5 * k * k * sigma ** 2) * (_phi(3 - k * sigma) - _phi(-3 - k * sigma))
                / (_phi(3) - _phi(-3)))
    m1 = moment(1)
    return m1, math.sqrt(moment(2) - m1 ** 2)


def inserted_radii(radius_words: str, n=N, cg=1.0):
    """Insert n particles (no overlap check) with the given radius words; their radii."""
    sim = box_sim(boundary="f f f", hi=(0.1, 0.1, 0.1))
    sim.set_coarse_graining(cg)
    commands(sim, f"""
        fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius {radius_words}
        fix pdd all particledistribution/discrete 15485867 1 pts 1.0
        fix ins all insert/pack seed 32452843 distributiontemplate pdd overlapcheck no particles_in_region {n} region box
    """)
    sim.run(1)
    assert sim.state.n == n
    return sim.extract("radius")


def within_4_se(r, mean, std):
    n = r.size
    m, s = r.mean(), r.std(ddof=1)
    kurt = np.mean((r - m) ** 4) / np.mean((r - m) ** 2) ** 2
    se_mean = s / math.sqrt(n)
    se_std = s * math.sqrt((kurt - 1) / (4 * n))
    assert abs(m - mean) < 4 * se_mean, (m, mean, se_mean)
    assert abs(s - std) < 4 * se_std, (s, std, se_std)


@pytest.mark.parametrize("words", ["gaussian number 0.0008 0.0001", "gaussian 0.0008 0.0001"])
def test_gaussian_radius_mean_and_spread(words):
    r = inserted_radii(words)
    mean, std = truncated_gaussian(0.0008, 0.0001)
    within_4_se(r, mean, std)
    assert r.min() >= 0.0008 - 3e-4 and r.max() <= 0.0008 + 3e-4


def test_lognormal_radius_mean_and_spread():
    mu, sigma = math.log(0.0006), 0.25
    r = inserted_radii(f"lognormal number {mu!r} {sigma}")
    mean, std = truncated_lognormal(mu, sigma)
    within_4_se(r, mean, std)
    assert np.exp(mu - 3 * sigma) <= r.min() and r.max() <= np.exp(mu + 3 * sigma)


def test_uniform_number_radius_and_coarse_graining():
    r = inserted_radii("uniform number 0.0004 0.0008", cg=2.0)
    within_4_se(r, 2 * 0.0006, 2 * 0.0004 / math.sqrt(12))


def test_discrete_mass_fractions_within_sampling_error():
    """Mass fractions 0.7 / 0.3 of radii 0.5 mm and 0.25 mm (weights given as 7 and 3: normalised
    with a warning). Number probabilities p_i ∝ w_i/m_i; the mass fraction of the big ones is
    compared with 0.7 within 4 standard errors of a multinomial count (delta method)."""
    sim = box_sim(boundary="f f f", hi=(0.1, 0.1, 0.1))
    commands(sim, """
        fix big all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.0005
        fix small all particletemplate/sphere 15485867 atom_type 2 density constant 2500 radius constant 0.00025
        fix pdd all particledistribution/discrete 49979687 2 big 7 small 3
        fix ins all insert/rate/region seed 32452843 distributiontemplate pdd nparticles 3000 particlerate 7.3e6 insert_every 1 overlapcheck no region box
    """)
    assert any("weights sum to 10, not 1; normalised" in m for m in sim.messages)
    sim.run(420)
    n = sim.state.n
    assert n == 3000
    types = sim.extract("type")
    mass = sim.extract("mass")
    frac = mass[types == 1].sum() / mass.sum()
    m1, m2 = 1.0, 1.0 / 8.0
    p = (0.7 / m1) / (0.7 / m1 + 0.3 / m2)
    se_p = math.sqrt(p * (1 - p) / n)
    dfdp = m1 * m2 / (p * m1 + (1 - p) * m2) ** 2
    assert abs(frac - 0.7) < 4 * dfdp * se_p, (frac, 4 * dfdp * se_p)
    # each insertion step gets exactly its share: the counts are stratified, not multinomial
    assert abs((types == 1).mean() - p) < 4 * se_p


def test_numberbased_distribution_takes_number_fractions():
    sim = box_sim(boundary="f f f", hi=(0.1, 0.1, 0.1))
    commands(sim, """
        fix big all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.0005
        fix small all particletemplate/sphere 15485867 atom_type 2 density constant 2500 radius constant 0.00025
        fix pdd all particledistribution/discrete/numberbased 49979687 2 big 0.25 small 0.75
        fix ins all insert/pack seed 32452843 distributiontemplate pdd overlapcheck no particles_in_region 2000 region box
    """)
    sim.run(1)
    # one insertion of 2000: floor(500) and floor(1500), nothing left to chance
    assert np.bincount(sim.extract("type"))[1:].tolist() == [500, 1500]
