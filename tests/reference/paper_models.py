"""Independent reference solutions for the generic models of Wie & Bryson,
"Pole-Zero Modeling of Flexible Space Structures" (J. Guidance 1988).

Derived from the governing PDEs and boundary conditions only (see
DERIVATIONS.md for the derivations and the list of misprints found in the
paper).  Nothing here uses flexnet.

Conventions
-----------
* All frequency lists are plain Python floats, ascending, omega > 0 only.
* Beams: y = A sin lx + B cos lx + C sinh lx + D cosh lx, l^4 = omega^2 sigma/EI.
  With EI = sigma = l = 1 (hub, triangle) omega = l^2.
* Strings: z'' + l^2 z = 0 with l = omega (units sqrt(T0/(rho0 l^2))).
* Transfer functions are evaluated at complex s (Laplace variable in the same
  units), l^4 = -s^2 (beams) or l^2 = -s^2 (strings); every *_tf tends to
  1/(J_total s^2) as s -> 0.
* Triangle lists are lists of (omega, multiplicity) tuples.

Root finding: grid scan + brentq (rtol 1e-15) on normalised, entire forms of
the characteristic functions (see classical.roots_in).
"""
from __future__ import annotations

import math

import numpy as np

from .classical import (assemble, beam_rows, cantilever, equilibrated_det,
                        first_roots, roots_in)

__all__ = [
    "hub_beams", "hub_beams_poles", "hub_beams_zeros", "hub_beams_symmetric",
    "hub_beams_tf", "hub_beams_det", "hub_beams_J_total",
    "rigid_frame", "rigid_frame_poles", "rigid_frame_zeros",
    "rigid_frame_symmetric", "rigid_frame_tf",
    "flexible_frame", "flexible_frame_poles", "flexible_frame_zeros",
    "flexible_frame_symmetric", "flexible_frame_tf", "flexible_frame_det",
    "flexible_frame_tf_eq24", "flexible_frame_J",
    "triangle_roll", "triangle_pitch", "triangle_roll_poles",
    "triangle_roll_zeros", "triangle_pitch_poles", "triangle_pitch_zeros",
    "triangle_natural", "triangle_rigid_body_modes", "triangle_roll_tf",
    "triangle_pitch_tf", "triangle_class_det", "triangle_c3_roots",
    "triangle_eq25_N", "triangle_eq25_D",
]

_PI = math.pi


# =============================================================================
# 1. Rigid sphere hub with two cantilevered beams
# =============================================================================

def _hub_J(P1, P2):
    """Hub inertia J = (2/5) M R^2 with M = 2 P2, R = P1  (units sigma l^3)."""
    return 0.4 * (2.0 * P2) * P1 ** 2


def hub_beams_J_total(P1, P2):
    """J + 2 int_R^{R+1} x^2 dx = J + 2 R^2 + 2 R + 2/3."""
    R = P1
    return _hub_J(P1, P2) + 2.0 * R * R + 2.0 * R + 2.0 / 3.0


def _hub_N(l):
    """Delta = 1 + cos l cosh l (cantilever function)."""
    return 1.0 + np.cos(l) * np.cosh(l)


def _hub_D(P1, P2, l):
    """Denominator of theta/u = -Delta / D (derived; Eq. 6 corrected):
    D = 2 l [ (1 + R^2 l^2) cosh l sin l + (R^2 l^2 - 1) sinh l cos l
              + 2 R l sinh l sin l ] + J l^4 (1 + cos l cosh l)."""
    R, J = P1, _hub_J(P1, P2)
    ch, sh, c, s = np.cosh(l), np.sinh(l), np.cos(l), np.sin(l)
    return (2 * l * ((1 + R * R * l * l) * ch * s + (R * R * l * l - 1) * sh * c
                     + 2 * R * l * sh * s) + J * l ** 4 * (1 + c * ch))


