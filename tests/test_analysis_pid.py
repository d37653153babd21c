"""turnover.analysis.pid, .discretize and .pid_baselines against docs/pid.md, Test values.

Test ids (A1, B3, C7, ...) are those of docs/pid.md, Test values. dit (PyPI, `pip install dit`)
is the oracle of D4; those tests are skipped without it. BROJA is not offered (docs/pid.md,
Estimator), so no BROJA values are tested.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from turnover.analysis import (
    PIDResult,
    bayesian_blocks_edges,
    discretize,
    neighbouring_bins,
    pid,
    pid_bin_sweep,
    pid_bootstrap,
    pid_from_pmf,
    pid_permutation_null,
)
from turnover.analysis.discretize import root_n_bins
from turnover.analysis.pid import ATOMS
from turnover.analysis.pid_baselines import default_bin_sweep

PMF_ATOL = 1e-12
SAMPLE_ATOL = 1e-10
L = math.log2(3.0)
A = 1.5 - 0.75 * L  # 0.311278124459, I(S_i;T) of AND

# (s1, s2, t) triples of the standard distributions (docs/pid.md, Test values, A); equal
# weights unless given.
XOR = [(0, 0, 0), (0, 1, 1), (1, 0, 1), (1, 1, 0)]
AND = [(0, 0, 0), (0, 1, 0), (1, 0, 0), (1, 1, 1)]
OR = [(0, 0, 0), (0, 1, 1), (1, 0, 1), (1, 1, 1)]
RDN = [(0, 0, 0), (1, 1, 1)]
UNQ1 = [(0, 0, 0), (0, 1, 0), (1, 0, 1), (1, 1, 1)]
UNQ2 = [(0, 0, 0), (0, 1, 1), (1, 0, 0), (1, 1, 1)]
COPY = [(0, 0, 0), (0, 1, 1), (1, 0, 2), (1, 1, 3)]
SUM = [(0, 0, 0), (0, 1, 1), (1, 0, 1), (1, 1, 2)]
WB1 = [(0, 0, 0), (0, 1, 1), (1, 0, 2)]
WB2 = [(0, 0, 0), (0, 1, 1), (1, 0, 2), (1, 1, 1)]
DIFF = [(0, 0, 0), (0, 0, 1), (0, 1, 0), (1, 0, 1)]
NULL_ALL = [(i, j, k) for i in (0, 1) for j in (0, 1) for k in (0, 1)]
NULL_PAIRS = [(0, 0, 0), (0, 0, 1), (1, 1, 0), (1, 1, 1)]
RDNXOR = [
    (0, 0, 0),
    (0, 1, 1),
    (1, 0, 1),
    (1, 1, 0),
    (2, 2, 2),
    (2, 3, 3),
    (3, 2, 3),
    (3, 3, 2),
]
PROB1 = [(0, 0, 0), (0, 0, 1), (0, 1, 0), (0, 1, 1), (1, 0, 0)]


def pmf_of(triples, weights=None) -> np.ndarray:
    """The (s1, s2, t) table with the given cells and weights (equal if None)."""
    weights = [1.0] * len(triples) if weights is None else weights
    shape = tuple(max(cell[axis] for cell in triples) + 1 for axis in range(3))
    p = np.zeros(shape)
    for cell, w in zip(triples, weights, strict=True):
        p[cell] += w
    return p / p.sum()


def assert_atoms(result: PIDResult, expected, atol: float) -> None:
    got = (result.redundancy, result.unique1, result.unique2, result.synergy)
    np.testing.assert_allclose(got, expected, rtol=0, atol=atol)


def assert_mi(result: PIDResult, expected, atol: float) -> None:
    np.testing.assert_allclose((result.mi1, result.mi2, result.mi_joint), expected, atol=atol)


# --- A. exact pmf tests ----------------------------------------------------------------------

WB_TABLE = [
    ("A1 XOR", XOR, None, (0, 0, 0, 1)),
    ("A2 AND", AND, None, (A, 0, 0, 0.5)),
    ("A3 OR", OR, None, (A, 0, 0, 0.5)),
    ("A4 RDN", RDN, None, (1, 0, 0, 0)),
    ("A5 UNQ1", UNQ1, None, (0, 1, 0, 0)),
    ("A6 UNQ2", UNQ2, None, (0, 0, 1, 0)),
    ("A7 COPY", COPY, None, (1, 0, 0, 1)),
    ("A8 SUM", SUM, None, (0.5, 0, 0, 1)),
    (
        "A9 reduced OR",
        [(0, 0, 0), (0, 1, 1), (1, 0, 1)],
        [0.5, 0.25, 0.25],
        (A, 0, 0, 0.75 * L - 0.5),
    ),
    ("A10 WB1", WB1, None, (L - 1, 1 / 3, 1 / 3, 1 / 3)),
    ("A11 WB2", WB2, None, (0.5, 0, 0.5, 0.5)),
    ("A12 DIFF", DIFF, None, (1 - L / 2, 0.5 - L / 4, 0.5 - L / 4, L - 1.5)),
    ("A13 NULL, all triples", NULL_ALL, None, (0, 0, 0, 0)),
    ("A13 NULL, pairs", NULL_PAIRS, None, (0, 0, 0, 0)),
    ("A14 RDNXOR", RDNXOR, None, (1, 0, 0, 1)),
    (
        "A15 imperfect RDN",
        [(0, 0, 0), (0, 1, 0), (1, 1, 1)],
        [0.499, 0.001, 0.5],
        (0.9895900789402441, 0.010409921059755911, 0, 0),
    ),
    ("A16 prob. 1", PROB1, None, (0.019973094021974794, 0.15097750043269376, 0, 0)),
]


@pytest.mark.parametrize(("name", "triples", "weights", "expected"), WB_TABLE, ids=lambda v: v)
def test_wb_on_standard_distributions(name, triples, weights, expected):
    result = pid_from_pmf(pmf_of(triples, weights), method="wb")
    assert_atoms(result, expected, PMF_ATOL)
    assert all(math.isfinite(v) for v in result.atoms().values())


def test_a1_a2_mutual_informations():
    assert_mi(pid_from_pmf(pmf_of(XOR)), (0, 0, 1), PMF_ATOL)
    assert_mi(pid_from_pmf(pmf_of(AND)), (A, A, 2 - 0.75 * L), PMF_ATOL)


@pytest.mark.parametrize(
    ("triples", "expected"),
    [
        (COPY, (1, 0, 0, 1)),  # A7
        (WB1, (L - 2 / 3, 0, 0, 2 / 3)),  # A10
        (DIFF, (A, 0, 0, 0.188721875541)),  # A12
    ],
)
def test_mmi_where_it_differs(triples, expected):
    assert_atoms(pid_from_pmf(pmf_of(triples), method="mmi"), expected, PMF_ATOL)


def test_closed_forms_of_the_spec():
    assert pytest.approx(0.311278124459, abs=1e-12) == A
    assert pytest.approx(0.811278124459, abs=1e-12) == 2 - 0.75 * L
    assert pytest.approx(0.688721875541, abs=1e-12) == 0.75 * L - 0.5
    assert pytest.approx(0.207518749639, abs=1e-12) == 1 - L / 2
    assert pytest.approx(0.084962500721, abs=1e-12) == L - 1.5


# --- B. samples with Julia binning ------------------------------------------------------------

S1 = np.array([0, 0, 1, 1] * 25, dtype=float)
S2 = np.array([0, 1, 0, 1] * 25, dtype=float)
XOR_VALUES = (0, 0, 0, 1)
AND_VALUES = (A, 0, 0, 0.5)


@pytest.mark.parametrize(
    ("name", "target", "expected"),
    [
        (
            "B1",
            np.logical_xor(S1, S2).astype(float),
            {None: XOR_VALUES, 2: XOR_VALUES, 3: XOR_VALUES},
        ),
        ("B2", S1 * S2, {None: AND_VALUES, 2: AND_VALUES, 3: AND_VALUES}),
        ("B3", S1 + S2, {None: (0.5, 0, 0, 1), 2: AND_VALUES, 3: (0.5, 0, 0, 1)}),
        ("B4", 2 * S1 + S2, {None: (1, 0, 0, 1), 2: (0, 1, 0, 0), 3: (0.5, 0.5, 0, 0.5)}),
        ("B5", S1.copy(), {None: (0, 1, 0, 0), 2: (0, 1, 0, 0), 3: (0, 1, 0, 0)}),
    ],
    ids=lambda v: v if isinstance(v, str) else "",
)
def test_samples_with_julia_binning(name, target, expected):
    for bins, values in expected.items():
        result = pid(S1, S2, target, bins=bins)
        assert_atoms(result, values, SAMPLE_ATOL)
        assert result.n == 100
        k = 10 if bins is None else bins
        assert result.n_bins[:2] == (k, k)


def test_b6_constant_target():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = pid(S1, S2, 0.5 * np.ones(100))
    assert result.n_bins == (10, 10, 1)
    assert all(v == 0.0 for v in result.atoms().values())
    assert result.target_entropy == 0.0


def test_b7_bayesian_blocks_collapse():
    result = pid(S1, S2, np.logical_xor(S1, S2).astype(float), mode="bayesian_blocks")
    assert result.n_bins == (1, 1, 1)
    assert all(v == 0.0 for v in result.atoms().values())
    np.testing.assert_array_equal(bayesian_blocks_edges(S1), [0.0, 1.0])


def test_b8_permutation_null_on_xor():
    null = pid_permutation_null(S1, S2, np.logical_xor(S1, S2).astype(float), n_perm=999, seed=3)
    assert null.size == 999
    assert null.p_value()["synergy"] == pytest.approx(0.001)
    assert null.observed.synergy == pytest.approx(1.0, abs=SAMPLE_ATOL)
    assert null.mean()["synergy"] < 0.05  # 0.0098 with this seed (docs/pid.md, B8)
    assert null.replicates["synergy"].max() < 0.25  # 0.099
    assert null.corrected()["synergy"] == pytest.approx(1.0 - null.mean()["synergy"])


# --- C. discretization -----------------------------------------------------------------------


def test_c1_root_n_uniform_width():
    binned = discretize([0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4], "uniform_width", None)
    np.testing.assert_array_equal(binned.ids, [0, 0, 0, 1, 1, 1, 2, 2, 2])
    assert binned.n_bins == 3


def test_c2_edge_values_go_up_and_the_last_bin_is_closed():
    binned = discretize([0, 1, 2, 3, 4], "uniform_width", 4)
    np.testing.assert_array_equal(binned.ids, [0, 1, 2, 3, 3])
    np.testing.assert_array_equal(binned.edges, [0, 1, 2, 3, 4])


@pytest.mark.parametrize("mode", ["uniform_width", "bayesian_blocks", "quantile", "discrete"])
def test_c3_constant_input_has_one_bin(mode):
    binned = discretize([2.5] * 7, mode, 4)
    np.testing.assert_array_equal(binned.ids, np.zeros(7))
    assert binned.n_bins == 1


@pytest.mark.parametrize(
    ("n", "k"), [(9, 3), (30, 5), (36, 6), (50, 7), (81, 9), (100, 10), (1000, 32)]
)
def test_c4_root_n_table(n, k):
    assert root_n_bins(n) == k
    x = np.sin(np.arange(n, dtype=float))
    assert pid(x, np.cos(np.arange(n)), x**2).n_bins == (k, k, k)


@pytest.mark.parametrize(
    ("values", "edges"),
    [([1, 2, 3, 4, 5, 6], [1, 6]), ([6, 2, 30, 4, 1, 1], [1, 1.5, 30]), ([1, 2, 2, 2, 3], [1, 3])],
)
def test_c5_bayesian_blocks_discretizers_jl_vectors(values, edges):
    np.testing.assert_array_equal(bayesian_blocks_edges(values), edges)  # integer input
    np.testing.assert_array_equal(bayesian_blocks_edges(np.array(values, float)), edges)


def test_c6_not_astropy():
    stats = pytest.importorskip("astropy.stats")
    theirs = stats.bayesian_blocks([6, 2, 30, 4, 1, 1], fitness="events", p0=0.05)
    np.testing.assert_allclose(theirs, [1, 5, 30])
    assert not np.array_equal(theirs, bayesian_blocks_edges([6, 2, 30, 4, 1, 1]))


def test_c7_bayesian_blocks_of_sin():
    np.testing.assert_allclose(
        bayesian_blocks_edges(np.sin(np.arange(1, 101))),
        [-0.99999021, -0.999481, -0.9510174, 0.95371529, 0.99991186],
        rtol=0,
        atol=1e-8,
    )


def regression_data() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """docs/pid.md, Test values, E: k = 1..100, x = sin k, y = cos 1.7k,
    z = sin k + cos(1.7k)^2 / 2."""
    k = np.arange(1, 101, dtype=float)
    return np.sin(k), np.cos(1.7 * k), np.sin(k) + 0.5 * np.cos(1.7 * k) ** 2


@pytest.mark.parametrize("factor", [2.0, 0.5, 4.0])
@pytest.mark.parametrize("mode", ["uniform_width", "bayesian_blocks"])
def test_c8_power_of_two_scaling_is_exact(factor, mode):
    for data in (regression_data(), (S1, S2, np.logical_xor(S1, S2).astype(float))):
        for x in data:
            a, b = discretize(x, mode), discretize(factor * x, mode)
            np.testing.assert_array_equal(a.ids, b.ids)
            np.testing.assert_array_equal(factor * a.edges, b.edges)
        scaled = [factor * x for x in data]
        assert pid(*data, mode=mode).atoms() == pid(*scaled, mode=mode).atoms()


# --- D. properties ---------------------------------------------------------------------------


def random_pmfs(count: int, seed: int = 12345):
    """Tables of 2..4 bins per axis with about 30% zero cells (docs/pid.md, Test values, D)."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        shape = tuple(rng.integers(2, 5, size=3))
        p = rng.random(shape) * (rng.random(shape) > 0.3)
        if p.sum() == 0:
            p.flat[0] = 1.0
        yield p / p.sum()


