"""Interop with pyFM (skipped when pyFM is not installed; CI installs it).

Directions: pyFM's FunctionalMapping(mesh1, mesh2) fits FM_12 : L2(mesh1)
-> L2(mesh2) and reads p2p_21 : mesh2 -> mesh1 from it. With mesh1 = TGT,
mesh2 = SRC that is our C_xy and our p2p."""

import numpy as np
import pytest

import adjmap
from conftest import FAUST

pyfm_mesh = pytest.importorskip("pyFM.mesh")
pyfm_functional = pytest.importorskip("pyFM.functional")


def pyfm_pipeline(tgt_path, src_path, basis=None, k=60):
    """pyFM's README pipeline (WKS, 30x30 fit, no refinement) on mesh1 =
    TGT, mesh2 = SRC; with `basis` = {path: adjmap.Basis} pyFM uses ours
    instead of computing its own with scipy."""
    meshes = []
    for p in (tgt_path, src_path):
        m = pyfm_mesh.TriMesh.load(str(p))
        if basis is not None:
            m.compute_operators()  # pyFM's W and mass, without its eigensolve
            m.eigenvalues = basis[p].evals.copy()
            m.eigenvectors = basis[p].evecs.copy()
        meshes.append(m)
    model = pyfm_functional.FunctionalMapping(meshes[0], meshes[1])
    model.preprocess(n_descr=50, descr_type="WKS", subsample_step=5, k_process=k, k_descr=k)
    # L-BFGS run to its tightest stopping rule, so that its stopping point
    # does not move nearest-neighbour near-ties (at pyFM's defaults, 92 % of
    # the vertices agree and the maps are 0.009 sqrt(area) apart)
    model.fit(
        K=(30, 30), w_descr=1e0, w_lap=1e-2, w_dcomm=1e-1, w_orient=0,
        factr=10, pgtol=1e-12, verbose=False,
    )
    return model.get_p2p(n_jobs=1), model


def test_pyfm_with_our_basis_gives_the_map_it_gets_with_scipys():
    tgt_p, src_p = FAUST / "tr_reg_017.off", FAUST / "tr_reg_003.off"
    ours = {p: adjmap.read_mesh(p).basis(60) for p in (tgt_p, src_p)}
    p2p_scipy, m_scipy = pyfm_pipeline(tgt_p, src_p)
    p2p_ours, m_ours = pyfm_pipeline(tgt_p, src_p, basis=ours)
    # pyFM's own basis (scipy eigsh on pyFM's W, A) is ours: the same
    # eigenvalues, and eigenvectors equal up to sign (|Phi^T A Phi'| = I)
    mesh = m_scipy.mesh1
    np.testing.assert_allclose(mesh.eigenvalues, ours[tgt_p].evals, rtol=1e-7, atol=1e-9)
    overlap = np.abs(ours[tgt_p].evecs[:, :30].T @ (mesh.mass @ mesh.eigenvectors[:, :30]))
    np.testing.assert_allclose(overlap, np.eye(30), atol=1e-5)
    # The same map (the bases differ by column signs, which the fit and the
    # nearest-neighbour search are equivariant to), and |FM_12| entrywise up
    # to L-BFGS's tolerance (measured 2.7e-5).
    assert np.array_equal(p2p_scipy, p2p_ours)
    np.testing.assert_allclose(np.abs(m_scipy.FM_12), np.abs(m_ours.FM_12), atol=1e-3)


def test_directions_match_pyfms():
    """Our C_xy given to pyFM as FM_12 (mesh1 = TGT, mesh2 = SRC, our basis)
    gives back our p2p as pyFM's p2p_21; transposed conventions would not."""
    tgt_p, src_p = FAUST / "tr_reg_017.off", FAUST / "tr_reg_003.off"
    src, tgt = adjmap.read_mesh(src_p), adjmap.read_mesh(tgt_p)
    bs, bt = src.basis(100), tgt.basis(100)
    r = adjmap.match(src, tgt, basis_src=bs, basis_tgt=bt, refine="none", k_init=30)
    m1, m2 = pyfm_mesh.TriMesh.load(str(tgt_p)), pyfm_mesh.TriMesh.load(str(src_p))
    for m, b in ((m1, bt), (m2, bs)):
        m.compute_operators()
        m.eigenvalues, m.eigenvectors = b.evals.copy(), b.evecs.copy()
    model = pyfm_functional.FunctionalMapping(m1, m2)
    model.FM_12 = r.C_xy
    p2p_21 = model.get_p2p(n_jobs=1)
    assert model.FM_12.shape == (30, 30)  # (k2, k1) = (k_src, k_tgt)
    assert np.mean(p2p_21 == r.p2p) > 0.99
    model.FM_12 = r.C_xy.T  # the other convention
    assert np.mean(model.get_p2p(n_jobs=1) == r.p2p) < 0.5