def hub_beams_tf(P1, P2, s):
    """Exact theta(s)/u(s) (hub torque -> hub rotation), s in sqrt(EI/(sigma l^4)),
    u in EI/l:

        theta/u = -(1 + cos l cosh l) / D(l),   l^4 = -s^2,

    D as in ``_hub_D``.  N and D are invariant under l -> i l, so any fourth
    root may be used.  s -> 0: theta/u -> 1/(J_total s^2)."""
    s = np.asarray(s, dtype=complex)
    l = np.sqrt(np.sqrt(-s * s))
    return -_hub_N(l) / _hub_D(P1, P2, l)


def hub_beams_det(P1, P2, l, sym=False):
    """Second method (not used by the list functions): 5x5 BVP determinant in
    the normalised beam basis.  Unknowns [beam coeffs(4), q] with q = theta
    (antisymmetric) or q = w (hub translation, symmetric).
    antisym: y(0) = R theta, y'(0) = theta, y''(1) = y'''(1) = 0,
             -J w^2 theta - 2 y''(0) + 2 R y'''(0) = 0;
    sym:     y(0) = w, y'(0) = 0, y''(1) = y'''(1) = 0, -M w^2 w + 2 y'''(0) = 0."""
    l = np.asarray(l, dtype=float)
    R, J, M = P1, _hub_J(P1, P2), 2.0 * P2
    B = lambda x, k: beam_rows(l, 1.0, x, k)
    w2 = l ** 4
    if not sym:
        rows = [[B(0, 0), -R], [B(0, 1), -1.0], [B(1, 2), 0.0], [B(1, 3), 0.0],
                [-2 * B(0, 2) + 2 * R * B(0, 3), -J * w2]]
    else:
        rows = [[B(0, 0), -1.0], [B(0, 1), 0.0], [B(1, 2), 0.0], [B(1, 3), 0.0],
                [2 * B(0, 3), -M * w2]]
    return equilibrated_det(assemble(rows, l.shape))


def hub_beams_poles(P1, P2, n):
    """First n flexible poles omega of theta/u (antisymmetric modes).

    Beam y(x) absolute transverse displacement, x from the hub surface:
    y'''' - l^4 y = 0; y(0) = R theta, y'(0) = theta, y''(1) = y'''(1) = 0;
    hub: J theta'' = u + 2 EI y''(0) - 2 R EI y'''(0)  (Eq. 5, correct).
    Characteristic equation D(l) = 0 (see ``_hub_D``), omega = l^2.
    Solved in the form D / (l cosh l)."""
    R, J = P1, _hub_J(P1, P2)

    def f(l):
        th, c, s = np.tanh(l), np.cos(l), np.sin(l)
        return (2 * ((1 + R * R * l * l) * s + (R * R * l * l - 1) * th * c
                     + 2 * R * l * th * s) + J * l ** 3 * (1 / np.cosh(l) + c))

    return [l * l for l in first_roots(f, n, 0.05, 0.01, vectorized=True)]


def hub_beams_zeros(n):
    """First n zeros of theta/u: 1 + cos l cosh l = 0, i.e. a cantilever of
    length l; independent of P1 and P2.  omega = l^2."""
    return [l * l for l in cantilever(n)]


def hub_beams_symmetric(P1, P2, n):
    """First n flexible symmetric modes (hub translates with mass M = 2 P2,
    no rotation; not seen by theta/u).  y(0) = w, y'(0) = 0, free tip,
    -M w^2 w + 2 EI y'''(0) = 0  =>

        P2 l (1 + cos l cosh l) + (cosh l sin l + cos l sinh l) = 0,

    independent of P1 (P2 = 0: tan l = -tanh l, symmetric free-free modes of
    the 2l beam; P2 -> inf: cantilever).  omega = l^2."""
    def f(l):
        return P2 * l * (1 / np.cosh(l) + np.cos(l)) + np.sin(l) + np.cos(l) * np.tanh(l)

    return [l * l for l in first_roots(f, n, 0.05, 0.01, vectorized=True)]


def hub_beams(P1, P2, n):
    """dict with 'poles', 'zeros', 'symmetric' (each n values of omega)."""
    return {"poles": hub_beams_poles(P1, P2, n), "zeros": hub_beams_zeros(n),
            "symmetric": hub_beams_symmetric(P1, P2, n)}