def assert_lattice(result: PIDResult, atol: float) -> None:
    """D1 and D3: the bivariate lattice, non-negative atoms, I_min within its bounds."""
    r = result
    assert r.redundancy + r.unique1 == pytest.approx(r.mi1, abs=atol)
    assert r.redundancy + r.unique2 == pytest.approx(r.mi2, abs=atol)
    assert r.redundancy + r.unique1 + r.unique2 + r.synergy == pytest.approx(r.mi_joint, abs=atol)
    assert min(r.atoms().values()) >= 0.0
    if r.method == "wb":
        assert r.redundancy <= min(r.mi1, r.mi2) + 1e-12
        assert r.redundancy >= max(0.0, r.mi1 + r.mi2 - r.mi_joint) - 1e-12


@pytest.mark.parametrize("method", ["wb", "mmi"])
def test_d1_d2_d3_d5_on_random_pmfs(method):
    rng = np.random.default_rng(7)
    for p in random_pmfs(200):
        result = pid_from_pmf(p, method=method)
        assert_lattice(result, 1e-10)
        swapped = pid_from_pmf(p.transpose(1, 0, 2), method=method)  # D2
        assert swapped.unique1 == pytest.approx(result.unique2, abs=1e-12)
        assert swapped.unique2 == pytest.approx(result.unique1, abs=1e-12)
        assert swapped.redundancy == pytest.approx(result.redundancy, abs=1e-12)
        assert swapped.synergy == pytest.approx(result.synergy, abs=1e-12)
        for axis in range(3):  # D5: relabelling the categories of any variable
            order = rng.permutation(p.shape[axis])
            relabelled = pid_from_pmf(np.take(p, order, axis=axis), method=method)
            for name in ATOMS:
                assert getattr(relabelled, name) == pytest.approx(getattr(result, name), abs=1e-12)


