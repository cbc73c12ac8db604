"""The built structure: graph, elements, DOF numbering, constraints, ports.

Every node has the spec's active DOFs (a subset of ux uy uz rx ry rz).  All
constraints (supports, nodes attached to rigid bodies, DOF directions that no
element gives stiffness or inertia to, and a port's sensor for the zeros) are
one mechanism: a sparse map ``T`` from independent to full DOFs,
``u_full = T q``, so the reduced dynamic stiffness is ``T^T K(s) T``.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass, replace

import networkx as nx
import numpy as np
import scipy.sparse as sp

from .elements import REGISTRY
from .elements.base import DOF_NAMES, ElementError, Geometry
from .elements.line import LineElement, MissingProperty
from .errors import SpecError

_GROUND = object()  # stands for the ground in the connectivity graph
_NEEDS = {"axial": "EA", "torsion": "GJ", "bend_z": "EIz (or EI)", "bend_y": "EIy (or EI)"}


@dataclass(frozen=True)
class Port:
    """Actuator and sensor of a transfer function, as full-DOF vectors.

    ``G(s) = sensor . u`` for a unit actuator input, ``u = K(s)^-1 actuator``.
    """

    name: str
    actuator: np.ndarray
    sensor: np.ndarray

    @property
    def colocated(self) -> bool:
        return bool(np.allclose(self.actuator, self.sensor, rtol=0, atol=1e-14))


def _error(where, message):
    if where is not None and hasattr(where, "error"):
        return where.error(message)
    return SpecError(message)


def _eliminate(T, labels, rows):
    """Impose ``g . q = 0`` for each row g (over T's columns) by elimination.

    ``rows`` is a list of dense vectors or a sparse matrix (one row each).
    Returns the new T (sparse) and column labels.  The pivot of each row is
    its largest coefficient, which keeps the map well conditioned.  Rows with
    disjoint supports are eliminated together in one sparse product (rounds),
    so thousands of supports or local constraints cost O(nnz), not O(n^2).
    """
    T = sp.csc_matrix(T)
    labels = list(labels)
    n = T.shape[1]
    if sp.issparse(rows):
        R = sp.csr_matrix(rows, dtype=float)
    elif len(rows):
        R = sp.csr_matrix(np.vstack([np.asarray(r, float).reshape(1, -1) for r in rows]))
    else:
        R = sp.csr_matrix((0, n))
    while R.shape[0]:
        R.eliminate_zeros()
        used = np.zeros(R.shape[1], bool)
        take, pivots, later = [], [], []
        for i in range(R.shape[0]):
            cols = R.indices[R.indptr[i]:R.indptr[i + 1]]
            if cols.size == 0:
                continue  # nothing left to impose
            if used[cols].any():
                later.append(i)
                continue
            used[cols] = True
            vals = R.data[R.indptr[i]:R.indptr[i + 1]]
            take.append(i)
            pivots.append(cols[int(np.argmax(np.abs(vals)))])
        if not take:
            break
        m = R.shape[1]
        pivots = np.array(pivots)
        keep = np.ones(m, bool)
        keep[pivots] = False
        new = np.cumsum(keep) - 1  # new column of each kept old column
        er, ec, ev = [np.flatnonzero(keep)], [new[keep]], [np.ones(int(keep.sum()))]
        sub = R[take].tocoo()
        gj = np.asarray(R[take, pivots]).ravel() if len(take) else np.zeros(0)
        piv_of_row = pivots[sub.row]
        off = sub.col != piv_of_row
        coef = -sub.data[off] / gj[sub.row[off]]
        coef[np.abs(coef) < 1e-15] = 0.0
        er.append(piv_of_row[off])
        ec.append(new[sub.col[off]])
        ev.append(coef)
        E = sp.csc_matrix((np.concatenate(ev), (np.concatenate(er), np.concatenate(ec))),
                          shape=(m, int(keep.sum())))
        T = T @ E
        labels = [labels[i] for i in np.flatnonzero(keep)]
        R = (R[later] @ E).tocsr() if later else sp.csr_matrix((0, E.shape[1]))
    T.eliminate_zeros()
    return sp.csc_matrix(T), labels


class Model:
    """A structure ready for analysis, built from a resolved spec.

    Parameters
    ----------
    spec : flexnet.spec.ResolvedSpec
        Nodes, elements, supports and ports with all values evaluated.
    """

    damping_level = 1.0  # loss factors and dashpots as specified (see at_damping)
    split_fraction = None  # where split members are cut (see split)

    def __init__(self, spec):
        self.spec = spec
        self.file = spec.file
        self.active = tuple(spec.active)
        self.node_names = tuple(spec.nodes)
        self.coords = {n: np.asarray(x, float) for n, x in spec.nodes.items()}
        index = {n: i for i, n in enumerate(self.node_names)}
        self.geometry = Geometry(self.coords, self.active, index)
        self.n_full = len(self.node_names) * len(self.active)
        self.elements = self._build_elements()
        self.graph = self._build_graph()
        self.groups = self._build_groups()
        T, labels, self.slaves = self._link_map()
        T, labels = self._apply_supports(T, labels)
        self._T_supported = T  # before untouched directions go: tells them apart in errors
        rows = self._untouched_rows(T, labels)
        # full-DOF directions nothing resists (one column each)
        self.untouched = sp.csc_matrix(T @ rows.T) if rows.shape[0] else \
            sp.csc_matrix((self.n_full, 0))
        self.T, self.labels = _eliminate(T, labels, rows)
        self.ports = {p.name: self._build_port(p) for p in spec.ports}

    # -- elements and graph -------------------------------------------------
    def _make(self, e, values):
        cls = REGISTRY[e.kind]
        try:
            return cls(e.name, values, self.geometry, e.pos)
        except MissingProperty as exc:
            raise _error(e.pos, f"{e.kind} '{e.name}' needs {_NEEDS.get(exc.behaviour, exc.behaviour)}: "
                         f"its {exc.behaviour} motion is active (dofs: {', '.join(self.active)})") from None
        except ElementError as exc:
            raise _error(e.pos, f"{e.kind} '{e.name}': {exc}") from None

    def _free_ends(self):
        """Line-member ends at nodes nothing else touches (no other element,
        support or port): condensed inside the member, exactly."""
        uses = {n: 0 for n in self.node_names}
        for e in self.spec.elements:
            for key in ("nodes", "node", "attach"):
                v = e.values.get(key)
                for n in ((v,) if isinstance(v, str) else (v or ())):
                    uses[n] += 1
        for n, dofs in self.spec.supports.items():
            uses[n] += bool(dofs)
        for p in self.spec.ports:
            for n, _, _ in p.actuator + p.sensor:
                uses[n] += 1
        out = {}
        for e in self.spec.elements:
            if issubclass(REGISTRY[e.kind], LineElement):
                ends = [i for i, n in enumerate(e.values["nodes"]) if uses[n] == 1]
                if len(ends) == 1:
                    out[e.name] = ends[0]
        return out

    def _build_elements(self):
        elements = []
        later = []
        free = self._free_ends()
        size = max(1.0, max((np.abs(x).max() for x in self.coords.values()), default=0.0))
        for e in self.spec.elements:
            if e.kind == "rigid_body":
                later.append(e)
                continue
            if issubclass(REGISTRY[e.kind], LineElement):
                a, b = e.values["nodes"]
                length = np.linalg.norm(self.coords[a] - self.coords[b])
                if length <= 1e-12 * size:
                    raise _error(e.field_pos.get("nodes", e.pos),
                                 f"{e.kind} '{e.name}' has zero length (nodes '{a}' and '{b}' coincide)")
            values = dict(e.values, _free_end=free[e.name]) if e.name in free else e.values
            elements.append(self._make(e, values))
        forces = {}
        for el in elements:
            for node, f in el.end_forces().items():
                forces[node] = forces.get(node, 0.0) + f
        for e in later:
            attached = e.values.get("attach") or ()
            values = dict(e.values)
            values["_preloads"] = {n: forces[n] for n in attached if n in forces}
            elements.append(self._make(e, values))
        return elements

    def _build_graph(self):
        """Nodes joined by elements; supports and one-node springs join the ground."""
        g = nx.MultiGraph()
        g.add_nodes_from(self.node_names)
        used = set()
        for el in self.elements:
            ns = list(el.nodes) + list(getattr(el, "attached", ()))
            used.update(ns)
            for other in ns[1:]:
                g.add_edge(ns[0], other, element=el.name)
            if el.kind in ("spring", "rotational_spring") and len(el.nodes) == 1:
                g.add_edge(el.nodes[0], _GROUND, element=el.name)
        for n in self.node_names:
            if n not in used:
                raise _error(self.spec.node_pos.get(n), f"node '{n}' is not connected to any element")
        for n, dofs in self.spec.supports.items():
            if dofs:
                g.add_edge(n, _GROUND, element="support")
        parts = sorted(nx.connected_components(g), key=len, reverse=True)
        if len(parts) > 1:
            stray = sorted(parts[1] - {_GROUND})
            main = sorted(parts[0] - {_GROUND})
            raise _error(self.spec.node_pos.get(stray[0]),
                         f"the structure is disconnected: node(s) {', '.join(stray)} are not "
                         f"connected to node '{main[0]}' (by elements or through supports)")
        if _GROUND in g:
            g.remove_node(_GROUND)
        return g

    def _build_groups(self):
        by_sig = {}
        for el in self.elements:
            sig = el.signature() if hasattr(el, "signature") else (type(el), len(el.nodes))
            by_sig.setdefault(sig, []).append(el)
        return [els[0].group(els) for els in by_sig.values()]

    # -- constraints -------------------------------------------------------
    def _dof(self, node, name):
        return self.geometry.index[node] * len(self.active) + self.active.index(name)

    def _link_map(self):
        """T for nodes attached to rigid bodies: slave DOFs follow their master."""
        owner = {}
        bodies = [el for el in self.elements if el.kind == "rigid_body"]
        masters = {el.nodes[0]: el for el in bodies}
        for el in bodies:
            for n in el.attached:
                if n in owner:
                    raise _error(el.where, f"node '{n}' is attached to two rigid bodies "
                                           f"('{owner[n].name}' and '{el.name}')")
                if n in masters:
                    raise _error(el.where, f"node '{n}' is the reference node of rigid body "
                                           f"'{masters[n].name}' and cannot be attached to '{el.name}'")
                if n == el.nodes[0]:
                    raise _error(el.where, f"rigid body '{el.name}' lists its own node '{n}' in attach")
                owner[n] = el
        slave_rows = {}
        for n, body in owner.items():
            c = body.nodes[0]
            r = self.coords[n] - self.coords[c]
            # u_a = u_c + theta x r ; theta_a = theta_c
            cross = {"ux": {"ux": 1.0, "ry": r[2], "rz": -r[1]},
                     "uy": {"uy": 1.0, "rz": r[0], "rx": -r[2]},
                     "uz": {"uz": 1.0, "rx": r[1], "ry": -r[0]},
                     "rx": {"rx": 1.0}, "ry": {"ry": 1.0}, "rz": {"rz": 1.0}}
            for name in self.active:
                slave_rows[self._dof(n, name)] = {
                    self._dof(c, m): v for m, v in cross[name].items() if m in self.active and v != 0.0}
        is_free = np.ones(self.n_full, bool)
        is_free[list(slave_rows)] = False
        free = np.flatnonzero(is_free)
        col = np.cumsum(is_free) - 1
        r, c, v = [free], [col[free]], [np.ones(len(free))]
        for i, terms in slave_rows.items():
            for m, val in terms.items():
                r.append([i]), c.append([col[m]]), v.append([val])
        T = sp.csc_matrix((np.concatenate(v), (np.concatenate(r), np.concatenate(c))),
                          shape=(self.n_full, len(free)))
        labels = [(self.node_names[i // len(self.active)], self.active[i % len(self.active)])
                  for i in free]
        return T, labels, owner

    def _apply_supports(self, T, labels):
        fixed = [self._dof(node, name) for node, dofs in self.spec.supports.items()
                 for name in dofs]
        return _eliminate(T, labels, sp.csr_matrix(T)[fixed])

    def _untouched_rows(self, T, labels):
        """Constraint rows (sparse, over T's columns) for reduced directions
        with neither stiffness nor inertia, found node by node."""
        n = T.shape[1]
        if n == 0:
            return sp.csr_matrix((0, 0))
        r, c, v = [], [], []
        for g in self.groups:
            d = np.asarray(g.dofs)
            t = g.touched()
            r.append(np.repeat(d, d.shape[1], axis=1).ravel())
            c.append(np.tile(d, (1, d.shape[1])).ravel())
            v.append(np.asarray(t, float).ravel())
        touch = sp.csr_matrix((np.concatenate(v), (np.concatenate(r), np.concatenate(c))),
                              shape=(self.n_full, self.n_full))
        red = (T.T @ touch @ T).tocsr()
        by_node = {}
        for k, (node, _) in enumerate(labels):
            by_node.setdefault(node, []).append(k)
        # nodes with the same number of reduced DOFs: one stacked eigh
        by_size = {}
        for cols in by_node.values():
            by_size.setdefault(len(cols), []).append(cols)
        rr, rc, rv = [], [], []
        nrows = 0
        for size, groups in by_size.items():
            idx = np.array(groups)  # (nodes, size)
            ii = np.repeat(idx, size, axis=1).ravel()
            jj = np.tile(idx, (1, size)).ravel()
            blocks = np.asarray(red[ii, jj]).reshape(len(groups), size, size)
            w, vec = np.linalg.eigh(blocks)
            top = np.maximum(w.max(axis=1), 0.0)
            small = np.where(top[:, None] > 0, w <= 1e-10 * top[:, None], True)
            for b, i in zip(*np.nonzero(small)):
                rr.append(np.full(size, nrows)), rc.append(idx[b]), rv.append(vec[b, :, i])
                nrows += 1
        if not nrows:
            return sp.csr_matrix((0, n))
        return sp.csr_matrix((np.concatenate(rv), (np.concatenate(rr), np.concatenate(rc))),
                             shape=(nrows, n))

    # -- ports -------------------------------------------------------------
    def _vector(self, terms, where):
        vec = np.zeros(self.n_full)
        for node, six, weight in terms:
            six = np.asarray(six, float)
            for k, name in enumerate(DOF_NAMES):
                if six[k] == 0.0:
                    continue
                if name not in self.active:
                    raise _error(where, f"port acts on {name} at node '{node}', which is not an "
                                        f"active DOF (dofs: {', '.join(self.active)})")
                vec[self._dof(node, name)] += weight * six[k]
        return vec

    def _build_port(self, p):
        b = self._vector(p.actuator, p.pos)
        c = self._vector(p.sensor, p.pos)
        for vec, what in ((b, "actuator"), (c, "sensor")):
            if np.linalg.norm(self.T.T @ vec) <= 1e-12 * np.linalg.norm(vec):
                if np.linalg.norm(self._T_supported.T @ vec) > 1e-12 * np.linalg.norm(vec):
                    raise _error(p.pos, f"port '{p.name}': its {what} acts only along directions "
                                        "that no element resists (e.g. a rotation at a ball joint "
                                        "or about a torsion-free member's axis)")
                raise _error(p.pos, f"port '{p.name}': its {what} acts only on constrained DOFs")
            u = self.untouched
            if u.shape[1]:
                dots = np.abs(u.T @ vec)
                norms = np.sqrt(np.asarray(u.multiply(u).sum(axis=0)).ravel())
            if u.shape[1] and np.any(dots > 1e-9 * np.linalg.norm(vec) * norms):
                    raise _error(p.pos, f"port '{p.name}': its {what} acts along a direction that "
                                        "no element resists (e.g. a rotation about a torsion-free "
                                        "member's axis, or at a ball joint); give its axis exactly")
        return Port(p.name, b, c)

    def port(self, name=None) -> Port:
        """The named port (default: the spec's first)."""
        if not self.ports:
            raise SpecError("the spec defines no ports", self.file)
        if name is None:
            return next(iter(self.ports.values()))
        try:
            return self.ports[name]
        except KeyError:
            from .errors import UsageError
            raise UsageError(f"unknown port '{name}'; the spec defines: {', '.join(self.ports)}") from None

    # -- variants ----------------------------------------------------------
    def split(self, members, fraction=0.5) -> "Model":
        """The same structure with each named line member cut in two at
        ``fraction`` of its length (a new node ``<name>#mid`` between the pieces).

        The natural frequencies are unchanged, but the pieces' own clamped
        frequencies are elsewhere: where a structure frequency sits on (or
        within rounding of) a member's clamped frequency, K(omega) has a pole
        and a zero in one place and its factorization loses half the digits;
        on the split model the same frequency is an ordinary zero.

        Parameters
        ----------
        members : iterable of str
            Names of line members (beam, string, beam_column) to cut.
        fraction : float
            Where along each member (from its start node) the cut lies.

        Returns
        -------
        Model
            Pieces ``<name>#a`` and ``<name>#b``; end releases go with their
            ends; loss factors and the damping level are kept.
        """
        members = set(members)
        nodes, node_pos, elements = dict(self.spec.nodes), dict(self.spec.node_pos), []
        for e in self.spec.elements:
            if e.name not in members:
                elements.append(e)
                continue
            a, b = e.values["nodes"]
            mid = f"{e.name}#mid"
            nodes[mid] = (1.0 - fraction) * np.asarray(nodes[a], float) + \
                fraction * np.asarray(nodes[b], float)
            node_pos[mid] = e.pos
            release = e.values.get("release") or {}
            for name, ends, end in ((f"{e.name}#a", (a, mid), "start"),
                                    (f"{e.name}#b", (mid, b), "end")):
                values = dict(e.values, nodes=ends)
                values.pop("release", None)
                if end in release:
                    values["release"] = {end: release[end]}
                elements.append(replace(e, name=name, values=values))
        out = Model(replace(self.spec, nodes=nodes, node_pos=node_pos, elements=tuple(elements)))
        out.split_fraction = fraction
        return out if self.damping_level == 1.0 else out.at_damping(self.damping_level)

    def at_damping(self, level) -> "Model":
        """A copy with every loss factor and dashpot scaled by ``level``
        (0: the undamped structure); it shares everything but its groups."""
        out = copy.copy(self)
        out.groups = [g.at_damping(level) if hasattr(g, "at_damping") else g for g in self.groups]
        out.damping_level = level
        return out

    # -- systems -----------------------------------------------------------
    def system(self, constrain=None):
        """The dynamic-stiffness system, free or with ``constrain`` (a Port) held.

        Holding a port's sensor coordinate at zero gives the system whose
        natural frequencies are the port's (colocated) zeros.
        """
        from .assembly import System
        if constrain is None:
            return System(self, self.T, self.labels)
        row = self.T.T @ constrain.sensor
        T, labels = _eliminate(self.T, self.labels, [row])
        return System(self, T, labels, constrain=constrain.name)
