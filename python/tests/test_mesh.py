"""Meshes, bases, Laplacians and descriptors: shapes, dtypes, identities, errors."""

import numpy as np
import pytest

import adjmap
from conftest import FAUST


def tetra():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
    f = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    return v, f


def test_mesh_round_trips_arrays_with_documented_dtypes():
    v, f = tetra()
    m = adjmap.Mesh(v, f.astype(np.int32))
    assert m.vertices.shape == (4, 3) and m.vertices.dtype == np.float64
    assert m.faces.shape == (4, 3) and m.faces.dtype == np.int64
    np.testing.assert_array_equal(m.vertices, v)
    np.testing.assert_array_equal(m.faces, f)
    assert (m.n_vertices, m.n_faces) == (4, 4)
    rep = m.validate()
    assert len(rep["components"]) == 1 and rep["boundary_loops"] == []
    assert rep["genus"] == 0 and rep["non_manifold_edges"] == 0


@pytest.mark.parametrize(
    "vertices, faces, exc, words",
    [
        (np.zeros((4, 3)), np.zeros((4, 3)), TypeError, "integer"),  # float faces
        (np.array([["a"] * 3] * 4), np.zeros((1, 3), int), TypeError, "numeric"),
        (np.zeros((4, 4)), np.zeros((1, 3), int), adjmap.AdjmapError, "shape (n, 3)"),
        (np.zeros((4, 3)), np.zeros((1, 4), int), adjmap.AdjmapError, "shape (m, 3)"),
        (np.zeros(12), np.zeros((1, 3), int), ValueError, "2-d"),
    ],
)
def test_bad_arrays_raise_typed_errors(vertices, faces, exc, words):
    with pytest.raises(exc, match=None) as e:
        adjmap.Mesh(vertices, faces)
    assert words in str(e.value)


def test_non_finite_and_out_of_range_name_the_row():
    v, f = tetra()
    bad = v.copy()
    bad[2, 1] = np.nan
    with pytest.raises(adjmap.AdjmapError, match="vertices: row 2 is not finite"):
        adjmap.Mesh(bad, f)
    bad = v.copy()
    bad[3, 0] = np.inf
    with pytest.raises(adjmap.AdjmapError, match="row 3"):
        adjmap.Mesh(bad, f)
    with pytest.raises(adjmap.AdjmapError, match="faces: row 1 has vertex index 4"):
        adjmap.Mesh(v, np.array([[0, 1, 2], [0, 1, 4]]))
    with pytest.raises(adjmap.AdjmapError, match="vertex index -1"):
        adjmap.Mesh(v, np.array([[0, 1, -1]]))
    assert issubclass(adjmap.AdjmapError, ValueError)