@settings(max_examples=200, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(0, 3), st.floats(-1, 1), st.floats(-1e3, 1e3)),
        min_size=1,
        max_size=80,
    ),
    st.sampled_from([None, 2, 3, (2, 3, 5)]),
)
def test_d1_d2_d3_on_random_samples(rows, bins):
    s1, s2, t = (np.array(column, dtype=float) for column in zip(*rows, strict=True))
    bins_swapped = bins if not isinstance(bins, tuple) else (bins[1], bins[0], bins[2])
    result = pid(s1, s2, t, bins=bins)
    assert_lattice(result, SAMPLE_ATOL)
    swapped = pid(s2, s1, t, bins=bins_swapped)
    assert swapped.unique1 == pytest.approx(result.unique2, abs=SAMPLE_ATOL)
    assert swapped.redundancy == pytest.approx(result.redundancy, abs=SAMPLE_ATOL)
    assert swapped.synergy == pytest.approx(result.synergy, abs=SAMPLE_ATOL)


def test_d4_agrees_with_dit():
    dit = pytest.importorskip("dit")
    from dit.pid import PID_MMI, PID_WB

    nodes = {
        "redundancy": ((0,), (1,)),
        "unique1": ((0,),),
        "unique2": ((1,),),
        "synergy": ((0, 1),),
    }
    for p in random_pmfs(200, seed=99):
        cells = list(zip(*np.nonzero(p), strict=True))
        d = dit.Distribution([tuple(int(i) for i in c) for c in cells], [p[c] for c in cells])
        for method, measure in (("wb", PID_WB), ("mmi", PID_MMI)):
            theirs = measure(d, [[0], [1]], [2])
            ours = pid_from_pmf(p, method=method)
            for name, node in nodes.items():
                assert getattr(ours, name) == pytest.approx(theirs[node], abs=1e-9), (method, name)