# =============================================================================
# 2. Rigid frame with a pretensioned membrane (pure roll about a fixed axis)
# =============================================================================

def rigid_frame_tf(r, s):
    """phi(s)/u(s), s in sqrt(T0/(rho0 l^2)), u in a T0 l (l = T0 = rho0 = a = 1):

        phi/u = -sin l / [ (2/3) r l^2 sin l + 2 (sin l - l cos l) ],  l^2 = -s^2.

    From z = phi sin(lx)/sin(l) and the frame equation
    J phi'' = u - 2 a T0 l [z'(l) - phi]  (Eq. 10 with the signs corrected).
    s -> 0: 1/((2/3)(1 + r) s^2) = 1/([J + (2/3) a rho0 l^3] s^2)  (Eq. 13)."""
    s = np.asarray(s, dtype=complex)
    l = 1j * s
    return -np.sin(l) / ((2.0 / 3.0) * r * l * l * np.sin(l) + 2 * (np.sin(l) - l * np.cos(l)))


def rigid_frame_poles(r, n):
    """First n flexible poles: (r/3) l^2 sin l + sin l - l cos l = 0
    (tan l = l / (1 + r l^2 / 3)), omega = l; the rigid root l = 0 excluded."""
    f = lambda l: (r / 3.0) * l * l * np.sin(l) + np.sin(l) - l * np.cos(l)
    return first_roots(f, n, 0.05, 0.01, vectorized=True)


def rigid_frame_zeros(n):
    """Zeros (phi = 0: both strips fixed-fixed strings): omega = k pi."""
    return [k * _PI for k in range(1, n + 1)]


def rigid_frame_symmetric(n):
    """Symmetric modes (strips move the same way; the frame moment cancels, the
    frame does not rotate): fixed-fixed strings, omega = k pi (= the zeros)."""
    return [k * _PI for k in range(1, n + 1)]


def rigid_frame(r, n):
    return {"poles": rigid_frame_poles(r, n), "zeros": rigid_frame_zeros(n),
            "symmetric": rigid_frame_symmetric(n)}


# =============================================================================
# 3. Flexible frame (beam-column booms + membrane + tip bar), pure roll
# =============================================================================

def _alpha_beta(sigma, T, lam2):
    """alpha^2, beta^2 for y'''' + T y'' - sigma T lam^2 y = 0 (lam2 = lam^2):
    k^2 = alpha^2 or -beta^2.  Real lam2 > 0: cancellation-free real values;
    otherwise complex (either branch of the square root gives the same
    solution space)."""
    lam2 = np.asarray(lam2)
    if np.isrealobj(lam2) and np.all(lam2 > 0):
        r = np.sqrt(T * T + 4.0 * sigma * T * lam2)
        return 2.0 * sigma * T * lam2 / (T + r), (T + r) / 2.0
    r = np.sqrt(T * T + 4.0 * sigma * T * lam2 + 0j)
    return (r - T) / 2.0, (T + r) / 2.0


def _shc(a, x):
    """sinh(a x)/a, entire in a^2 (= x at a = 0)."""
    a = np.asarray(a)
    small = np.abs(a * x) < 1e-8
    with np.errstate(all="ignore"):
        return np.where(small, x * (1 + (a * x) ** 2 / 6), np.sinh(a * x) / np.where(small, 1, a))


def _snc(b, x):
    """sin(b x)/b (= x at b = 0)."""
    b = np.asarray(b)
    small = np.abs(b * x) < 1e-8
    with np.errstate(all="ignore"):
        return np.where(small, x * (1 - (b * x) ** 2 / 6), np.sin(b * x) / np.where(small, 1, b))


