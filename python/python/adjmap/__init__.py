"""adjmap: shape correspondence with functional maps and their adjoints.

A thin numpy layer over the Rust library of this repository (Huang &
Ovsjanikov, "Adjoint Map Representation for Shape Analysis and Matching",
SGP 2017). Every heavy call releases the GIL and takes ``threads=`` (None:
all cores; results are identical for every thread count).

Directions (the one thing to get right):

- ``match(src, tgt).p2p`` is the pointwise map ``T : SRC -> TGT``:
  ``p2p[i]`` is the TGT vertex matched to SRC vertex ``i`` (``len == n_src``).
  pyFM's ``p2p_21`` for ``FunctionalMapping(mesh1, mesh2)`` is the map
  mesh2 -> mesh1, so ours with ``src = mesh2, tgt = mesh1``.
- ``C_xy`` is ``C_{X,Y} : L2(TGT) -> L2(SRC)`` (``k_src x k_tgt``; X = TGT,
  Y = SRC), the pull-back by ``T``; it transfers functions on TGT to SRC:
  ``f_src_coeffs = C_xy @ f_tgt_coeffs``. This is pyFM's ``FM_12``-style
  matrix for ``mesh1 = TGT, mesh2 = SRC`` (pyFM's ``FM`` maps functions on
  mesh1 to mesh2 and is induced by ``p2p_21``).
- ``p2p_reverse`` (``T' : TGT -> SRC``) is read off the area adjoint
  ``C_xy.T`` (paper eq. 10), ``C_yx`` is its pull-back.

Example::

    import adjmap
    src = adjmap.read_mesh("tr_reg_000.off")
    tgt = adjmap.read_mesh("tr_reg_001.off")
    r = adjmap.match(src, tgt)              # T : SRC -> TGT, the adjmap match default
    r.p2p                                   # (n_src,) int64 indices into tgt
    rep = adjmap.evaluate(r.p2p, src, tgt)  # exact geodesic errors, identity ground truth
    print(rep["mean_geodesic_error"])
"""

from __future__ import annotations

import json
import warnings as _warnings
from dataclasses import dataclass, field
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import _core
from ._core import AdjmapError, Basis

__all__ = [
    "AdjmapError",
    "Basis",
    "Mesh",
    "MatchResult",
    "read_mesh",
    "match",
    "evaluate",
    "wks",
    "hks",
    "adjoint",
    "recover_pointwise",
    "highlight",
]


def _float_array(a, name: str, ndim: int) -> np.ndarray:
    a = np.asarray(a)
    if not (np.issubdtype(a.dtype, np.floating) or np.issubdtype(a.dtype, np.integer)):
        raise TypeError(f"{name}: expected a real numeric array, got dtype {a.dtype}")
    if a.ndim != ndim:
        raise ValueError(f"{name}: expected a {ndim}-d array, got shape {a.shape}")
    return np.ascontiguousarray(a, dtype=np.float64)


def _index_array(a, name: str, ndim: int) -> np.ndarray:
    a = np.asarray(a)
    if a.size == 0 and a.dtype == np.float64:
        a = a.astype(np.int64)  # np.zeros((0, 3)) as "no faces"
    if not np.issubdtype(a.dtype, np.integer):
        raise TypeError(f"{name}: expected an integer array, got dtype {a.dtype}")
    if a.ndim != ndim:
        raise ValueError(f"{name}: expected a {ndim}-d array, got shape {a.shape}")
    if np.issubdtype(a.dtype, np.unsignedinteger) and a.size and a.max() > np.iinfo(np.int64).max:
        raise ValueError(f"{name}: index too large")
    return np.ascontiguousarray(a, dtype=np.int64)