def test_d6_natural_log_is_bits_times_ln2():
    for p in random_pmfs(50, seed=5):
        bits, nats = pid_from_pmf(p), pid_from_pmf(p, base=math.e)
        for name in ATOMS:
            assert getattr(nats, name) == pytest.approx(
                getattr(bits, name) * math.log(2), abs=1e-12
            )
    x, y, z = regression_data()
    assert pid(x, y, z, base=math.e).synergy == pytest.approx(pid(x, y, z).synergy * math.log(2))


def test_d7_discrete_mode_is_the_empirical_table():
    rng = np.random.default_rng(11)
    for _ in range(50):
        n = int(rng.integers(1, 120))
        s1, s2, t = (
            rng.integers(0, 4, size=n),
            rng.integers(0, 3, size=n),
            rng.integers(0, 4, size=n),
        )
        table = np.zeros((4, 3, 4))
        np.add.at(table, (s1, s2, t), 1.0)
        # Drop empty categories: discrete mode only sees values that occur.
        table = table[np.unique(s1)][:, np.unique(s2)][:, :, np.unique(t)]
        from_samples = pid(s1, s2, t, mode="discrete")
        from_table = pid_from_pmf(table)
        assert from_samples.n_bins == table.shape
        for name in ATOMS:
            assert getattr(from_samples, name) == pytest.approx(
                getattr(from_table, name), abs=1e-12
            )