def _bc_rows(a2, b2, x):
    """Rows (k = 0..3) of the beam-column basis
    [sinh(a x)/a, cosh(a x), sin(b x)/b, cos(b x)] (entire in a^2, b^2)."""
    a2, b2 = np.asarray(a2), np.asarray(b2)
    if np.isrealobj(a2) and np.isrealobj(b2):
        a, b = np.sqrt(a2), np.sqrt(b2)          # a2, b2 >= 0 on this path
    else:
        a, b = np.sqrt(a2 + 0j), np.sqrt(b2 + 0j)
    Sa, Ca = _shc(a, x), np.cosh(a * x)
    Sb, Cb = _snc(b, x), np.cos(b * x)
    return [np.array([Sa, Ca, Sb, Cb]),
            np.array([Ca, a2 * Sa, Cb, -b2 * Sb]),
            np.array([a2 * Sa, a2 * Ca, -b2 * Sb, -b2 * Cb]),
            np.array([a2 * Ca, a2 * a2 * Sa, -b2 * Cb, b2 * b2 * Sb])]


def _flex_matrix(m, sigma, T, lam2, root):
    """5x5 matrix (or stack), unknowns [B1..B4 (boom), A (membrane
    z = A sin(l x)/l)].  root = 'pinned' (y''(0)=0: poles, u = 0), 'clamped'
    (y'(0)=0: zeros and symmetric modes) or 'torque' (u = -(2/T) y''(0) = 1:
    transfer function)."""
    lam2 = np.asarray(lam2)
    a2, b2 = _alpha_beta(sigma, T, lam2)
    Y0, Y1 = _bc_rows(a2, b2, 0.0), _bc_rows(a2, b2, 1.0)
    if np.isrealobj(lam2) and np.all(lam2 > 0):
        lam = np.sqrt(lam2)
    else:
        lam = np.sqrt(lam2 + 0j)
    zs, zc = _snc(lam, 1.0), np.cos(lam)          # z(1)/A, z'(1)/A
    rows = [[Y0[0], 0.0]]                           # y(0) = 0
    if root == "pinned":
        rows.append([Y0[2], 0.0])                   # y''(0) = 0
    elif root == "clamped":
        rows.append([Y0[1], 0.0])                   # y'(0) = 0
    else:
        rows.append([-(2.0 / T) * Y0[2], 0.0])      # u = 1
    rows.append([Y1[2], 0.0])                       # y''(1) = 0 (pinned tip)
    rows.append([-Y1[0], zs])                       # z(1) = y(1)
    # tip bar: -m l^2 y(1) - (1/T) y'''(1) - y'(1) + z'(1) = 0
    rows.append([-m * lam2 * Y1[0] - Y1[3] / T - Y1[1], zc])
    return assemble(rows, lam2.shape)


def flexible_frame_det(m, sigma, T, lam, root="pinned"):
    """Row-equilibrated determinant of the 5x5 BVP at real lam = omega > 0
    (lam may be an array)."""
    lam = np.asarray(lam, dtype=float)
    return equilibrated_det(_flex_matrix(m, sigma, T, lam * lam, root))


def _check_T(T):
    if not (0 < T < _PI ** 2):
        raise ValueError("flexible frame: need 0 < T < pi^2")


def flexible_frame_poles(m, sigma, T, n):
    """First n flexible poles omega of phi/u (roll modes, u = 0 so the massless
    shaft transmits no moment: pinned boom roots).

    One side (two booms lumped: EI_tot = 1/T, mass sigma, compression a T0 = 1):
      boom   y'''' + T y'' - sigma T l^2 y = 0,  y(0) = 0, y''(0) = 0, y''(1) = 0
      strip  z'' + l^2 z = 0,  z(0) = 0, z(1) = y(1)
      tip    -m l^2 y(1) - (1/T) y'''(1) - y'(1) + z'(1) = 0
    5x5 determinant in [sinh(ax)/a, cosh ax, sin(bx)/b, cos bx, sin(lx)/l]."""
    _check_T(T)
    f = lambda l: flexible_frame_det(m, sigma, T, l, "pinned")
    return first_roots(f, n, 1e-4, 0.004, vectorized=True)


def flexible_frame_zeros(m, sigma, T, n):
    """First n zeros of phi/u: phi = 0, i.e. clamped boom roots (y'(0) = 0)."""
    _check_T(T)
    f = lambda l: flexible_frame_det(m, sigma, T, l, "clamped")
    return first_roots(f, n, 1e-4, 0.004, vectorized=True)


