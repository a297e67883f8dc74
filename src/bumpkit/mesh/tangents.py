"""MikkTSpace-compatible tangent frames, vectorised (docs/lecture/05-bump-mapping.md#53-tangent-space).

The tangent frame of a normal map must be the one its baker used, and MikkTSpace (Morten
S. Mikkelsen, 2011; Blender, Unity, Unreal, xNormal, and glTF 2.0 when a mesh has no
TANGENT) is the one they share. This module follows its reference implementation step
by step, with numpy operations over all triangles at once:

1. **Weld** corners with exactly equal position, normal and texture coordinate.
2. **Per triangle**, with edges ``d1 = p1 - p0``, ``d2 = p2 - p0`` and texture-coordinate
   differences ``(Δs1, Δv1)``, ``(Δs2, Δv2)``, the unnormalised tangent and bitangent
   ``os = Δv2 d1 - Δv1 d2``, ``ot = -Δs2 d1 + Δs1 d2`` and the doubled signed texture area
   ``A = Δs1 Δv2 - Δv1 Δs2``. ``A > 0`` marks the triangle *orientation preserving*;
   ``os`` is stored as ``sign(A) os / |os|`` (the direction of dP/ds). Triangles with
   ``A = 0`` or a zero ``os`` or ``ot`` ("group with any") contribute nothing and take the
   orientation of their neighbours. Triangles with two equal corner positions are
   degenerate and left out.
3. **Groups**: at each welded vertex, the triangles around it that are joined across
   edges and have the same orientation form a group (mirrored UV islands split here).
4. **Per group**, the tangent is the normalised sum of each member's ``os`` made
   orthogonal to the vertex normal (``os - n (n · os)``, normalised), weighted by the
   triangle's angle at the vertex, measured between the two edges projected onto the
   tangent plane. The handedness is ``w = +1`` for orientation-preserving groups, else
   ``-1``; the bitangent is ``w · cross(n, t)``.
5. Degenerate triangles' corners copy the frame of the first good corner at the same
   welded vertex.

**Texture orientation.** bumpkit's (and glTF's) t grows downwards (t = 0 is the image's
top row) while MikkTSpace is fed the bottom-up ``v = 1 - t``, as Blender and the glTF
exporters do, so that the bitangent points up the image: the +Y of an OpenGL-convention
normal map. On an upright texture ``w = +1``; where UVs are mirrored, ``w = -1``.

**Where this differs from the reference**, on purpose: (a) where the reference leaves a
corner with a zero tangent (every contribution vanished) or with its placeholder (1, 0, 0)
(a corner on no good triangle), this gives a unit tangent orthogonal to the normal: the x
axis made orthogonal to n, or the coordinate axis least aligned with n; never a zero
vector or NaN. Placeholders keep the reference's handedness, which in glTF's orientation
is w = +1. (b) The reference resolves "group with any" triangles in triangle order (the
first group to reach one fixes its orientation); here each connected patch of them takes
the orientation of the lowest-numbered good triangle bordering it. (c) The angular
threshold is the reference default (180°), so groups are never split by angle. Results
agree with the reference wherever it does not depend on triangle order.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from bumpkit.errors import InputError
from bumpkit.i18n import N_, Text
from bumpkit.mesh.mesh import Mesh
from bumpkit.mesh.topology import connected_components, pair_edges, weld

_FLT_MIN = np.float32(np.finfo(np.float32).tiny)
_CHUNK = 1 << 16
"""Triangles per block of the per-corner geometry: small blocks stay in cache and reuse
memory instead of touching fresh pages."""


@dataclass(frozen=True)
class CornerTangents:
    """Tangents per triangle corner, before vertices are split.

    ``tangents`` (M, 3, 4) float32: xyz unit, w = ±1. ``frame`` (M, 3) int64: corners
    with equal ``frame`` have bitwise equal tangents (the MikkTSpace group, or the
    fallback frame of a welded vertex), so splitting compares ids, not floats.
    """

    tangents: np.ndarray
    frame: np.ndarray


@dataclass(frozen=True)
class TangentSplit:
    """A mesh's vertices split so that each carries one tangent.

    ``source`` (K,) int64: the input vertex each output vertex copies; output vertices
    ``0..N-1`` are the input vertices in order (``source[:N] == arange(N)``) and the
    ``K - N`` added ones follow. ``indices`` (M, 3) uint32 refer to output vertices;
    ``tangents`` (K, 4) float32.
    """

    source: np.ndarray
    indices: np.ndarray
    tangents: np.ndarray
    input_count: int

    @property
    def added(self) -> int:
        """How many vertices were added by splitting."""
        return len(self.source) - self.input_count


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot products along the last axis (of length 3)."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


def _normalize_safe(v: np.ndarray) -> np.ndarray:
    """``v / |v|`` where ``|v| > FLT_MIN``, else ``v`` unchanged (the reference's rule)."""
    length = np.sqrt(_dot(v, v))
    inverse = np.divide(np.float32(1), length, out=np.ones_like(length), where=length > _FLT_MIN)
    return v * inverse[..., None]


def fallback_tangents(normals: np.ndarray) -> np.ndarray:
    """A unit tangent orthogonal to each normal: the x axis made orthogonal to ``n``,
    or, where ``n`` is within about 6° of ±x, the coordinate axis least aligned with ``n``.
    A zero normal gets (1, 0, 0)."""
    n = _normalize_safe(np.asarray(normals, dtype=np.float32).reshape(-1, 3))
    axis = np.zeros_like(n)
    axis[:, 0] = 1.0
    t = axis - n * n[:, :1]
    weak = np.einsum("ij,ij->i", t, t) < 0.01
    if weak.any():
        least = np.argmin(np.abs(n[weak]), axis=1)
        other = np.zeros((int(weak.sum()), 3), dtype=np.float32)
        other[np.arange(len(least)), least] = 1.0
        t[weak] = other - n[weak] * np.einsum("ij,ij->i", n[weak], other)[:, None]
    return _normalize_safe(t)


def corner_tangents(positions: np.ndarray, normals: np.ndarray, uvs: np.ndarray, indices: np.ndarray) -> CornerTangents:
    """MikkTSpace tangents for every triangle corner (see the module notes).

    Parameters
    ----------
    positions, normals
        (N, 3); normals should be unit length (they are normalised here for projection).
    uvs
        (N, 2) in bumpkit's orientation (t = 0 at the top of the image).
    indices
        (M, 3) triangles, counter-clockwise.
    """
    pos = np.asarray(positions, dtype=np.float32)
    nrm = _normalize_safe(np.asarray(normals, dtype=np.float32))
    uv = np.asarray(uvs, dtype=np.float32)
    tri = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    m = len(tri)
    corners = 3 * m

    p = np.take(pos, tri, axis=0)                    # (M, 3 corners, xyz)
    good = ~(_same_point(p[:, 0], p[:, 1]) | _same_point(p[:, 0], p[:, 2]) | _same_point(p[:, 1], p[:, 2]))
    face_os, preserving, usable = _face_tangents(p, np.take(uv, tri, axis=0))
    del p
    contributes = good & usable
    any_group = good & ~usable

    # each corner's contribution, in blocks that stay in cache
    weighted = np.empty((m, 3, 3), dtype=np.float32)
    for lo in range(0, m, _CHUNK):
        block = slice(lo, lo + _CHUNK)
        _weighted_corner_tangents(pos, nrm, tri[block], face_os[block], contributes[block], weighted[block])

    vertex_id, vertex_count = weld(positions, normals, uvs)
    wtri = np.take(vertex_id, tri)
    partner = pair_edges(wtri, good)
    orientation = _resolve_any_orientation(preserving, any_group, good, partner)
    label = _corner_groups(partner, orientation).reshape(-1)

    # number the groups 0..G-1 (a component's label is its smallest corner id)
    root = label == np.arange(corners)
    groups = int(np.count_nonzero(root))
    group = np.take(np.cumsum(root) - 1, label)
    weighted = weighted.reshape(-1, 3)
    total = np.empty((groups, 3), dtype=np.float32)
    for k in range(3):
        total[:, k] = np.bincount(group, weights=weighted[:, k], minlength=groups)
    has_members = np.bincount(group, weights=np.repeat(contributes, 3), minlength=groups) > 0
    frame_tangent = _normalize_safe(total)

    # corners of a group with contributions get its frame; the others (the reference's
    # untouched placeholders, and degenerate triangles) are filled in below
    in_group = np.take(has_members, group) & np.repeat(good, 3)
    out = np.zeros((corners, 4), dtype=np.float32)
    out[:, :3] = np.take(frame_tangent, group, axis=0)
    out[~in_group, :3] = 0.0
    # w of the placeholders is the reference's "not orientation preserving" in glTF's
    # texture orientation (the sign glTF pipelines store): +1
    out[:, 3] = np.where(np.repeat(orientation, 3) | ~in_group, 1.0, -1.0)
    frame = np.where(in_group, group, -1)
    _copy_from_good_corners(out, frame, wtri, good, vertex_count)
    # no zero vector: a unit tangent orthogonal to n, one frame per (welded vertex, w)
    empty = _dot(out[:, :3], out[:, :3]) <= _FLT_MIN
    if empty.any():
        out[empty, :3] = fallback_tangents(nrm[tri.reshape(-1)[empty]])
        frame[empty] = groups + 2 * wtri.reshape(-1)[empty] + (out[empty, 3] > 0)
    return CornerTangents(out.reshape(m, 3, 4), frame.reshape(m, 3))


def _same_point(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Rows of (k, 3) arrays that are exactly equal."""
    return (a[:, 0] == b[:, 0]) & (a[:, 1] == b[:, 1]) & (a[:, 2] == b[:, 2])


def _weighted_corner_tangents(pos, nrm, tri, face_os, contributes, out) -> None:
    """Each corner's contribution to its group (writes ``out``, (k, 3, 3)).

    The triangle's tangent made orthogonal to the vertex normal and normalised, times the
    corner's angle between its two edges projected onto the tangent plane (zero for
    triangles that do not contribute). With unit ``n``, projecting ``v`` gives
    ``v' = v - n (n · v)`` and ``|v'|² = |v|² - (n · v)²``, so both normalisations come
    from dot products: for the edges ``e`` (to the next corner) and ``b`` (from the
    previous one), ``cos θ = ((n · b)(n · e) - b · e) / (|b'| |e'|)``; a zero projected
    edge gives cos θ = 0, as the reference's safe normalisation does.
    """
    p = np.take(pos, tri, axis=0)
    n = np.take(nrm, tri, axis=0)
    edge = np.take(p, [1, 2, 0], axis=1) - p
    back = np.take(edge, [2, 0, 1], axis=1)
    ne, nb = _dot(n, edge), _dot(n, back)
    length2 = (_dot(edge, edge) - ne * ne) * (_dot(back, back) - nb * nb)
    cosine = np.divide(nb * ne - _dot(back, edge), np.sqrt(np.maximum(length2, 0)),
                       out=np.zeros_like(ne), where=length2 > _FLT_MIN)
    angle = np.arccos(np.clip(cosine, -1.0, 1.0))
    angle *= contributes[:, None]
    face = face_os[:, None, :]
    along = _dot(n, face)
    projected2 = _dot(face, face) - along * along
    scale = np.divide(angle, np.sqrt(np.maximum(projected2, 0)), out=np.zeros_like(angle),
                      where=projected2 > _FLT_MIN)
    np.einsum("ik,ij->ijk", face_os, scale, out=out)
    out -= n * (scale * along)[..., None]


def _face_tangents(p: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per triangle: unit dP/ds (``sign(A) os / |os|``), orientation (A > 0) and whether
    it is a good ("not group with any") triangle, in the reference's float32 arithmetic.

    MikkTSpace is fed ``v = 1 - t``, so its Δv is -Δt: its ``os`` and signed area ``A``
    are the negatives of the ones computed with t, and ``ot`` is unchanged.
    """
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    ds1, dt1 = t[:, 1, 0] - t[:, 0, 0], t[:, 1, 1] - t[:, 0, 1]
    ds2, dt2 = t[:, 2, 0] - t[:, 0, 0], t[:, 2, 1] - t[:, 0, 1]
    area = -(ds1 * dt2 - dt1 * ds2)
    os_ = dt1[:, None] * d2 - dt2[:, None] * d1
    ot = ds1[:, None] * d2 - ds2[:, None] * d1
    preserving = area > 0
    has_area = np.abs(area) > _FLT_MIN
    len_os = np.sqrt(_dot(os_, os_))
    len_ot = np.sqrt(_dot(ot, ot))
    sign = np.where(preserving, np.float32(1), np.float32(-1))
    scale = np.divide(sign, len_os, out=np.zeros_like(len_os), where=has_area & (len_os > _FLT_MIN))
    abs_area = np.where(has_area, np.abs(area), np.float32(1))
    with np.errstate(over="ignore"):
        usable = has_area & (len_os / abs_area > _FLT_MIN) & (len_ot / abs_area > _FLT_MIN)
    return os_ * scale[:, None], preserving, usable


def _corner_groups(partner: np.ndarray, orientation: np.ndarray) -> np.ndarray:
    """(M, 3) group label per corner: the corners around one welded vertex that are
    joined across shared edges by triangles of the same orientation."""
    m = len(partner)
    edge = np.arange(3 * m, dtype=np.int64)
    other = partner.reshape(-1)
    corner_orientation = np.repeat(orientation, 3)
    link = (other > edge) & (corner_orientation == np.take(corner_orientation, np.maximum(other, 0)))
    edge, other = edge[link], other[link]
    # edge c of a triangle runs from its corner c to the next corner; the partner edge runs
    # the other way, so the corners at the two ends pair up crosswise
    next_corner = np.arange(3 * m, dtype=np.int64) + np.tile(np.array([1, 1, -2]), m)
    ends_a = np.concatenate([edge, np.take(next_corner, edge)])
    ends_b = np.concatenate([np.take(next_corner, other), other])
    return connected_components(3 * m, ends_a, ends_b).reshape(m, 3)


def _resolve_any_orientation(preserving, any_group, good, partner) -> np.ndarray:
    """Orientation per triangle; each patch of "group with any" triangles takes that of
    the lowest-numbered good triangle bordering it (its own where none does)."""
    orientation = preserving.copy()
    if not any_group.any():
        return orientation
    m = len(preserving)
    f = np.repeat(np.arange(m), 3)
    g = partner.reshape(-1) // 3
    has = partner.reshape(-1) >= 0
    f, g = f[has], g[has]
    inside = any_group[f] & any_group[g]
    patch = connected_components(m, f[inside], g[inside])
    border = any_group[f] & good[g] & ~any_group[g]
    best = np.full(m, m, dtype=np.int64)
    np.minimum.at(best, patch[f[border]], g[border])
    chosen = best[patch]
    adopt = any_group & (chosen < m)
    orientation[adopt] = preserving[chosen[adopt]]
    return orientation


def _first_index(values: np.ndarray, positions: np.ndarray, count: int) -> np.ndarray:
    """For each value in ``0..count-1``, the smallest of ``positions`` where it occurs (-1 if none)."""
    first = np.full(count, np.iinfo(np.int64).max, dtype=np.int64)
    np.minimum.at(first, values, positions)
    first[first == np.iinfo(np.int64).max] = -1
    return first


def _copy_from_good_corners(out, frame, wtri, good, vertex_count) -> None:
    """Degenerate triangles' corners take the frame of the first good corner at their
    welded vertex (the reference's ``DegenEpilogue``)."""
    if good.all():
        return
    flat = wtri.reshape(-1)
    good_corner = np.nonzero(np.repeat(good, 3))[0]
    first = _first_index(flat[good_corner], good_corner, vertex_count)
    bad = np.nonzero(~np.repeat(good, 3))[0]
    source = first[flat[bad]]
    found = source >= 0
    out[bad[found]] = out[source[found]]
    frame[bad[found]] = frame[source[found]]


def split_vertices(indices: np.ndarray, corners: CornerTangents, vertex_count: int,
                   normals: np.ndarray | None = None) -> TangentSplit:
    """Give each vertex one tangent, duplicating vertices whose corners disagree.

    Input vertex ``v`` keeps its index and the tangent of its first corner (in triangle
    order); corners with another tangent get a new vertex (appended in order of first
    use), and corners with bitwise equal tangents share one. Vertices no triangle uses
    keep their index with :func:`fallback_tangents` of ``normals`` (else (1, 0, 0)), w = +1.
    """
    tri = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    vert = tri.reshape(-1)
    tangents = corners.tangents.reshape(-1, 4)
    frame = corners.frame.reshape(-1)
    # the common case first: every vertex's corners share one frame, nothing splits (any
    # corner may then write the vertex's tangent: they are all equal)
    frame_of_vertex = np.full(vertex_count, -1, dtype=np.int64)
    frame_of_vertex[vert] = frame
    if np.array_equal(np.take(frame_of_vertex, vert), frame):
        out = np.empty((vertex_count, 4), dtype=np.float32)
        out[:] = (1.0, 0.0, 0.0, 1.0)
        unused = np.nonzero(frame_of_vertex < 0)[0]
        if normals is not None and len(unused):
            out[unused, :3] = fallback_tangents(np.asarray(normals)[unused])
        out[vert] = tangents
        return TangentSplit(np.arange(vertex_count, dtype=np.int64), tri.astype(np.uint32), out, vertex_count)
    span = np.int64(int(frame.max()) + 1 if len(frame) else 1)
    unique_key, first_corner, inverse = np.unique(vert * span + frame, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    owner = unique_key // span
    unique_tangent = tangents[first_corner]

    # different frame ids with bitwise equal tangents at one vertex share one vertex
    shared = np.zeros(len(owner), dtype=bool)
    shared[1:] = owner[1:] == owner[:-1]
    if shared.any():
        rows = np.nonzero(np.isin(owner, owner[shared]))[0]
        table = np.concatenate([owner[rows, None].astype(np.uint64),
                                unique_tangent[rows].view(np.uint32).astype(np.uint64)], axis=1)
        _, first, back = np.unique(table, axis=0, return_index=True, return_inverse=True)
        merged_into = np.arange(len(owner))
        merged_into[rows] = rows[first[back.reshape(-1)]]
        inverse = merged_into[inverse]

    # the entry of each vertex's first corner keeps the vertex's index; others are added
    corner_order = np.arange(len(vert), dtype=np.int64)
    first_use = _first_index(inverse, corner_order, len(owner))
    first_corner_of_vertex = _first_index(vert, corner_order, vertex_count)
    entry_index = np.full(len(owner), -1, dtype=np.int64)
    used = np.nonzero(first_corner_of_vertex >= 0)[0]
    entry_index[inverse[first_corner_of_vertex[used]]] = used
    extra = np.nonzero((entry_index < 0) & (first_use >= 0))[0]
    extra = extra[np.argsort(first_use[extra], kind="stable")]
    entry_index[extra] = vertex_count + np.arange(len(extra))

    out = np.empty((vertex_count + len(extra), 4), dtype=np.float32)
    out[:vertex_count] = (1.0, 0.0, 0.0, 1.0)
    unused = np.nonzero(first_corner_of_vertex < 0)[0]
    if normals is not None and len(unused):
        out[unused, :3] = fallback_tangents(np.asarray(normals)[unused])
    live = entry_index >= 0
    out[entry_index[live]] = unique_tangent[live]
    source = np.concatenate([np.arange(vertex_count, dtype=np.int64), owner[extra]])
    return TangentSplit(source, entry_index[inverse].reshape(-1, 3).astype(np.uint32), out, vertex_count)


def generate_tangents(mesh: Mesh) -> Mesh:
    """The mesh with MikkTSpace tangents, vertices split where corners disagree.

    Existing tangents are replaced; use :func:`ensure_tangents` to keep supplied ones.
    """
    corners = corner_tangents(mesh.positions, mesh.normals, mesh.uvs, mesh.indices)
    split = split_vertices(mesh.indices, corners, mesh.vertex_count, mesh.normals)
    src = split.source
    return replace(mesh, positions=mesh.positions[src], normals=mesh.normals[src], uvs=mesh.uvs[src],
                   indices=split.indices, tangents=split.tangents,
                   colors=mesh.colors[src] if mesh.colors is not None else None,
                   uvs1=mesh.uvs1[src] if mesh.uvs1 is not None else None,
                   deformation=mesh.deformation.rows(src) if mesh.deformation is not None else None)


def ensure_tangents(mesh: Mesh, *, source: str | os.PathLike[str] | None = None) -> Mesh:
    """The mesh itself if it has tangents (supplied tangents are never recomputed),
    else the mesh with generated ones (:func:`generate_tangents`).

    Raises
    ------
    InputError
        ``"<source>: mesh 'X' has no TEXCOORD_0 ..."`` when the mesh has no texture
        coordinates (``Mesh.has_uvs`` is false), so no tangent frame can be made.
    """
    if mesh.tangents is not None:
        return mesh
    if not mesh.has_uvs:
        where = os.fspath(source) if source is not None else "mesh"
        what = (Text(N_("texture coordinates (no vt in the faces)")) if Path(where).suffix.lower() == ".obj"
                else Text(N_("TEXCOORD_0 (texture coordinates)")))
        raise InputError(Text(N_("{where}: mesh {mesh} has no {what}, so it has no tangent frame for normal, bump or "
                                 "parallax mapping"), where=where, mesh=repr(mesh.name), what=what))
    return generate_tangents(mesh)