class Mesh:
    """A triangle mesh (``faces`` may be empty: a point cloud).

    ``vertices``: ``(n, 3)`` real array (stored as float64), all finite.
    ``faces``: ``(m, 3)`` integer array of 0-based vertex indices in ``0..n``.
    Both are checked on construction (``TypeError`` for a wrong dtype,
    ``AdjmapError`` -- a ``ValueError`` -- for a wrong shape, a non-finite
    coordinate or an index out of range).
    """

    __slots__ = ("_m",)

    def __init__(self, vertices, faces, name: Optional[str] = None):
        v = _float_array(vertices, "vertices", 2)
        f = _index_array(faces, "faces", 2)
        self._m = _core.Mesh(v, f, name)

    @classmethod
    def _wrap(cls, core_mesh) -> "Mesh":
        m = cls.__new__(cls)
        m._m = core_mesh
        return m

    @property
    def vertices(self) -> np.ndarray:
        """``(n, 3)`` float64 (a copy)."""
        return self._m.vertices

    @property
    def faces(self) -> np.ndarray:
        """``(m, 3)`` int64 (a copy)."""
        return self._m.faces

    @property
    def n_vertices(self) -> int:
        return self._m.n_vertices

    @property
    def n_faces(self) -> int:
        return self._m.n_faces

    @property
    def name(self) -> str:
        """The file it was read from, or ``<array>`` (or the name given)."""
        return self._m.name

    def __repr__(self) -> str:
        return repr(self._m)

    def validate(self) -> dict:
        """The validation report of ``adjmap validate`` as a dict
        (components, boundary loops, non-manifold edges, degenerate faces, ...)."""
        return json.loads(self._m._validate_json())

    def smooth_cloud(self, method: str = "mls") -> "Mesh":
        """A point cloud (a mesh without faces) denoised before its
        Laplacian, as ``adjmap match --cloud-smoothing``: ``"mls"`` moves
        each point onto the least-squares quadric of its 30 nearest
        neighbours; ``"none"`` copies. The points stay in the same order, so
        a map of the result indexes this cloud's points."""
        return Mesh._wrap(self._m.smooth_cloud(method))

    def laplacian(self, laplacian: str = "auto"):
        """``(W, A)``: the stiffness matrix ``W`` (``n x n``, positive
        semi-definite, the cotangent weights or the robust Laplacian's) and
        the lumped mass ``A`` (diagonal), so that ``W phi = lambda A phi``.

        With scipy: ``W`` a ``scipy.sparse.csr_matrix``, ``A`` a
        ``scipy.sparse.diags`` matrix. Without scipy: ``W`` as COO triplets
        ``(values, (rows, cols))`` and ``A`` as the ``(n,)`` diagonal.
        ``laplacian``: ``"auto"`` (as ``adjmap match``: cotangent, robust
        when more than 1 % of the edges are non-manifold, the point-cloud
        Laplacian for a mesh without faces), ``"cotan"`` or ``"robust"``.
        """
        rows, cols, vals, mass = self._m._laplacian(laplacian)
        n = self.n_vertices
        try:
            import scipy.sparse as sp
        except ImportError:
            return (vals, (rows, cols)), mass
        w = sp.csr_matrix((vals, (rows, cols)), shape=(n, n))
        return w, sp.diags(mass).tocsr()

    def basis(
        self,
        k: int,
        mass: str = "lumped",
        laplacian: str = "auto",
        cache: Optional[str] = None,
        threads: Optional[int] = None,
    ) -> Basis:
        """The first ``k`` Laplace-Beltrami eigenpairs, ``Phi^T A Phi = I``.

        Returns a :class:`Basis` (``.evals`` ``(k,)``, ``.evecs`` ``(n, k)``,
        ``.mass`` ``(n,)``), which also unpacks as ``evals, evecs``.
        ``cache``: a directory of cached bases (the ``adjmap`` CLI's
        ``--cache``); the cached basis is bit-identical to a fresh one.
        ``laplacian``: as :meth:`laplacian`; ``.laplacian`` of the result
        says which one was used.
        A residual missed by a harmless margin is a warning, not an error.
        """
        b = self._m.basis(int(k), mass, laplacian, cache, threads)
        for w in b.warnings:
            _warnings.warn(f"{self.name}: eigenbasis: {w}", RuntimeWarning, stacklevel=2)
        return b


def read_mesh(path) -> Mesh:
    """Reads OFF, OBJ, PLY, STL or glTF (a face-less file or XYZ: a point
    cloud, ``n_faces == 0``). Errors name the file and the problem."""
    return Mesh._wrap(_core.read_mesh(str(path)))