def flexible_frame_symmetric(m, sigma, T, n):
    """Symmetric modes (both sides move the same way).  Mirror symmetry forces
    phi = 0, the two root moments cancel on the shaft, so each side is the
    clamped-root problem: identical to the zeros."""
    _check_T(T)
    f = lambda l: flexible_frame_det(m, sigma, T, l, "clamped")
    return first_roots(f, n, 1e-4, 0.004, vectorized=True)


def flexible_frame_J(m, sigma, T=None):
    """Rigid roll inertia (units a rho0 l^3): 2 [ (1 + sigma)/3 + m ]."""
    return 2.0 * ((1.0 + sigma) / 3.0 + m)


def flexible_frame_tf(m, sigma, T, s):
    """phi(s)/u(s), s in sqrt(T0/(rho0 l^2)), u in a T0 l, l^2 = -s^2;
    u = total boom root moment = -4 EI y''(0) = -(2/T) y''(0) (sign chosen so
    that phi/u -> +1/(J s^2), J = flexible_frame_J).  Solved from the 5x5
    linear system (root row replaced by the torque condition).  To convert to
    the paper's u in EI/l (u_p = 4 y''(0)): phi/u_p = -(phi/u) / (2 T)."""
    _check_T(T)
    out = []
    for sv in np.atleast_1d(np.asarray(s, dtype=complex)):
        lam2 = -sv * sv
        A = _flex_matrix(m, sigma, T, lam2, "torque")
        rhs = np.zeros(5, dtype=complex)
        rhs[1] = 1.0
        c = np.linalg.solve(A, rhs)
        out.append(c[0] + c[2])                     # phi = y'(0) = B1 + B3
    out = np.array(out)
    return out[0] if np.ndim(s) == 0 else out


def flexible_frame_tf_eq24(m, sigma, T, s, corrected=True):
    """Printed Eq. 24 (u in EI/l, paper convention 4 y''(0) = u).  With
    corrected=True the misprints are fixed: a21 uses alpha^3 and +alpha cosh,
    the denominator is a11 a22 - a12 a21.  corrected=False evaluates the
    formula as printed (a21 with alpha^2 and -alpha cosh, denominator
    a11 a22 - a12 a22)."""
    s = np.asarray(s, dtype=complex)
    lam2 = -s * s
    a2, b2 = _alpha_beta(sigma, T, lam2)
    al, be = np.sqrt(a2), np.sqrt(b2)
    lam = np.sqrt(lam2)
    sh, ch, sb, cb = np.sinh(al), np.cosh(al), np.sin(be), np.cos(be)
    sl, cl = np.sin(lam), np.cos(lam)
    g = -m * lam2 * sl + lam * cl
    ab = a2 + b2
    a11 = a2 * sh * ab
    a12 = -b2 * sb * ab
    if corrected:
        a21 = ab * (g * sh - (al ** 3 * ch / T + al * ch) * sl)
    else:
        a21 = ab * (g * sh - (al ** 2 * ch / T - al * ch) * sl)
    a22 = ab * (g * sb + (be ** 3 * cb / T - be * cb) * sl)
    b1 = -(a2 * ch + b2 * cb) / 4
    b2_ = (-g * (ch - cb) + (al ** 3 * sh - be ** 3 * sb) * sl / T
           + (al * sh + be * sb) * sl) / 4
    num = al * (b1 * a22 - b2_ * a12) + be * (b2_ * a11 - b1 * a21)
    den = a11 * a22 - a12 * a21 if corrected else a11 * a22 - a12 * a22
    return num / den


def flexible_frame(m, sigma, T, n):
    return {"poles": flexible_frame_poles(m, sigma, T, n),
            "zeros": flexible_frame_zeros(m, sigma, T, n),
            "symmetric": flexible_frame_symmetric(m, sigma, T, n)}