def test_truncated_and_missing_files_name_the_file(tmp_path):
    text = (FAUST / "tr_reg_000.off").read_text()
    cut = tmp_path / "cut.off"
    cut.write_text(text[: len(text) // 2])
    with pytest.raises(adjmap.AdjmapError, match="cut.off"):
        adjmap.read_mesh(cut)
    with pytest.raises(adjmap.AdjmapError, match="nope.off"):
        adjmap.read_mesh(tmp_path / "nope.off")
    hostile = tmp_path / "hostile.off"
    hostile.write_text("OFF\n4000000000 1 0\n0 0 0\n")
    with pytest.raises(adjmap.AdjmapError, match="hostile.off"):
        adjmap.read_mesh(hostile)


def test_basis_is_mass_orthonormal_and_unpacks(pair):
    src, _ = pair
    b = src.basis(30)
    evals, evecs = b
    assert evals.shape == (30,) and evecs.shape == (src.n_vertices, 30)
    assert b.mass.shape == (src.n_vertices,)
    gram = evecs.T @ (b.mass[:, None] * evecs)
    np.testing.assert_allclose(gram, np.eye(30), atol=1e-9)
    assert np.all(np.diff(evals) >= -1e-12) and abs(evals[0]) < 1e-8
    with pytest.raises(adjmap.AdjmapError, match="k = 0"):
        src.basis(0)
    with pytest.raises(adjmap.AdjmapError, match="mass"):
        src.basis(10, mass="galerkin-ish")


def test_cached_basis_is_bit_identical(pair, tmp_path):
    src, _ = pair
    fresh = src.basis(20)
    first = src.basis(20, cache=str(tmp_path))
    again = src.basis(20, cache=str(tmp_path))
    assert any(tmp_path.iterdir())
    for b in (first, again):
        assert np.array_equal(b.evals, fresh.evals) and np.array_equal(b.evecs, fresh.evecs)


def test_eigenvalues_match_scipy_eigsh_on_our_operators(pair):
    sp = pytest.importorskip("scipy.sparse")
    from scipy.sparse.linalg import eigsh

    src, _ = pair
    w, a = src.laplacian()
    assert sp.issparse(w) and w.shape == (src.n_vertices, src.n_vertices)
    assert abs(w - w.T).max() < 1e-12
    assert np.abs(w @ np.ones(src.n_vertices)).max() < 1e-9  # constants in the kernel
    ref = np.sort(eigsh(w.tocsc(), 30, M=a.tocsc(), sigma=-0.01)[0])
    ours = src.basis(30).evals
    np.testing.assert_allclose(ours, ref, rtol=1e-8, atol=1e-8)


def test_hks_integrates_to_the_heat_trace_and_wks_shape(pair):
    src, _ = pair
    b = src.basis(40)
    t = [0.01, 0.1]
    h = adjmap.hks(b, t)
    assert h.shape == (src.n_vertices, 2)
    trace = np.exp(-np.outer(t, b.evals)).sum(axis=1)
    np.testing.assert_allclose(b.mass @ h, trace, rtol=1e-9)
    w = adjmap.wks(b, 50)
    assert w.shape == (src.n_vertices, 50) and np.isfinite(w).all()


def test_from_arrays_checks_sizes():
    with pytest.raises(adjmap.AdjmapError, match="evals: 3 values"):
        adjmap.Basis.from_arrays(np.zeros(3), np.zeros((5, 2)), np.ones(5))
    with pytest.raises(adjmap.AdjmapError, match="mass"):
        adjmap.Basis.from_arrays(np.zeros(2), np.zeros((5, 2)), -np.ones(5))


def finned(n_fins):
    """tr_reg_000 with `n_fins` extra triangles, each on an existing edge and
    a new vertex: that edge becomes non-manifold."""
    m = adjmap.read_mesh(FAUST / "tr_reg_000.off")
    v, f = m.vertices, m.faces
    new_v, new_f = [v], [f]
    for i in range(n_fins):
        a, b, _ = f[7 * i]
        new_v.append(((v[a] + v[b]) / 2 + [0.0, 0.0, 0.01])[None, :])
        new_f.append(np.array([[a, b, len(v) + i]]))
    return adjmap.Mesh(np.vstack(new_v), np.vstack(new_f))


def test_auto_laplacian_as_the_cli_decides():
    few = finned(1)
    with pytest.warns(RuntimeWarning, match="1 non-manifold edges"):
        b = few.basis(10)
    assert b.laplacian == "cotan"
    many = finned(60)  # 60 of ~4 250 edges: above 1 %
    assert many.validate()["non_manifold_edges"] == 60
    assert many.basis(10).laplacian == "robust"
    assert adjmap.read_mesh(FAUST / "tr_reg_000.off").basis(10).laplacian == "cotan"
    cloud = adjmap.Mesh(few.vertices, np.zeros((0, 3), dtype=np.int64))
    assert cloud.basis(10).laplacian == "point-cloud"
    with pytest.raises(adjmap.AdjmapError, match="point cloud"):
        cloud.basis(10, laplacian="cotan")


def test_refused_inputs_as_the_cli_refuses_them():
    """The checks of `adjmap match` (adjmap_pipeline::check_input): a
    degenerate face, an unreferenced vertex, and more non-manifold edges
    than the cotangent Laplacian takes are refused with the problem named,
    before any numerics."""
    m = adjmap.read_mesh(FAUST / "tr_reg_000.off")
    v, f = m.vertices, m.faces.copy()
    f[0, 1] = f[0, 0]
    with pytest.raises(adjmap.AdjmapError, match="1 degenerate faces"):
        adjmap.Mesh(v, f).basis(10)
    extra = adjmap.Mesh(np.vstack([v, [[9.0, 9.0, 9.0]]]), m.faces)
    with pytest.raises(adjmap.AdjmapError, match="1 unreferenced vertices"):
        extra.basis(10)
    with pytest.raises(adjmap.AdjmapError, match=r"60 non-manifold edges .*laplacian=\"robust\""):
        finned(60).basis(10, laplacian="cotan")
    with pytest.warns(RuntimeWarning, match="1 non-manifold edges"):
        assert finned(1).basis(10, laplacian="cotan").laplacian == "cotan"