# --- E. regression against Julia semantics ---------------------------------------------------


def test_e1_default_bins():
    result = pid(*regression_data())
    assert result.n_bins == (10, 10, 10)
    assert_atoms(result, (0.8929715779300151, 0.8545175351418344, 0.0, 1.102448591913984), 1e-9)
    assert_mi(result, (1.7474891130718495, 0.8929715779300134, 2.8499377049858317), 1e-9)


def test_e2_four_bins():
    result = pid(*regression_data(), bins=4)
    expected = (0.01668078534736614, 1.1917856764560069, 0.0, 0.19021720620374868)
    assert_atoms(result, expected, 1e-9)


def test_e3_bayesian_blocks():
    result = pid(*regression_data(), mode="bayesian_blocks")
    assert result.n_bins == (4, 3, 1)
    assert all(v == 0.0 for v in result.atoms().values())


# --- F. input validation ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "args",
    [
        ([1.0, 2.0], [1.0, 2.0], [1.0]),
        ([1.0, math.nan], [1.0, 2.0], [1.0, 2.0]),
        ([1.0, 2.0], [1.0, math.inf], [1.0, 2.0]),
        ([1.0, 2.0], [1.0, 2.0], [-math.inf, 2.0]),
        ([], [], []),
        ([[1.0, 2.0]], [[1.0, 2.0]], [[1.0, 2.0]]),
    ],
)
def test_f1_bad_samples(args):
    with pytest.raises(ValueError):  # noqa: PT011 - the message varies with the input
        pid(*args)


@pytest.mark.parametrize("bins", [0, 1.5, -3, True, (2, 3), (2, 0, 2), "4"])
def test_f2_bad_bins(bins):
    with pytest.raises(ValueError, match="bin"):
        pid(S1, S2, S1, bins=bins)
    with pytest.raises(ValueError, match="bin"):
        discretize(S1, "uniform_width", bins if not isinstance(bins, tuple) else 0)


def test_f3_unknown_mode_method_estimator_base():
    with pytest.raises(ValueError, match="mode"):
        pid(S1, S2, S1, mode="uniform_count")
    with pytest.raises(ValueError, match="mode"):
        discretize(S1, "binarize")
    with pytest.raises(ValueError, match="method"):
        pid(S1, S2, S1, method="broja")
    with pytest.raises(ValueError, match="method"):
        pid_from_pmf(pmf_of(XOR), method="ccs")
    with pytest.raises(ValueError, match="estimator"):
        pid(S1, S2, S1, estimator="dirichlet")
    with pytest.raises(ValueError, match="base"):
        pid(S1, S2, S1, base=1.0)