@dataclass
class MatchResult:
    """The result of :func:`match`. Directions: ``X = TGT``, ``Y = SRC``."""

    p2p: np.ndarray
    """``(n_src,)`` int64: ``T : SRC -> TGT``, ``p2p[i]`` = TGT vertex of SRC vertex ``i``."""
    p2p_reverse: np.ndarray
    """``(n_tgt,)`` int64: ``T' : TGT -> SRC`` from the area adjoint ``C_xy.T``."""
    C_xy: np.ndarray
    """``(k_src, k_tgt)``: ``C_{X,Y} : L2(TGT) -> L2(SRC)``, the pull-back by ``T``."""
    C_yx: np.ndarray
    """``(k_tgt, k_src)``: ``C_{Y,X} : L2(SRC) -> L2(TGT)``, the pull-back by ``T'``."""
    diagnostics: dict
    """Adjoint-vs-inverse gaps, coverage, bijectivity, round trip, local orientation check."""
    init: dict
    """How the initial map was made (candidates and scores, or the solver report)."""
    stage_seconds: Dict[str, float]
    warnings: List[str] = field(default_factory=list)
    k_init: int = 0
    k_final: int = 0
    landmark_restart: Optional[dict] = None
    """With landmarks: the restart's decision (conformality gap, threshold,
    applied, sizes), as ``summary.json`` ``"landmark_restart"``."""


def match(
    src: Mesh,
    tgt: Mesh,
    method: str = "adjoint",
    refine: str = "zoomout",
    recovery: str = "nn",
    k_init: int = 20,
    k_final: int = 100,
    zoomout_samples: Optional[int] = 1000,
    landmarks=None,
    basis_src: Optional[Basis] = None,
    basis_tgt: Optional[Basis] = None,
    cache: Optional[str] = None,
    threads: Optional[int] = None,
    landmark_restart: str = "auto",
) -> MatchResult:
    """Matches ``src`` to ``tgt``: the pipeline of ``adjmap match`` (same
    options, same map, byte for byte, given the same bases).

    ``method``: ``"adjoint"`` (the paper's adjoint-coupled fit in the
    orientation-aware pipeline; default), ``"standard"``, ``"ergb16"``,
    ``"paper-adjoint"``. ``refine``: ``"zoomout"`` (``k_init -> k_final``),
    ``"icp"``, ``"none"``. ``recovery``: ``"nn"`` or ``"basis-change"``
    (paper section 7; without ZoomOut). ``zoomout_samples``: farthest-point
    samples per shape for ZoomOut (None: all vertices). ``landmarks``:
    ``(m, 2)`` pairs ``(src vertex, tgt vertex)``. ``landmark_restart``
    (``"auto"``, ``"always"``, ``"never"``; ``--landmark-restart``): with
    landmarks, ZoomOut again at every vertex from 40 to 50 with the adjoint
    embedding; ``"auto"`` when the map's conformality gap says the pair is
    not isometric (docs/BENCHMARKS.md "Landmarks on non-isometric pairs").
    Bases: computed (default
    options, ``cache`` when given) unless passed.
    """
    if not isinstance(src, Mesh) or not isinstance(tgt, Mesh):
        raise TypeError("src and tgt must be adjmap.Mesh")
    k = _core._basis_size(method, refine, int(k_init), int(k_final))
    if basis_src is None:
        basis_src = src.basis(k, cache=cache, threads=threads)
    if basis_tgt is None:
        basis_tgt = tgt.basis(k, cache=cache, threads=threads)
    lm = None if landmarks is None else _index_array(landmarks, "landmarks", 2)
    if zoomout_samples is not None and int(zoomout_samples) <= 0:
        raise ValueError("zoomout_samples: must be positive, or None for all vertices")
    d = _core._match(
        src._m,
        tgt._m,
        basis_src,
        basis_tgt,
        method,
        refine,
        recovery,
        int(k_init),
        int(k_final),
        None if zoomout_samples is None else int(zoomout_samples),
        lm,
        threads,
        str(landmark_restart),
    )
    for w in d["warnings"]:
        _warnings.warn(w, RuntimeWarning, stacklevel=2)
    return MatchResult(
        p2p=d["p2p"],
        p2p_reverse=d["p2p_reverse"],
        C_xy=d["C_xy"],
        C_yx=d["C_yx"],
        diagnostics=json.loads(d["diagnostics"]),
        init=json.loads(d["init"]),
        stage_seconds=dict(d["stage_seconds"]),
        warnings=list(d["warnings"]),
        k_init=d["k_init"],
        k_final=d["k_final"],
        landmark_restart=json.loads(d["landmark_restart"]),
    )


def _pairs(gt, n_src: int, name: str) -> np.ndarray:
    g = np.asarray(gt)
    if g.ndim == 1:  # dense: gt[i] = tgt vertex of src vertex i
        if len(g) != n_src:
            raise ValueError(f"{name}: a 1-d ground truth needs n_src = {n_src} entries, got {len(g)}")
        g = np.stack([np.arange(n_src), _index_array(g, name, 1)], axis=1)
    return _index_array(g, name, 2)