# =============================================================================
# 4. Equilateral triangle of three beams (length 2, ball-in-socket corners),
#    out-of-plane bending, no torsion.
# =============================================================================
#
# Geometry: rear beam C1 -> C2 (midpoint Mr), side beams C2 -> C3 and
# C3 -> C1; mirror axis through Mr and C3.  Half models (one rear half beam
# Mr->C2, x in [0,1], and the side beam C2->C3, length 2):
#   corner C2:  w_R''(1) = 0, w_S''(0) = 0, w_R(1) = w_S(0),
#               -w_R'''(1) + w_S'''(0) = 0   (massless joint, virtual work)
#   'anti' (mirror-antisymmetric: roll):  w_R(0) = 0, w_R''(0) = 0,
#               C3: w_S = w_S'' = 0
#   'sym'  (mirror-symmetric: pitch, plunge): w_R'(0) = 0, w_R'''(0) = 0,
#               C3: w_S'' = w_S''' = 0
#   constraints for the zeros: 'anti': w_R'(0) = 0 replaces w_R''(0) = 0;
#               'sym': side-beam mid slope = 0 (side beam split at its middle,
#               w, w''' continuous, w'(1-) = w'(1+) = 0).

def _tri_matrix(lam, cls, constrained, load=None):
    lam = np.asarray(lam)
    B1 = lambda x, k: beam_rows(lam, 1.0, x, k)
    z = np.zeros((4,) + lam.shape)
    rows = []
    if cls == "anti":
        B2 = lambda x, k: beam_rows(lam, 2.0, x, k)
        R = lambda r: [r, z]
        S = lambda r: [z, r]
        rows.append(R(B1(0, 0)))
        if load is not None:
            rows.append(R(B1(0, 2)))             # w''(0+) = -Q/2 (rhs)
        elif constrained:
            rows.append(R(B1(0, 1)))
        else:
            rows.append(R(B1(0, 2)))
        rows += [R(B1(1, 2)), S(B2(0, 2)), [B1(1, 0), -B2(0, 0)],
                 [-B1(1, 3), B2(0, 3)], S(B2(2, 0)), S(B2(2, 2))]
    else:
        R = lambda r: [r, z, z]
        S1 = lambda r: [z, r, z]
        S2 = lambda r: [z, z, r]
        rows += [R(B1(0, 1)), R(B1(0, 3)), R(B1(1, 2)), S1(B1(0, 2)),
                 [B1(1, 0), -B1(0, 0), z], [-B1(1, 3), B1(0, 3), z],
                 [z, B1(1, 0), -B1(0, 0)], [z, B1(1, 3), -B1(0, 3)]]
        if constrained and load is None:
            rows += [S1(B1(1, 1)), S2(B1(0, 1))]
        else:
            rows += [[z, B1(1, 1), -B1(0, 1)], [z, B1(1, 2), -B1(0, 2)]]
        rows += [S2(B1(1, 2)), S2(B1(1, 3))]
    return assemble(rows, lam.shape)


def triangle_class_det(lam, cls, constrained=False):
    """Row-equilibrated determinant of a half model ('anti' 8x8, 'sym' 12x12);
    lam may be an array."""
    return equilibrated_det(_tri_matrix(np.asarray(lam, dtype=float), cls, constrained))


def triangle_c3_roots(lam_max):
    """Free-structure roots (lambda) by the C3 (rotation) decomposition,
    derived independently of the half models.  Beam k carries q^k w(xi),
    xi in [-1,1], q^3 = 1; conditions w''(+-1) = 0, w(1) = q w(-1),
    w'''(1) = q w'''(-1).  Splitting w into even/odd parts:
      A1 (q = 1, even):  tan l + tanh l = 0          (each beam free-free sym.)
      A2 (q = 1, odd):   sin l = 0                    (each beam pinned-pinned odd)
      E  (q = e^{+-2 pi i/3}, multiplicity 2):
         3 cos l cosh l (sin l cosh l - sinh l cos l)
           + sin l sinh l (sin l cosh l + cos l sinh l) = 0.
    Returns dict of lambda lists below lam_max (lambda > 0)."""
    fA1 = lambda l: np.sin(l) + np.cos(l) * np.tanh(l)
    fE = lambda l: (3 * np.cos(l) * (np.sin(l) - np.tanh(l) * np.cos(l))
                    + np.sin(l) * np.tanh(l) * (np.sin(l) + np.cos(l) * np.tanh(l)))
    return {"A1": roots_in(fA1, 0.3, lam_max, 0.01, vectorized=True),
            "A2": [k * _PI for k in range(1, int(lam_max / _PI) + 1)],
            "E": roots_in(fE, 0.3, lam_max, 0.01, vectorized=True)}