@pytest.mark.parametrize(
    "table", [np.ones((2, 2)), -pmf_of(XOR), np.zeros((2, 2, 2)), np.full((2, 2, 2), math.nan)]
)
def test_bad_pmf(table):
    with pytest.raises(ValueError, match="pmf"):
        pid_from_pmf(table)


# --- What every result records, and the baselines (docs/pid.md) ------------------------------


def test_result_records_the_definition():
    result = pid(S1, S2, S1 * S2, bins=3, sample="one per replicate; target: AND")
    assert result.n == 100
    assert result.n_bins == (3, 3, 3)
    assert result.total_cells == 27
    assert result.occupied_cells == 4
    assert result.target_entropy == pytest.approx(2 - 0.75 * L)  # H(T) of AND, 1/4 ones
    assert result.sample == "one per replicate; target: AND"
    assert (result.mode, result.method, result.estimator, result.base) == (
        "uniform_width",
        "wb",
        "maximum_likelihood",
        2.0,
    )
    assert "upper bin" in result.binning
    assert result.version
    assert set(result.as_julia_dict()) == {"redundancy", "unique_1", "unique_2", "synergy"}
    assert result.as_dict()["n_bins"] == (3, 3, 3)


def test_permutation_null_is_reproducible_and_has_quantiles():
    x, y, z = regression_data()
    a = pid_permutation_null(x, y, z, n_perm=50, seed=1, bins=4)
    b = pid_permutation_null(x, y, z, n_perm=50, seed=1, bins=4)
    c = pid_permutation_null(x, y, z, n_perm=50, seed=2, bins=4)
    for name in ATOMS:
        np.testing.assert_array_equal(a.replicates[name], b.replicates[name])
    assert not np.array_equal(a.replicates["synergy"], c.replicates["synergy"])
    assert a.seed == 1
    assert a.observed.n_bins == (4, 4, 4)
    band = a.quantile([0.05, 0.5, 0.95])
    assert band["synergy"].shape == (3,)
    assert np.all(np.diff(band["synergy"]) >= 0)
    assert isinstance(a.quantile(0.95)["redundancy"], float)
    assert np.all(a.replicates["mi_joint"] >= a.replicates["mi1"] - 1e-12)


def test_permutation_null_of_independent_noise_matches_the_observed_bias():
    """docs/pid.md, Bias: at n = 36 with 6 bins, noise alone gives about 1 bit of synergy."""
    rng = np.random.default_rng(0)
    s1, s2, t = rng.random((3, 36))
    null = pid_permutation_null(s1, s2, t, n_perm=200, seed=rng)
    assert null.seed is None
    assert 0.6 < null.mean()["synergy"] < 1.6
    assert null.p_value()["synergy"] > 0.01


def test_bin_sweep_covers_the_neighbours_of_root_n():
    assert neighbouring_bins(36) == (5, 6, 7)
    assert neighbouring_bins(100, spread=2) == (8, 9, 10, 11, 12)
    assert neighbouring_bins(2) == (2,)
    assert default_bin_sweep(36) == (2, 3, 4, 5, 6, 7)
    sweep = pid_bin_sweep(S1, S2, S1 + S2)
    assert list(sweep) == [2, 3, 4, 5, 9, 10, 11]
    assert_atoms(sweep[2], AND_VALUES, SAMPLE_ATOL)  # B3 with 2 bins
    assert_atoms(sweep[10], (0.5, 0, 0, 1), SAMPLE_ATOL)
    assert all(r.n_bins[0] == k for k, r in sweep.items())
    with pytest.raises(ValueError, match="sweep"):
        pid_bin_sweep(S1, S2, S1, mode="bayesian_blocks")


def test_cluster_bootstrap_resamples_groups():
    pairs = np.repeat(np.arange(25), 4)  # four replicates per "pair"
    boot = pid_bootstrap(S1, S2, S1, groups=pairs, n_boot=30, seed=4, bins=2)
    again = pid_bootstrap(S1, S2, S1, groups=pairs, n_boot=30, seed=4, bins=2)
    np.testing.assert_array_equal(boot.replicates["unique1"], again.replicates["unique1"])
    assert boot.size == 30
    # T = S1 in every resample of whole groups (each group holds all four (s1, s2) cells).
    np.testing.assert_allclose(boot.replicates["unique1"], 1.0, atol=SAMPLE_ATOL)
    with pytest.raises(ValueError, match="groups"):
        pid_bootstrap(S1, S2, S1, groups=pairs[:10], n_boot=2)
