"""match / evaluate / adjoint / recover_pointwise / highlight against the
library's properties and the CLI's outputs."""

import json
import subprocess
import threading
import time

import numpy as np
import pytest

import adjmap
from conftest import FAUST


@pytest.fixture(scope="session")
def result(pair):
    src, tgt = pair
    return adjmap.match(src, tgt, threads=1)


def test_match_shapes_dtypes_and_directions(pair, result):
    src, tgt = pair
    r = result
    assert r.p2p.dtype == np.int64 and r.p2p.shape == (src.n_vertices,)
    assert r.p2p_reverse.dtype == np.int64 and r.p2p_reverse.shape == (tgt.n_vertices,)
    assert r.p2p.min() >= 0 and r.p2p.max() < tgt.n_vertices
    assert r.C_xy.shape == (100, 100) and r.C_yx.shape == (100, 100)
    assert set(r.stage_seconds) >= {"pipeline", "pointwise", "diagnostics"}
    assert 0.0 <= r.diagnostics["orientation"]["reversed_fraction"] <= 1.0
    # 3 weight settings x 2 orientations + one orientation twin per orientation
    cands = r.init["orientation_candidates"]
    assert len(cands) == 8 and sum(c["twin"] for c in cands) == 2


def test_match_is_good_on_the_fixture_pair_and_random_is_not(pair, result):
    src, tgt = pair
    good = adjmap.evaluate(result.p2p, src, tgt)  # identity ground truth
    assert good["mean_geodesic_error"] < 0.03
    rng = np.random.default_rng(0)
    rand = adjmap.evaluate(rng.integers(0, tgt.n_vertices, src.n_vertices), src, tgt)
    assert rand["mean_geodesic_error"] > 10 * good["mean_geodesic_error"]
    # the three ways to give the same ground truth agree
    n = src.n_vertices
    dense = adjmap.evaluate(result.p2p, src, tgt, gt=np.arange(n))
    pairs = adjmap.evaluate(result.p2p, src, tgt, gt=np.stack([np.arange(n)] * 2, axis=1))
    assert dense["mean_geodesic_error"] == good["mean_geodesic_error"] == pairs["mean_geodesic_error"]
    # the reverse map, evaluated the other way round
    rev = adjmap.evaluate(result.p2p_reverse, tgt, src)
    assert rev["mean_geodesic_error"] < 0.04


def test_same_map_bytes_as_the_cli(pair, result, adjmap_bin, tmp_path):
    out = tmp_path / "m"
    subprocess.run(
        [adjmap_bin, "--quiet", "--threads", "1", "--no-cache", "match",
         str(FAUST / "tr_reg_003.off"), str(FAUST / "tr_reg_017.off"),
         "-o", str(out), "--no-pictures"],
        check=True,
    )
    cli = np.loadtxt(out / "map.txt", dtype=np.int64, comments="#")
    assert np.array_equal(cli, result.p2p)
    c_cli = np.loadtxt(out / "C_tgt_to_src.txt", comments="#")
    np.testing.assert_allclose(c_cli, result.C_xy, rtol=1e-12, atol=1e-14)
    c_rev = np.loadtxt(out / "C_src_to_tgt.txt", comments="#")
    np.testing.assert_allclose(c_rev, result.C_yx, rtol=1e-12, atol=1e-14)
    s = json.loads((out / "summary.json").read_text())
    assert s["diagnostics"]["coverage"] == result.diagnostics["coverage"]
    assert s["diagnostics"]["round_trip"] == result.diagnostics["round_trip"]
    # the CLI evaluates the map it wrote exactly as adjmap.evaluate does
    ev = subprocess.run(
        [adjmap_bin, "--quiet", "--threads", "1", "--json", "eval", str(out / "map.map"),
         "--src", str(FAUST / "tr_reg_003.off"), "--tgt", str(FAUST / "tr_reg_017.off"),
         "--gt-identity"],
        check=True, capture_output=True, text=True,
    )
    cli_err = json.loads(ev.stdout.strip().splitlines()[-1])["mean_geodesic_error"]
    ours = adjmap.evaluate(result.p2p, *pair)["mean_geodesic_error"]
    assert cli_err == ours


def test_identical_for_every_thread_count(pair, result):
    r2 = adjmap.match(*pair, threads=2)
    assert np.array_equal(r2.p2p, result.p2p)
    assert np.array_equal(r2.C_xy, result.C_xy)