def triangle_eq25_N(l):
    """Printed Eq. 25 numerator (verified correct):
    (ch2l s2l - sh2l c2l)(chl sl - shl cl)/4 - sh2l s2l (1 + chl cl)/2."""
    ch, sh, c, s = np.cosh(l), np.sinh(l), np.cos(l), np.sin(l)
    ch2, sh2, c2, s2 = np.cosh(2 * l), np.sinh(2 * l), np.cos(2 * l), np.sin(2 * l)
    return (ch2 * s2 - sh2 * c2) * (ch * s - sh * c) / 4 - sh2 * s2 * (1 + ch * c) / 2


def triangle_eq25_D(l):
    """Printed Eq. 25 denominator (verified correct):
    shl sl (ch2l s2l - sh2l c2l) + sh2l s2l (chl sl - shl cl)."""
    ch, sh, c, s = np.cosh(l), np.sinh(l), np.cos(l), np.sin(l)
    ch2, sh2, c2, s2 = np.cosh(2 * l), np.sinh(2 * l), np.cos(2 * l), np.sin(2 * l)
    return sh * s * (ch2 * s2 - sh2 * c2) + sh2 * s2 * (ch * s - sh * c)


def _tri_roots(cls, constrained, lam_max):
    """lambda roots of a half model in (0.3, lam_max]."""
    if cls == "anti" and not constrained:
        # Eq. 25 D / (cosh l cosh 2l)
        f = lambda l: (np.tanh(l) * np.sin(l) * (np.sin(2 * l) - np.tanh(2 * l) * np.cos(2 * l))
                       + np.tanh(2 * l) * np.sin(2 * l) * (np.sin(l) - np.tanh(l) * np.cos(l)))
        return roots_in(f, 0.3, lam_max, 0.005, vectorized=True)
    if cls == "anti" and constrained:
        # 4 N / (cosh l cosh 2l)
        f = lambda l: ((np.sin(2 * l) - np.tanh(2 * l) * np.cos(2 * l)) * (np.sin(l) - np.tanh(l) * np.cos(l))
                       - 2 * np.tanh(2 * l) * np.sin(2 * l) * (1 / np.cosh(l) + np.cos(l)))
        return roots_in(f, 0.3, lam_max, 0.005, vectorized=True)
    f = lambda l: triangle_class_det(l, cls, constrained)
    return roots_in(f, 0.3, lam_max, 0.005, vectorized=True)


def _combine(lists, rtol=1e-9):
    """Merge lists of roots into [(value, count)] (values within rtol merged)."""
    allv = sorted((v, i) for i, lst in enumerate(lists) for v in lst)
    out = []
    for v, i in allv:
        if out and abs(v - out[-1][0]) <= rtol * v:
            out[-1][1][i] += 1
        else:
            cnt = [0] * len(lists)
            cnt[i] += 1
            out.append([v, cnt])
    return out


def _tri_port(cls, lam_max):
    """Poles and zeros (lambda, order) of the colocated port acting on class
    'cls': free multiplicity k, constrained k'; the other class is the same in
    both and drops out.  pole of order k-k' if > 0, zero of order k'-k if > 0."""
    free = _tri_roots(cls, False, lam_max)
    cons = _tri_roots(cls, True, lam_max)
    poles, zeros = [], []
    for v, (k, kp) in _combine([free, cons]):
        if k > kp:
            poles.append((v, k - kp))
        elif kp > k:
            zeros.append((v, kp - k))
    return poles, zeros


