"""Compiled queries of the whole body against the scene at one posture: what the movement
generator checks at every step (hand-object contact, arm/hand-table penetration)."""

from __future__ import annotations

import numba as nb
import numpy as np

from ilgm.body.kinematics import _fk, _segments
from ilgm.world.sdf import segment_gap


@nb.njit(cache=True)
def body_gaps(
    q,
    parent,
    offset,
    axis,
    base,
    seg_joint,
    seg_start,
    seg_end,
    seg_radius,
    hand_segs,
    table_segs,
    okind,
    ocenter,
    orot,
    oplanes,
    overts,
    ofaces,
    odims,
    has_table,
    tkind,
    tcenter,
    trot,
    tplanes,
    tverts,
    tfaces,
    tdims,
):
    """Gaps of the hand segments to the object (with contact points and inward normals) and of
    the `table_segs` segments to the table (+inf without a table, and for segments not asked
    about: the caller keeps their earlier values). Also returns the frames and segments."""
    rot, pos = _fk(q, parent, offset, axis, base)
    segs = _segments(rot, pos, seg_joint, seg_start, seg_end)
    ns = seg_joint.shape[0]
    ogap = np.full(ns, np.inf)
    opoint = np.zeros((ns, 3))
    onormal = np.zeros((ns, 3))
    for k in range(hand_segs.shape[0]):
        i = hand_segs[k]
        g, _t, p, n = segment_gap(
            segs[i, 0],
            segs[i, 1],
            seg_radius[i],
            okind,
            ocenter,
            orot,
            oplanes,
            overts,
            ofaces,
            odims,
        )
        ogap[i] = g
        opoint[i] = p
        onormal[i] = n
    tgap = np.full(ns, np.inf)
    if has_table:
        for k in range(table_segs.shape[0]):
            i = table_segs[k]
            g, _t, _p, _n = segment_gap(
                segs[i, 0],
                segs[i, 1],
                seg_radius[i],
                tkind,
                tcenter,
                trot,
                tplanes,
                tverts,
                tfaces,
                tdims,
            )
            tgap[i] = g
    return ogap, opoint, onormal, tgap, rot, pos, segs