def test_match_releases_the_gil(pair):
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    src, tgt = pair
    b_s, b_t = src.basis(100), tgt.basis(100)
    t = threading.Thread(target=count)
    t.start()
    time.sleep(0.05)
    t0 = time.perf_counter()
    adjmap.match(src, tgt, basis_src=b_s, basis_tgt=b_t, threads=1)
    t1 = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if t0 < x < t1]
    # With the GIL held for the whole call the counter could not run at all;
    # released, it ticks about once per millisecond.
    assert t1 - t0 > 0.1
    assert len(during) > 0.25 * (t1 - t0) / 0.001, (len(during), t1 - t0)


def test_bad_match_arguments(pair):
    src, tgt = pair
    with pytest.raises(adjmap.AdjmapError, match="method"):
        adjmap.match(src, tgt, method="magic")
    with pytest.raises(adjmap.AdjmapError, match="landmark .* out of range"):
        adjmap.match(src, tgt, k_init=6, k_final=12, landmarks=[[0, 0], [5, 10**6]])
    with pytest.raises(adjmap.AdjmapError, match="threads = 0"):
        adjmap.match(src, tgt, threads=0)
    with pytest.raises(adjmap.AdjmapError, match="landmark_restart"):
        adjmap.match(src, tgt, k_init=6, k_final=12, landmarks=[[0, 0]], landmark_restart="maybe")
    with pytest.raises(adjmap.AdjmapError, match="p2p: entry 0"):
        adjmap.evaluate(np.full(src.n_vertices, -1), src, tgt)
    with pytest.raises(TypeError):
        adjmap.match(src.vertices, tgt)


def test_adjoints_closed_forms(pair, result):
    src, tgt = pair
    bs, bt = src.basis(100), tgt.basis(100)
    c = result.C_xy  # C_{X,Y}, X = TGT, Y = SRC: basis_x = tgt
    area = adjmap.adjoint(c, bt, bs)
    assert np.array_equal(area, c.T)
    conf = adjmap.adjoint(c, bt, bs, kind="conformal")
    lx, ly = bt.evals, bs.evals
    pinv = np.where(np.abs(lx) > 1e-8 * np.abs(lx).max(), 1 / np.where(lx == 0, 1, lx), 0.0)
    np.testing.assert_allclose(conf, pinv[:, None] * c.T * ly[None, :], rtol=1e-10, atol=1e-12)
    # an area-preserving map (the identity on one shape): adjoint = inverse
    b = src.basis(20)
    eye = adjmap.adjoint(np.eye(20), b, b)
    np.testing.assert_array_equal(eye, np.eye(20))


def test_recover_pointwise_is_exact_for_an_exact_map(pair):
    src, _ = pair
    b = src.basis(20)
    p2p = adjmap.recover_pointwise(np.eye(20), b, b, threads=1)
    assert p2p.shape == (src.n_vertices,)
    assert np.mean(p2p == np.arange(src.n_vertices)) > 0.99


def test_highlight_on_consistent_and_deformed_collections():
    shapes = [adjmap.read_mesh(FAUST / f"tr_reg_00{i}.off") for i in range(3)]
    bases = [s.basis(20) for s in shapes]
    ident = {(i, j): np.arange(shapes[i].n_vertices) for i in range(3) for j in range(3) if i != j}
    h = adjmap.highlight(bases, ident, n_functions=3)
    assert len(h["functions"]) == 3 and h["functions"][0].shape == (shapes[0].n_vertices, 3)
    assert len(h["scores"]) >= 3 and all(np.diff(h["scores"]) <= 1e-12)
    assert h["scores"][0] > 0  # the poses differ: something deforms
    # two identical shapes with the identity: nothing deforms
    same = adjmap.highlight([bases[0], bases[0]], {(0, 1): ident[(0, 1)], (1, 0): ident[(1, 0)]})
    assert abs(same["scores"][0]) < 1e-8
    with pytest.raises(adjmap.AdjmapError, match=r"missing the map \(1, 0\)"):
        adjmap.highlight(bases[:2], {(0, 1): ident[(0, 1)]})


def test_point_clouds_match_and_evaluate_on_the_knn_graph():
    # 5.7k points, as the CLI's point-cloud test (at the tiny fixtures'
    # 1.4k points a cloud is too coarse for the limbs: 0.18 against 0.017).
    full = FAUST.parent.parent / "full" / "faust"
    src, tgt = adjmap.read_mesh(full / "tr_reg_000.off"), adjmap.read_mesh(full / "tr_reg_011.off")
    none = np.zeros((0, 3), dtype=np.int64)
    cs, ct = adjmap.Mesh(src.vertices, none), adjmap.Mesh(tgt.vertices, none)
    assert (cs.n_faces, ct.n_vertices) == (0, tgt.n_vertices)
    w, a = cs.laplacian()  # the point-cloud Laplacian
    assert abs(a.diagonal().sum() - src.validate()["surface_area"]) < 0.2
    r = adjmap.match(cs, ct, threads=1)
    exact = adjmap.evaluate(r.p2p, src, tgt)["mean_geodesic_error"]  # on the meshes
    graph = adjmap.evaluate(r.p2p, cs, ct)["mean_geodesic_error"]  # k-NN graph geodesics
    mesh_err = adjmap.evaluate(adjmap.match(src, tgt, threads=1).p2p, src, tgt)["mean_geodesic_error"]
    assert exact < 1.5 * mesh_err + 0.01, (exact, mesh_err)
    assert abs(graph - exact) < 0.2 * exact