def _tri_list(which, n):
    lam_max = 6.0
    while True:
        if which == "natural":
            c3 = triangle_c3_roots(lam_max)
            lst = [(v, sum(k * w for k, w in zip(cnt, (1, 1, 2))))
                   for v, cnt in _combine([c3["A1"], c3["A2"], c3["E"]])]
        else:
            cls = "anti" if which.startswith("roll") else "sym"
            poles, zeros = _tri_port(cls, lam_max)
            lst = poles if which.endswith("poles") else zeros
        # drop the last entry (may be cut by lam_max) unless well inside
        lst = [(v, k) for v, k in lst if v < lam_max - 0.5]
        if len(lst) >= n:
            return [(float(v * v), int(k)) for v, k in lst[:n]]
        lam_max *= 1.5


def triangle_roll_poles(n):
    """Roll TF (rear-mid torque -> rear-mid slope) poles after exact
    cancellation: (omega, multiplicity), omega = l^2.  Free antisymmetric half
    model = printed Eq. 25 D(l) = 0 (= A2 u E modes)."""
    return _tri_list("roll_poles", n)


def triangle_roll_zeros(n):
    """Roll TF zeros: rear-mid slope held at 0 (antisymmetric class clamped at
    Mr) = printed Eq. 25 N(l) = 0."""
    return _tri_list("roll_zeros", n)


def triangle_pitch_poles(n):
    """Pitch TF poles after cancellation: symmetric class free modes minus the
    A1 (plunge) modes, which have zero side mid slopes and cancel exactly
    (= the E frequencies)."""
    return _tri_list("pitch_poles", n)


def triangle_pitch_zeros(n):
    """Pitch TF zeros: symmetric class with the side-beam mid slopes held at 0
    (12x12 half-model determinant), A1 modes cancelled."""
    return _tri_list("pitch_zeros", n)


def triangle_roll(n):
    return {"poles": triangle_roll_poles(n), "zeros": triangle_roll_zeros(n)}


def triangle_pitch(n):
    return {"poles": triangle_pitch_poles(n), "zeros": triangle_pitch_zeros(n)}


def triangle_natural(n):
    """All flexible natural frequencies of the free triangle, (omega, mult):
    A1 and A2 simple, E double (C3 decomposition, see triangle_c3_roots)."""
    return _tri_list("natural", n)


def triangle_rigid_body_modes():
    """Number of rigid-body modes (omega = 0) of the free triangle in
    out-of-plane motion: 3 (plunge: A1; roll and pitch rotation: the E pair).
    Each beam between moment-free corners has zero strain energy only when
    straight, so zero-energy states are the planes through the three corner
    displacements: dimension 3."""
    return 3


def _tri_tf(cls, s):
    out = []
    for sv in np.atleast_1d(np.asarray(s, dtype=complex)):
        lam = np.sqrt(np.sqrt(-sv * sv))
        A = _tri_matrix(lam, cls, False, load=True)
        rhs = np.zeros(A.shape[0], dtype=complex)
        if cls == "anti":
            rhs[1] = -0.5                                # w''(0+) = -Q_R/2
            c = np.linalg.solve(A, rhs)
            out.append(beam_rows(lam, 1.0, 0.0, 1) @ c[:4])
        else:
            rhs[9] = 1.0 / math.sqrt(3.0)                # w''(1-) - w''(1+) = Q_P/sqrt(3)
            c = np.linalg.solve(A, rhs)
            out.append((2.0 / math.sqrt(3.0)) * (beam_rows(lam, 1.0, 1.0, 1) @ c[4:8]))
    out = np.array(out)
    return out[0] if np.ndim(s) == 0 else out


def triangle_roll_tf(s):
    """phi/Q_R: torque at the rear-beam midpoint -> rear mid slope (half model,
    w''(0+) = -Q_R/2).  s in sqrt(EI/(sigma l^4)); -> 1/(2 s^2) (J = 2 sigma l^3).
    Equals N(l)/(l D(l)) with the printed Eq. 25 N, D (l^4 = -s^2)."""
    return _tri_tf("anti", s)


def triangle_pitch_tf(s):
    """theta_P/Q_P: each side-mid torque Q_P/sqrt(3) about the side's in-plane
    normal, sensor theta_P = (2/sqrt 3) x side mid slope (so a rigid pitch
    rotation reads theta_P); -> 1/(2 s^2)."""
    return _tri_tf("sym", s)
