"""Loads at or above buckling: bad input, reported at the offending load.

A structure whose preloads (beam-column compression, preloads acting on
rigid bodies through their attachments) make it unstable has modes with
omega^2 < 0; one exactly at buckling has an extra omega = 0 mode.  Neither is
a hard structure to analyse: the spec asks for a structure that does not
exist, so these are :class:`flexnet.SpecError` located at the load of the
members involved in the unstable mode(s).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import SpecError

__all__ = ["preloaded_elements", "unstable_error", "check_not_at_buckling"]


def preloaded_elements(model):
    """Elements whose preload can destabilise the structure.

    Returns
    -------
    list of Element
        Beam-columns in compression and rigid bodies carrying preloads of
        attached members, in spec order.
    """
    out = []
    for el in model.elements:
        if el.kind == "beam_column" and getattr(el, "compression", 0.0) > 0.0:
            out.append(el)
        elif el.kind == "rigid_body" and el.values.get("_preloads"):
            out.append(el)
    return out


def _load_pos(model, el):
    """Position of an element's load in the spec (its ``compression``), and
    the parameters that value came from."""
    spec_el = next((e for e in model.spec.elements if e.name == el.name), None)
    key = "compression" if el.kind == "beam_column" else "attach"
    pos = spec_el.field_pos.get(key, el.where) if spec_el is not None else el.where
    origin = ""
    raw = next((e for e in model.spec.spec.elements if e.name == el.name), None)
    value = raw.values.get(key) if raw is not None else None
    if value is not None and getattr(value, "names", None):
        origin = f" ({model.spec.env.explain(value.names)})"
    return pos, origin


def _element_dofs(model, el):
    nodes = list(el.nodes) + list(getattr(el, "attached", ()))
    return np.concatenate([model.geometry.dofs(n) for n in nodes])


def _involved(system, w2, candidates):
    """Candidates taking part in the modes with omega^2 < 0, most involved first.

    A member buckling between its own nodes is counted by its clamped count
    J0; a mode through the nodes shows in the negative eigenvectors of K.
    """
    model = system.model
    own = [el for el in candidates if el.kind == "beam_column"
           and type(el).group([el]).count(w2) > 0]
    if own:
        return own
    if system.n == 0:
        return candidates
    k = system.matrix_w2(w2)
    k = np.asarray(k.toarray() if hasattr(k, "toarray") else k).real
    vals, vecs = np.linalg.eigh(0.5 * (k + k.T))
    neg = vecs[:, vals < 0]
    if neg.shape[1] == 0:   # only member-internal modes of non-candidates
        return candidates
    full = np.asarray(system.T @ neg)
    share = {el.name: float(np.linalg.norm(full[_element_dofs(model, el)])) for el in candidates}
    top = max(share.values(), default=0.0)
    picked = [el for el in candidates if share[el.name] > 1e-3 * top]
    return sorted(picked, key=lambda el: -share[el.name]) or candidates


def _error(model, involved, what):
    first = involved[0]
    pos, origin = _load_pos(model, first)
    names = ", ".join(f"{el.kind} '{el.name}'" for el in involved)
    load = (f"compression {first.compression:g}" if first.kind == "beam_column"
            else "the preloads of its attached members")
    msg = (f"{first.kind} '{first.name}': {load}{origin} puts the structure {what} "
           f"(members involved: {names}); lower the load")
    if pos is not None and hasattr(pos, "error"):
        return pos.error(msg)
    return SpecError(msg, model.file)


def unstable_error(system, count, w2) -> SpecError:
    """The error for ``count`` modes with omega^2 < 0 found at ``w2`` < 0.

    Parameters
    ----------
    system : flexnet.assembly.System
    count : int
        Wittrick-Williams count at ``w2`` (modes with omega^2 below it).
    w2 : float
        The negative omega^2 sampled.

    Returns
    -------
    SpecError
        Located at the load of the most involved preloaded member.
    """
    model = system.model
    candidates = preloaded_elements(model)
    what = f"above buckling: {count} mode(s) with omega^2 < 0"
    if not candidates:
        return SpecError(f"the structure is unstable under its preloads: {count} mode(s) "
                         "with omega^2 < 0", model.file)
    return _error(model, _involved(system, w2, candidates), what)


_PRELOADS = {"beam_column": "compression", "string": "tension"}
RELIEF = 1e-4   # relative lowering of all preloads that moves a buckled mode off 0


def _relieved(model, factor=1.0 - RELIEF):
    """The same model with every preload (compression, tension) times ``factor``.

    All preloads are scaled together, so self-equilibrated ones (a frame
    whose booms carry the membrane tension) stay in equilibrium and its rigid
    modes stay at zero; a mode held at zero only by a load at buckling moves
    to omega ~ sqrt(RELIEF) times its scale.
    """
    from ..model import Model
    spec = model.spec
    elements = tuple(
        dataclasses.replace(e, values=dict(e.values, **{
            _PRELOADS[e.kind]: factor * e.values[_PRELOADS[e.kind]]}))
        if e.kind in _PRELOADS and _PRELOADS[e.kind] in e.values else e
        for e in spec.elements)
    return Model(dataclasses.replace(spec, elements=elements))


def check_not_at_buckling(system, floor, rigid):
    """Raise SpecError if compression adds omega = 0 modes (a load at buckling).

    Parameters
    ----------
    system : flexnet.assembly.System
    floor : float
        Frequencies below this count as zero.
    rigid : int
        Zero-frequency modes of ``system`` under its loads.
    """
    model = system.model
    compressed = [el for el in model.elements
                  if el.kind == "beam_column" and el.compression > 0.0]
    if not rigid or not compressed:
        return
    from ..assembly import System
    relieved = System(_relieved(model), system.T, system.labels, dense=system.dense)
    rigid0 = relieved.sample(floor * floor).count
    if rigid > rigid0:
        extra = rigid - rigid0
        # the modes the load adds are at omega ~ 0: find who takes part from
        # K just below zero, where they are (numerically) negative or tiny
        involved = [el for el in compressed if type(el).group([el]).count(floor * floor) > 0]
        if not involved:
            k = system.matrix_w2(0.0)
            k = np.asarray(k.toarray() if hasattr(k, "toarray") else k).real
            vals, vecs = np.linalg.eigh(0.5 * (k + k.T))
            low = vecs[:, np.argsort(np.abs(vals))[:extra]]
            full = np.asarray(system.T @ low)
            share = {el.name: float(np.linalg.norm(full[_element_dofs(model, el)]))
                     for el in compressed}
            top = max(share.values())
            involved = sorted((el for el in compressed if share[el.name] > 1e-3 * top),
                              key=lambda el: -share[el.name])
        raise _error(model, involved,
                     f"at buckling: {extra} mode(s) at omega = 0 that leave zero when "
                     "the preloads are lowered")