def evaluate(
    p2p,
    src: Mesh,
    tgt: Mesh,
    gt=None,
    samples: int = 1000,
    sym_gt=None,
    p2p_reverse=None,
    threads: Optional[int] = None,
) -> dict:
    """Exact-geodesic evaluation of ``p2p : SRC -> TGT`` (the report of
    ``adjmap eval``: mean geodesic error in units of sqrt(area(TGT)),
    accuracy curve, AUC, ...). ``gt``: None (identity; same vertex count),
    ``(n_src,)`` TGT indices, or ``(m, 2)`` pairs ``(src, tgt)``.
    ``samples``: farthest-point samples of SRC (0: all). A TGT point cloud is
    evaluated with k-NN graph geodesics (approximate)."""
    if gt is None:
        if src.n_vertices != tgt.n_vertices:
            raise ValueError("gt=None means the identity, which needs the same vertex count")
        gt = np.arange(src.n_vertices)
    g = _pairs(gt, src.n_vertices, "gt")
    s = None if sym_gt is None else _pairs(sym_gt, src.n_vertices, "sym_gt")
    back = None if p2p_reverse is None else _index_array(p2p_reverse, "p2p_reverse", 1)
    out = _core._evaluate(
        _index_array(p2p, "p2p", 1), src._m, tgt._m, g, int(samples), s, back, threads
    )
    return json.loads(out)


def wks(basis: Basis, n_energies: int = 100) -> np.ndarray:
    """Wave kernel signature ``(n, n_energies)`` (pyFM's defaults)."""
    return _core.wks(basis, int(n_energies))


def hks(basis: Basis, times: Optional[Sequence[float]] = None, n_times: int = 100) -> np.ndarray:
    """Heat kernel signature ``(n, len(times))``; ``times=None``: ``n_times``
    log-spaced times (Sun et al.)."""
    return _core.hks(basis, None if times is None else [float(t) for t in times], int(n_times))


def adjoint(C, basis_x: Basis, basis_y: Basis, kind: str = "area") -> np.ndarray:
    """The adjoint of ``C = C_{X,Y} : L2(X) -> L2(Y)`` (``(k_y, k_x)``):
    ``"area"`` gives ``C.T`` (paper eq. 10 in LB bases), ``"conformal"``
    gives ``pinv(Delta_X) C.T Delta_Y``; shape ``(k_x, k_y)``. Equal to the
    inverse map exactly when the map is area-preserving (resp. conformal)."""
    return _core.adjoint(_float_array(C, "C", 2), basis_x, basis_y, kind)


def recover_pointwise(C, basis_x: Basis, basis_y: Basis, threads: Optional[int] = None) -> np.ndarray:
    """Paper section 7: the pointwise map ``T : Y -> X`` (``(n_y,)`` indices
    of X) from ``C = C_{X,Y}`` (``(k_y, k_x)``, induced by ``T``) by the
    adjoint-driven change of basis."""
    return _core.recover_pointwise(_float_array(C, "C", 2), basis_x, basis_y, threads)


def highlight(
    bases: Sequence[Basis],
    maps: Mapping[Tuple[int, int], np.ndarray],
    m: Optional[int] = None,
    n_functions: int = 5,
    inner_product: str = "area",
) -> dict:
    """Algorithm 1: functions consistent under the maps but not under their
    adjoints -- the jointly deformed regions of a collection.

    ``maps[(i, j)]``: the pointwise map ``S_i -> S_j`` (``(n_i,)`` indices of
    ``S_j``, e.g. ``match(shapes[i], shapes[j]).p2p``) for every ordered
    pair ``i != j``. ``m``: basis size used (default: the smallest ``k``).
    Returns ``scores`` (descending), ``map_inconsistency``, ``epsilon``,
    ``k`` and ``functions`` (``functions[i]``: ``(n_i, n_functions)``
    vertex values on shape ``i``)."""
    bases = list(bases)
    if len(bases) < 2:
        raise ValueError("highlight needs at least 2 shapes")
    if m is None:
        m = min(b.k for b in bases)
    mm = {(int(i), int(j)): _index_array(v, f"maps[({i}, {j})]", 1) for (i, j), v in maps.items()}
    rep, funcs = _core._highlight(bases, mm, int(m), int(n_functions), inner_product)
    out = json.loads(rep)
    out["functions"] = funcs
    return out