def test_landmark_restart_is_reported_and_holds_the_landmarks(pair):
    # Two arbitrary landmark pairs (not the ground truth): "always" restarts
    # (a different map, C at the restart size), "auto" follows its gap, both
    # hold the landmarks; without landmarks nothing is reported.
    src, tgt = pair
    lm = np.array([[10, 400], [700, 20]])
    kw = dict(k_init=10, k_final=50, zoomout_samples=300, landmarks=lm, threads=1)
    auto = adjmap.match(src, tgt, **kw)
    never = adjmap.match(src, tgt, landmark_restart="never", **kw)
    always = adjmap.match(src, tgt, landmark_restart="always", **kw)
    assert never.landmark_restart is None
    # "auto" restarts exactly when the gap exceeds the threshold, and then
    # gives the map of "always", else the map of "never".
    a = auto.landmark_restart
    assert a["applied"] is (a["conformality_gap"] > a["threshold"])
    assert np.array_equal(auto.p2p, (always if a["applied"] else never).p2p)
    assert always.landmark_restart["applied"] is True
    assert always.landmark_restart["sizes"] == [40, 50]
    assert always.C_xy.shape == (50, 50) and not np.array_equal(always.p2p, never.p2p)
    for r in (auto, always):
        assert all(r.p2p[s] == t for s, t in lm) and all(r.p2p_reverse[t] == s for s, t in lm)
    assert adjmap.match(src, tgt, k_init=10, k_final=50, threads=1).landmark_restart is None


def test_smoothed_cloud_matches_as_the_cli_with_cloud_smoothing(pair, adjmap_bin, tmp_path):
    """`Mesh.smooth_cloud()` is `adjmap match --cloud-smoothing mls`: the
    noise normal to the surface roughly halves (on 5.7k points; the tiny
    fixture's 1.4k points are too coarse for 30-neighbour quadrics), the
    points keep their order, and `match` gives the CLI's map bytes."""
    full = FAUST.parent.parent / "full" / "faust"
    m = adjmap.read_mesh(full / "tr_reg_000.off")
    v, f = m.vertices, m.faces
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    vn = np.zeros_like(v)
    for j in range(3):
        np.add.at(vn, f[:, j], fn)
    vn /= np.linalg.norm(vn, axis=1)[:, None]
    edge = np.linalg.norm(v[f[:, 0]] - v[f[:, 1]], axis=1).mean()
    noisy = v + np.random.default_rng(3).normal(scale=0.2 * edge, size=v.shape)
    none = np.zeros((0, 3), dtype=np.int64)
    smooth = adjmap.Mesh(noisy, none).smooth_cloud().vertices
    normal_noise = lambda p: np.abs(((p - v) * vn).sum(axis=1)).mean()
    assert normal_noise(smooth) < 0.6 * normal_noise(noisy), (normal_noise(smooth), normal_noise(noisy))

    src, tgt = pair
    xyz = tmp_path / "noisy.xyz"
    np.savetxt(xyz, src.vertices + np.random.default_rng(4).normal(scale=0.004, size=(src.n_vertices, 3)))
    cloud = adjmap.read_mesh(xyz)
    smooth = cloud.smooth_cloud()
    assert (smooth.n_vertices, smooth.n_faces) == (cloud.n_vertices, 0)
    assert np.array_equal(cloud.smooth_cloud("none").vertices, cloud.vertices)
    with pytest.raises(adjmap.AdjmapError, match="cloud smoothing is for point clouds"):
        src.smooth_cloud()
    with pytest.raises(adjmap.AdjmapError, match="cloud_smoothing"):
        cloud.smooth_cloud("gauss")
    out = tmp_path / "m"
    subprocess.run(
        [adjmap_bin, "--quiet", "--threads", "1", "--no-cache", "match", str(xyz),
         str(FAUST / "tr_reg_017.off"), "-o", str(out), "--no-pictures",
         "--cloud-smoothing", "mls", "--k-final", "50"],
        check=True,
    )
    cli = np.loadtxt(out / "map.txt", dtype=np.int64, comments="#")
    ours = adjmap.match(smooth, tgt, k_final=50, threads=1).p2p
    assert np.array_equal(cli, ours)
