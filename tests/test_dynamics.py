"""The dynamics of `screwkit.Robot` (MR Chapter 8), against values computed independently.

- closed forms of the planar two-link arm, with point masses (MR §8.1.1) and with uniform rods
  (Spong, Hutchinson & Vidyasagar), for M(θ), c(θ, θ̇), g(θ), τ, the Christoffel symbols, C(θ, θ̇),
  the energies and the tip-wrench torques;
- identities on the UR5, the book's 3-link robot and random spatial chains: M symmetric positive
  definite, forward dynamics inverting inverse dynamics, Γ from finite differences of M, g = ∂P/∂θ;
- task-space dynamics (MR §8.6), constrained dynamics and its projections (MR §8.7), simulation;
- refusals: shapes, NaN, robots without inertias, singular Jacobians, dependent constraints.
"""

import numpy as np
import pytest
import screwkit
from screwkit import robots

G0 = 9.81
N_STATES = 50   # random states per closed-form test (batched calls: cheap)


def rel_err(got, ref):
    """max |got - ref| / max(1, max |ref|)."""
    got, ref = np.asarray(got, dtype=float), np.asarray(ref, dtype=float)
    assert got.shape == ref.shape, f"shape {got.shape}, expected {ref.shape}"
    return float(np.max(np.abs(got - ref)) / max(1.0, float(np.max(np.abs(ref)))))


def translation(x, y=0.0, z=0.0):
    t = np.eye(4)
    t[:3, 3] = (x, y, z)
    return t


def rot_axis(axis, angle):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * k @ k


def point_mass(m):
    """The spatial inertia of a point mass m at the origin of its frame: diag(0, 0, 0, m, m, m)."""
    return np.diag([0.0, 0.0, 0.0, m, m, m])


# ---------------------------------------------------------------------------------------------
# closed forms of the planar two-link arm
# ---------------------------------------------------------------------------------------------
# Spong, Hutchinson & Vidyasagar, "Robot Modeling and Control" (Wiley 2006), §7.4, the planar
# elbow manipulator: links of lengths l1, l2 and masses m1, m2, centres of mass at lc1, lc2 along
# the links, moments of inertia I1, I2 about the centres of mass (about the z-axis), joints about
# z, gravity g in the -y direction:
#   d11 = m1 lc1² + m2 (l1² + lc2² + 2 l1 lc2 cos θ2) + I1 + I2
#   d12 = m2 (lc2² + l1 lc2 cos θ2) + I2,    d22 = m2 lc2² + I2
#   h = -m2 l1 lc2 sin θ2:  c1 = h (2 θ̇1 θ̇2 + θ̇2²),  c2 = -h θ̇1²
#   φ1 = (m1 lc1 + m2 l1) g cos θ1 + m2 lc2 g cos(θ1 + θ2),   φ2 = m2 lc2 g cos(θ1 + θ2)
# With lc_i = l_i and I_i = 0 these are the point-mass equations of MR §8.1.1 (Figure 8.1: point
# masses m1, m2 at the ends of links L1, L2, gravity g in the -ŷ direction):
#   M = [[m1 L1² + m2 (L1² + 2 L1 L2 c2 + L2²), m2 (L1 L2 c2 + L2²)], [m2 (L1 L2 c2 + L2²), m2 L2²]]
#   c = [-m2 L1 L2 s2 (2 θ̇1 θ̇2 + θ̇2²), m2 L1 L2 θ̇1² s2]
#   g = [(m1 + m2) L1 g c1 + m2 g L2 c12, m2 g L2 c12]

class TwoLink:
    def __init__(self, l1, l2, m1, m2, lc1=None, lc2=None, i1=0.0, i2=0.0):
        self.l1, self.l2, self.m1, self.m2 = l1, l2, m1, m2
        self.lc1 = l1 if lc1 is None else lc1
        self.lc2 = l2 if lc2 is None else lc2
        self.i1, self.i2 = i1, i2

    def mass_matrix(self, q):
        c2 = np.cos(q[1])
        m2, l1, lc1, lc2 = self.m2, self.l1, self.lc1, self.lc2
        d11 = self.m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + self.i1 + self.i2
        d12 = m2 * (lc2**2 + l1 * lc2 * c2) + self.i2
        d22 = m2 * lc2**2 + self.i2
        return np.array([[d11, d12], [d12, d22]])

    def _h(self, q):
        return -self.m2 * self.l1 * self.lc2 * np.sin(q[1])

    def velocity_forces(self, q, dq):
        h = self._h(q)
        return np.array([h * (2 * dq[0] * dq[1] + dq[1] ** 2), -h * dq[0] ** 2])

    def christoffel(self, q):
        """Γ[i, j, k] = ½ (∂M_ij/∂θ_k + ∂M_ik/∂θ_j − ∂M_jk/∂θ_i), worked out by hand from M above:
        only ∂/∂θ2 is non-zero, ∂M11 = 2h, ∂M12 = h, ∂M22 = 0."""
        h = self._h(q)
        gamma = np.zeros((2, 2, 2))
        gamma[0, 0, 1] = gamma[0, 1, 0] = gamma[0, 1, 1] = h
        gamma[1, 0, 0] = -h
        return gamma

    def gravity_forces(self, q, g=G0):
        c1, c12 = np.cos(q[0]), np.cos(q[0] + q[1])
        return np.array([(self.m1 * self.lc1 + self.m2 * self.l1) * g * c1 + self.m2 * self.lc2 * g * c12,
                         self.m2 * self.lc2 * g * c12])

    def potential_energy(self, q, g=G0):
        y1 = self.lc1 * np.sin(q[0])
        y2 = self.l1 * np.sin(q[0]) + self.lc2 * np.sin(q[0] + q[1])
        return self.m1 * g * y1 + self.m2 * g * y2

    def tip_jacobian(self, q):
        """The velocity of the tip point (x, y) for θ̇ (the planar 2R Jacobian, MR Example 5.1)."""
        s1, c1, s12, c12 = np.sin(q[0]), np.cos(q[0]), np.sin(q[0] + q[1]), np.cos(q[0] + q[1])
        return np.array([[-self.l1 * s1 - self.l2 * s12, -self.l2 * s12],
                         [self.l1 * c1 + self.l2 * c12, self.l2 * c12]])


def point_mass_arm(l1, l2, m1, m2, rng=None):
    """The MR §8.1.1 arm as a screwkit Robot: joint 1 about z at the origin, joint 2 about z at
    (l1, 0, 0); link frame {1} at mass m1 (the end of link 1), {2} at m2 and the end-effector at
    the end of link 2. With `rng`, every frame gets a random orientation (a point mass's inertia is
    the same in any orientation, so the dynamics must not change)."""
    rots = [rot_axis(rng.normal(size=3), rng.uniform(0, np.pi)) if rng is not None else np.eye(3)
            for _ in range(3)]
    poses = []
    for r, x in zip(rots, (l1, l1 + l2, l1 + l2), strict=True):
        t = translation(x)
        t[:3, :3] = r
        poses.append(t)
    frames = [poses[0], np.linalg.inv(poses[0]) @ poses[1], np.linalg.inv(poses[1]) @ poses[2]]
    screws = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -l1, 0]], dtype=float).T
    return screwkit.Robot.from_screws(poses[2], screws, link_frames=np.array(frames),
                                      inertias=np.array([point_mass(m1), point_mass(m2)]))


GRAVITY_Y = np.array([0.0, -G0, 0.0])

ARMS = {
    # (robot factory, closed form)
    "point_masses": (lambda rng: point_mass_arm(1.3, 0.7, 2.0, 1.5), TwoLink(1.3, 0.7, 2.0, 1.5)),
    "point_masses_rotated_frames": (lambda rng: point_mass_arm(0.9, 1.4, 0.6, 3.1, rng), TwoLink(0.9, 1.4, 0.6, 3.1)),
    # the shipped planar_2r: unit links, uniform 1 kg rods (I = m l² / 12 about the centre)
    "planar_2r_rods": (lambda rng: robots.load("planar_2r"), TwoLink(1.0, 1.0, 1.0, 1.0, 0.5, 0.5, 1 / 12, 1 / 12)),
}


def random_states(rng, n, count):
    return (rng.uniform(-np.pi, np.pi, (count, n)), rng.uniform(-3.0, 3.0, (count, n)),
            rng.uniform(-5.0, 5.0, (count, n)))


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_two_link_closed_form(arm):
    rng = np.random.default_rng(8100 + sorted(ARMS).index(arm))
    make, cf = ARMS[arm]
    robot = make(rng)
    qs, dqs, ddqs = random_states(rng, 2, N_STATES)
    mm = robot.mass_matrix(qs)
    c = robot.velocity_forces(qs, dqs)
    g = robot.gravity_forces(qs, gravity=GRAVITY_Y)
    tau = robot.inverse_dynamics(qs, dqs, ddqs, gravity=GRAVITY_Y)
    gamma = robot.christoffel(qs)
    cmat = robot.coriolis_matrix(qs, dqs)
    ke = robot.kinetic_energy(qs, dqs)
    pe = robot.potential_energy(qs, gravity=GRAVITY_Y)
    ddq_fd = robot.forward_dynamics(qs, dqs, tau, gravity=GRAVITY_Y)
    for i, (q, dq, ddq) in enumerate(zip(qs, dqs, ddqs, strict=True)):
        m_cf, c_cf, g_cf = cf.mass_matrix(q), cf.velocity_forces(q, dq), cf.gravity_forces(q)
        gamma_cf = cf.christoffel(q)
        where = f"{arm}, state {i}: q={q}, dq={dq}"
        assert rel_err(mm[i], m_cf) <= 1e-12, where
        assert rel_err(c[i], c_cf) <= 1e-12, where
        assert rel_err(g[i], g_cf) <= 1e-12, where
        assert rel_err(tau[i], m_cf @ ddq + c_cf + g_cf) <= 1e-12, where
        assert rel_err(gamma[i], gamma_cf) <= 1e-12, where
        assert rel_err(cmat[i], gamma_cf @ dq) <= 1e-12, where   # C_ij = Σ_k Γ_ijk θ̇_k
        assert rel_err(ke[i], 0.5 * dq @ m_cf @ dq) <= 1e-12, where
        assert rel_err(pe[i], cf.potential_energy(q)) <= 1e-12, where
        assert rel_err(ddq_fd[i], ddq) <= 1e-10, where   # through M⁻¹: cond(M) enters
    # one configuration alone gives the same as the batch row
    np.testing.assert_allclose(robot.mass_matrix(qs[3]), mm[3], rtol=0.0, atol=1e-15)
    np.testing.assert_allclose(robot.inverse_dynamics(qs[3], dqs[3], ddqs[3], gravity=GRAVITY_Y), tau[3],
                               rtol=0.0, atol=1e-13)


def test_two_link_default_gravity_is_minus_z():
    # the default gravity (0, 0, -9.81) is normal to the arm's plane: no gravity torque at all
    robot = point_mass_arm(1.3, 0.7, 2.0, 1.5)
    q = np.array([0.4, -1.1])
    np.testing.assert_allclose(robot.gravity_forces(q), 0.0, atol=1e-14)
    # and gravity along -y scales linearly
    np.testing.assert_allclose(robot.gravity_forces(q, gravity=2 * GRAVITY_Y),
                               TwoLink(1.3, 0.7, 2.0, 1.5).gravity_forces(q, 2 * G0), rtol=1e-13)


def test_two_link_tip_wrench_closed_form():
    """A wrench F = (m, f) applied by the end-effector, in its frame: τ = J_vᵀ (R f)_xy + (R m)_z
    for both joints (their axes are parallel to z), R = Rot(z, θ1 + θ2) the end-effector's orientation."""
    rng = np.random.default_rng(8110)
    cf = TwoLink(1.3, 0.7, 2.0, 1.5)
    robot = point_mass_arm(1.3, 0.7, 2.0, 1.5)
    for _ in range(N_STATES):
        q, dq, ddq = rng.uniform(-3, 3, (3, 2))
        f_tip = rng.normal(size=6) * 3.0
        r = rot_axis([0, 0, 1], q[0] + q[1])
        m_s, f_s = r @ f_tip[:3], r @ f_tip[3:]
        expected = cf.tip_jacobian(q).T @ f_s[:2] + m_s[2]
        assert rel_err(robot.end_effector_forces(q, f_tip), expected) <= 1e-12
        full = robot.inverse_dynamics(q, dq, ddq, gravity=GRAVITY_Y, f_tip=f_tip)
        assert rel_err(full, cf.mass_matrix(q) @ ddq + cf.velocity_forces(q, dq) + cf.gravity_forces(q) + expected) \
            <= 1e-12


# ---------------------------------------------------------------------------------------------
# identities on spatial robots
# ---------------------------------------------------------------------------------------------

def random_chain(rng, n):
    """A random spatial open chain with physical inertias: link frames at random poses (at the
    centres of mass), joint i a revolute axis in a random direction through a random point (a few
    prismatic), principal moments satisfying the triangle inequality, masses 0.5 .. 5 kg."""
    poses = []
    for _ in range(n + 1):
        t = translation(*rng.uniform(-1.0, 1.0, 3))
        t[:3, :3] = rot_axis(rng.normal(size=3), rng.uniform(0, np.pi))
        poses.append(t)
    screws, types = [], []
    for i in range(n):
        w = rng.normal(size=3)
        w /= np.linalg.norm(w)
        if i == 2:   # one prismatic joint
            screws.append(np.r_[np.zeros(3), w])
            types.append("prismatic")
        else:
            screws.append(np.r_[w, -np.cross(w, rng.uniform(-1.0, 1.0, 3))])
            types.append("revolute")
    frames = [poses[0]] + [np.linalg.inv(poses[i - 1]) @ poses[i] for i in range(1, n + 1)]
    inertias = []
    for _ in range(n):
        a, b = rng.uniform(0.01, 0.3, 2)
        principal = np.array([a, b, rng.uniform(abs(a - b), a + b)])   # |a - b| <= c <= a + b
        r = rot_axis(rng.normal(size=3), rng.uniform(0, np.pi))
        g = np.zeros((6, 6))
        g[:3, :3] = r @ np.diag(principal) @ r.T
        g[3:, 3:] = rng.uniform(0.5, 5.0) * np.eye(3)
        inertias.append(g)
    return screwkit.Robot.from_screws(poses[-1], np.array(screws).T, link_frames=np.array(frames),
                                      inertias=np.array(inertias), joint_types=types)


SPATIAL = {
    "ur5": lambda: robots.load("ur5"),
    "three_link": lambda: robots.load("three_link"),
    "random6": lambda: random_chain(np.random.default_rng(8200), 6),
    "random7": lambda: random_chain(np.random.default_rng(8201), 7),
}


@pytest.mark.parametrize("name", sorted(SPATIAL))
def test_mass_matrix_is_symmetric_positive_definite(name):
    robot = SPATIAL[name]()
    rng = np.random.default_rng(8210)
    qs = rng.uniform(-np.pi, np.pi, (200, robot.dof))
    mm = robot.mass_matrix(qs)
    assert mm.shape == (200, robot.dof, robot.dof)
    np.testing.assert_allclose(mm, np.swapaxes(mm, -1, -2), rtol=0.0, atol=1e-13 * np.abs(mm).max())
    assert np.linalg.eigvalsh(mm).min() > 0.0
    # M ddq is the acceleration part of inverse dynamics (no velocity, no gravity)
    ddqs = rng.normal(size=qs.shape)
    id_acc = robot.inverse_dynamics(qs, np.zeros_like(qs), ddqs, gravity=np.zeros(3))
    assert rel_err(id_acc, np.einsum("bij,bj->bi", mm, ddqs)) <= 1e-12


@pytest.mark.parametrize("name", sorted(SPATIAL))
def test_forward_dynamics_inverts_inverse_dynamics(name):
    robot = SPATIAL[name]()
    rng = np.random.default_rng(8220)
    k, n = 200, robot.dof
    qs, dqs, ddqs = random_states(rng, n, k)
    gravity = rng.normal(size=(k, 3)) * 5.0
    f_tip = rng.normal(size=(k, 6))
    tau = robot.inverse_dynamics(qs, dqs, ddqs, gravity=gravity, f_tip=f_tip)
    back = robot.forward_dynamics(qs, dqs, tau, gravity=gravity, f_tip=f_tip)
    cond = np.linalg.cond(robot.mass_matrix(qs)).max()
    assert rel_err(back, ddqs) <= 1e-14 * cond + 1e-12
    # and the decomposition τ = M ddq + c + g + Jᵀ F_tip, each part by its own method
    parts = (np.einsum("bij,bj->bi", robot.mass_matrix(qs), ddqs) + robot.velocity_forces(qs, dqs)
             + robot.gravity_forces(qs, gravity=gravity) + robot.end_effector_forces(qs, f_tip))
    assert rel_err(tau, parts) <= 1e-12
    # Jᵀ F_tip is the body Jacobian's transpose on the end-effector-frame wrench
    jb = robot.jacobian(qs, "body")
    assert rel_err(robot.end_effector_forces(qs, f_tip), np.einsum("bji,bj->bi", jb, f_tip)) <= 1e-12


def _dmass(robot, q, h=1e-5):
    """∂M/∂θ_k by central differences: (n, n, n), the last index k."""
    n = robot.dof
    steps = np.eye(n) * h
    return np.stack([(robot.mass_matrix(q + s) - robot.mass_matrix(q - s)) / (2 * h) for s in steps], axis=-1)


@pytest.mark.parametrize("name", sorted(SPATIAL))
def test_christoffel_and_coriolis_from_finite_differences(name):
    robot = SPATIAL[name]()
    rng = np.random.default_rng(8230)
    for _ in range(10):
        q, dq = rng.uniform(-np.pi, np.pi, robot.dof), rng.uniform(-2.0, 2.0, robot.dof)
        gamma = robot.christoffel(q)
        assert gamma.shape == (robot.dof,) * 3
        np.testing.assert_allclose(gamma, np.swapaxes(gamma, 1, 2), rtol=0.0, atol=1e-14 * np.abs(gamma).max())
        dm = _dmass(robot, q)   # dm[i, j, k] = ∂M_ij/∂θ_k
        expected = 0.5 * (dm + np.transpose(dm, (0, 2, 1)) - np.transpose(dm, (2, 0, 1)))
        assert rel_err(gamma, expected) <= 1e-7
        c = robot.velocity_forces(q, dq)
        assert rel_err(np.einsum("ijk,j,k->i", gamma, dq, dq), c) <= 1e-12
        cmat = robot.coriolis_matrix(q, dq)
        assert rel_err(cmat @ dq, c) <= 1e-12
        mdot = dm @ dq
        skew = mdot - 2 * cmat
        np.testing.assert_allclose(skew, -skew.T, rtol=0.0, atol=1e-7 * max(1.0, np.abs(mdot).max()))


@pytest.mark.parametrize("name", sorted(SPATIAL))
def test_energies(name):
    robot = SPATIAL[name]()
    rng = np.random.default_rng(8240)
    qs, dqs, _ = random_states(rng, robot.dof, 100)
    ke = robot.kinetic_energy(qs, dqs)
    assert ke.shape == (100,)
    expected = 0.5 * np.einsum("bi,bij,bj->b", dqs, robot.mass_matrix(qs), dqs)
    assert rel_err(ke, expected) <= 1e-12
    assert isinstance(robot.kinetic_energy(qs[0], dqs[0]), float)
    assert isinstance(robot.potential_energy(qs[0]), float)
    # gravity_forces = ∂P/∂θ (central differences)
    gravity = rng.normal(size=3) * 5.0
    h = 1e-6

    def pe(q):
        return robot.potential_energy(q, gravity=gravity)

    for q in qs[:10]:
        grad = np.array([(pe(q + s) - pe(q - s)) / (2 * h) for s in np.eye(robot.dof) * h])
        assert rel_err(robot.gravity_forces(q, gravity=gravity), grad) <= 1e-7


# ---------------------------------------------------------------------------------------------
# task-space dynamics (MR §8.6)
# ---------------------------------------------------------------------------------------------

def _jdot_body(robot, q, dq, h=1e-6):
    return (robot.jacobian(q + h * dq, "body") - robot.jacobian(q - h * dq, "body")) / (2 * h)


def _ur5_regular_state(rng):
    q = rng.uniform(-np.pi, np.pi, 6)
    q[2] = rng.choice([-1.0, 1.0]) * rng.uniform(0.3, 2.8)   # elbow away from 0 and pi
    q[4] = rng.choice([-1.0, 1.0]) * rng.uniform(0.3, 2.8)   # wrist away from 0 and pi
    return q


def test_task_space_dynamics_reproduces_the_joint_torques():
    robot = robots.load("ur5")
    rng = np.random.default_rng(8300)
    checked = 0
    while checked < 40:
        q = _ur5_regular_state(rng)
        if np.linalg.cond(robot.jacobian(q, "body")) > 1e3:   # skip the other (shoulder) singularity zone
            continue
        dq, ddq = rng.uniform(-1.5, 1.5, 6), rng.uniform(-3.0, 3.0, 6)
        gravity = rng.normal(size=3) * 5.0
        lam, eta = robot.task_space_dynamics(q, dq, gravity=gravity)
        assert lam.shape == (6, 6) and eta.shape == (6,)
        jb = robot.jacobian(q, "body")
        jdot = _jdot_body(robot, q, dq)
        vdot = jb @ ddq + jdot @ dq
        tau = robot.inverse_dynamics(q, dq, ddq, gravity=gravity)
        assert rel_err(jb.T @ (lam @ vdot + eta), tau) <= 1e-6
        # Λ = J⁻ᵀ M J⁻¹ (MR eq. 8.90), symmetric positive definite
        jinv = np.linalg.inv(jb)
        assert rel_err(lam, jinv.T @ robot.mass_matrix(q) @ jinv) <= 1e-9
        np.testing.assert_allclose(lam, lam.T, rtol=0.0, atol=1e-12 * np.abs(lam).max())
        assert np.linalg.eigvalsh(lam).min() > 0
        # η = J⁻ᵀ h − Λ J̇ θ̇ (MR eq. 8.91), h = c + g
        h = robot.velocity_forces(q, dq) + robot.gravity_forces(q, gravity=gravity)
        assert rel_err(eta, jinv.T @ h - lam @ jdot @ dq) <= 1e-6
        checked += 1


def test_task_space_dynamics_refuses_singular_and_non_square():
    robot = robots.load("ur5")
    rng = np.random.default_rng(8310)
    for _ in range(5):
        q = _ur5_regular_state(rng)
        q[4] = 0.0   # wrist singularity: joints 4 and 6 aligned
        with pytest.raises(screwkit.ScrewkitError, match="singular"):
            robot.task_space_dynamics(q, rng.normal(size=6))
    q = _ur5_regular_state(rng)
    q[2] = 0.0       # elbow stretched out
    with pytest.raises(screwkit.ScrewkitError, match="singular"):
        robot.task_space_dynamics(q, np.zeros(6))
    seven = SPATIAL["random7"]()
    with pytest.raises(screwkit.ScrewkitError, match="7 joints"):
        seven.task_space_dynamics(np.zeros(7), np.zeros(7))
    with pytest.raises(screwkit.ScrewkitError):
        robots.load("three_link").task_space_dynamics(np.zeros(3), np.zeros(3))


# ---------------------------------------------------------------------------------------------
# constrained dynamics (MR §8.7)
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("k", [1, 2, 3, 5])
def test_constrained_dynamics(k):
    robot = robots.load("ur5")
    n = robot.dof
    rng = np.random.default_rng(8400 + k)
    for _ in range(20):
        q, dq, _ = random_states(rng, n, 1)
        q, dq = q[0], dq[0]
        tau = rng.uniform(-30.0, 30.0, n)
        a = rng.normal(size=(k, n))
        gravity = rng.normal(size=3) * 5.0
        ddq, lam = robot.constrained_dynamics(q, dq, tau, a, gravity=gravity)
        assert ddq.shape == (n,) and lam.shape == (k,)
        mm = robot.mass_matrix(q)
        h = robot.inverse_dynamics(q, dq, np.zeros(n), gravity=gravity)
        scale = max(1.0, np.abs(tau).max(), np.abs(h).max())
        np.testing.assert_allclose(a @ ddq, 0.0, atol=1e-10 * max(1.0, np.abs(ddq).max()))
        np.testing.assert_allclose(mm @ ddq + h + a.T @ lam, tau, rtol=0.0, atol=1e-10 * scale)
        # the same from the KKT system [[M, Aᵀ], [A, 0]] [θ̈; λ] = [τ − h; 0], solved here
        kkt = np.block([[mm, a.T], [a, np.zeros((k, k))]])
        sol = np.linalg.solve(kkt, np.r_[tau - h, np.zeros(k)])
        assert rel_err(np.r_[ddq, lam], sol) <= 1e-8
        # with A θ̈ = −Ȧθ̇ given
        a_dot_dq = rng.normal(size=k)
        ddq2, lam2 = robot.constrained_dynamics(q, dq, tau, a, gravity=gravity, a_dot_dq=a_dot_dq)
        np.testing.assert_allclose(a @ ddq2, -a_dot_dq, atol=1e-10 * max(1.0, np.abs(ddq2).max()))
        np.testing.assert_allclose(mm @ ddq2 + h + a.T @ lam2, tau, rtol=0.0, atol=1e-10 * scale)

        p, p_ddq = robot.constraint_projections(q, a)
        assert p.shape == p_ddq.shape == (n, n)
        assert np.linalg.matrix_rank(p, tol=1e-9) == n - k
        assert np.linalg.matrix_rank(p_ddq, tol=1e-9) == n - k
        minv = np.linalg.inv(mm)
        # MR eq. 8.100-8.102: P = I − Aᵀ(A M⁻¹ Aᵀ)⁻¹ A M⁻¹,  P_ddq = M⁻¹ P M
        p_expected = np.eye(n) - a.T @ np.linalg.solve(a @ minv @ a.T, a @ minv)
        assert rel_err(p, p_expected) <= 1e-9
        assert rel_err(p_ddq, minv @ p_expected @ mm) <= 1e-9
        assert rel_err(p @ p, p) <= 1e-9 and rel_err(p_ddq @ p_ddq, p_ddq) <= 1e-9   # projections
        # P τ = P (M θ̈ + h) and P_ddq θ̈ = P_ddq M⁻¹ (τ − h) = θ̈
        assert rel_err(p @ tau, p @ (mm @ ddq + h)) <= 1e-9
        assert rel_err(p_ddq @ ddq, p_ddq @ minv @ (tau - h)) <= 1e-9
        assert rel_err(p_ddq @ ddq, ddq) <= 1e-9


def test_dependent_constraints_raise():
    robot = robots.load("ur5")
    rng = np.random.default_rng(8410)
    q = rng.uniform(-1, 1, 6)
    row = rng.normal(size=6)
    for a in (np.array([row, 2.0 * row]),                       # proportional rows
              np.array([row, rng.normal(size=6), np.zeros(6)])):  # a zero row
        with pytest.raises(screwkit.ScrewkitError, match="dependent"):
            robot.constrained_dynamics(q, np.zeros(6), np.zeros(6), a)
        with pytest.raises(screwkit.ScrewkitError, match="dependent"):
            robot.constraint_projections(q, a)
    r1, r2 = rng.normal(size=(2, 6))
    a = np.array([r1, r2, r1 - 3.0 * r2])                         # a combination of the others
    with pytest.raises(screwkit.ScrewkitError, match="dependent"):
        robot.constrained_dynamics(q, np.zeros(6), np.zeros(6), a)
    with pytest.raises(screwkit.ShapeError):
        robot.constrained_dynamics(q, np.zeros(6), np.zeros(6), np.zeros((2, 5)))
    with pytest.raises(screwkit.ShapeError):
        robot.constraint_projections(q, rng.normal(size=(6, 6)))   # k = n leaves no motion


# ---------------------------------------------------------------------------------------------
# simulation
# ---------------------------------------------------------------------------------------------

def _euler(robot, q0, dq0, taus, dt, substeps, gravity, f_tips=None):
    """The book's ForwardDynamicsTrajectory loop, written out: EulerStep with the old θ̇ and θ̈."""
    qs, dqs = [np.array(q0, dtype=float)], [np.array(dq0, dtype=float)]
    q, dq = qs[0].copy(), dqs[0].copy()
    h = dt / substeps
    for i in range(len(taus) - 1):
        for _ in range(substeps):
            ddq = robot.forward_dynamics(q, dq, taus[i], gravity=gravity,
                                         f_tip=None if f_tips is None else f_tips[i])
            q, dq = q + h * dq, dq + h * ddq
        qs.append(q.copy())
        dqs.append(dq.copy())
    return np.array(qs), np.array(dqs)


def test_simulate_is_euler_on_forward_dynamics():
    robot = robots.load("ur5")
    rng = np.random.default_rng(8500)
    q0, dq0 = rng.uniform(-2, 2, 6), rng.normal(size=6) * 0.3
    gravity = np.array([0.0, 0.0, -9.81])
    taus = robot.gravity_forces(q0, gravity=gravity) + rng.normal(size=(12, 6))
    f_tips = rng.normal(size=(12, 6))
    qs, dqs = robot.simulate(q0, dq0, taus, 0.01, gravity=gravity, f_tips=f_tips, substeps=3)
    assert qs.shape == dqs.shape == (12, 6)
    np.testing.assert_array_equal(qs[0], q0)
    np.testing.assert_array_equal(dqs[0], dq0)
    ref_q, ref_dq = _euler(robot, q0, dq0, taus, 0.01, 3, gravity, f_tips)
    assert rel_err(qs, ref_q) <= 1e-11 and rel_err(dqs, ref_dq) <= 1e-11
    # the default gravity is (0, 0, -9.81), and no f_tips means zero wrenches
    default = robot.simulate(q0, dq0, taus, 0.01, substeps=3)
    ref_q, ref_dq = _euler(robot, q0, dq0, taus, 0.01, 3, gravity)
    assert rel_err(default[0], ref_q) <= 1e-11 and rel_err(default[1], ref_dq) <= 1e-11


@pytest.mark.parametrize("name", ["ur5", "three_link", "random7"])
def test_holding_torques_keep_the_robot_still(name):
    robot = SPATIAL[name]()
    rng = np.random.default_rng(8510)
    gravity = rng.normal(size=3) * 5.0
    for _ in range(3):
        q0 = rng.uniform(-np.pi, np.pi, robot.dof)
        hold = robot.gravity_forces(q0, gravity=gravity)
        qs, dqs = robot.simulate(q0, np.zeros(robot.dof), np.tile(hold, (50, 1)), 0.01, gravity=gravity, substeps=4)
        np.testing.assert_allclose(qs, np.tile(q0, (50, 1)), rtol=0.0, atol=1e-10)
        np.testing.assert_allclose(dqs, 0.0, atol=1e-10)
    # and without them it falls
    qs, _ = robot.simulate(q0, np.zeros(robot.dof), np.zeros((50, robot.dof)), 0.01, gravity=gravity)
    assert np.abs(qs[-1] - q0).max() > 1e-3


def _energy_drift(robot, q0, dq0, substeps, gravity, steps=40, dt=0.02):
    qs, dqs = robot.simulate(q0, dq0, np.zeros((steps, robot.dof)), dt, gravity=gravity, substeps=substeps)
    ke = robot.kinetic_energy(qs, dqs)
    e = ke + robot.potential_energy(qs, gravity=gravity)
    return float(np.abs(e - e[0]).max() / ke.max())   # relative to the motion's kinetic energy


@pytest.mark.parametrize("with_gravity", [False, True], ids=["no_gravity", "gravity"])
def test_energy_is_nearly_conserved_and_euler_drift_shrinks_with_substeps(with_gravity):
    robot = robots.load("ur5")
    rng = np.random.default_rng(8520)
    gravity = np.array([0.0, 0.0, -9.81]) if with_gravity else np.zeros(3)
    q0, dq0 = rng.uniform(-2, 2, 6), rng.uniform(-1.0, 1.0, 6)
    drifts = [_energy_drift(robot, q0, dq0, s, gravity) for s in (4, 16, 64, 256)]
    # explicit Euler gains energy, by O(h) over a fixed time: each 4x more substeps cut it ~4x
    # (measured, relative to the largest kinetic energy: 5.8e-4 .. 9.0e-6 without gravity,
    # 8.4e-2 .. 1.1e-3 with gravity, where the arm falls)
    assert drifts[0] > drifts[1] > drifts[2] > drifts[3], drifts
    for a, b in zip(drifts, drifts[1:], strict=False):
        assert 2.5 < a / b < 6.0, drifts
    assert drifts[3] < 2e-3, drifts


def test_simulate_refuses_bad_steps():
    robot = robots.load("three_link")
    for dt, substeps in [(0.0, 1), (-0.1, 1), (0.1, 0), (np.nan, 1)]:
        with pytest.raises(screwkit.ScrewkitError):
            robot.simulate(np.zeros(3), np.zeros(3), np.zeros((3, 3)), dt, substeps=substeps)
    with pytest.raises(screwkit.ShapeError):
        robot.simulate(np.zeros(3), np.zeros(3), np.zeros((3, 2)), 0.1)
    with pytest.raises(screwkit.ShapeError):
        robot.simulate(np.zeros(3), np.zeros(3), np.zeros((3, 3)), 0.1, f_tips=np.zeros((2, 6)))


# ---------------------------------------------------------------------------------------------
# bad input
# ---------------------------------------------------------------------------------------------

def _dynamics_calls(robot, n):
    z = np.full(n, 0.3)   # for the UR5 a regular configuration (task_space_dynamics checks that first)
    a = np.eye(n)[:1]
    return {
        "inverse_dynamics": lambda: robot.inverse_dynamics(z, z, z),
        "mass_matrix": lambda: robot.mass_matrix(z),
        "velocity_forces": lambda: robot.velocity_forces(z, z),
        "gravity_forces": lambda: robot.gravity_forces(z),
        "end_effector_forces": lambda: robot.end_effector_forces(z, np.zeros(6)),
        "coriolis_matrix": lambda: robot.coriolis_matrix(z, z),
        "christoffel": lambda: robot.christoffel(z),
        "forward_dynamics": lambda: robot.forward_dynamics(z, z, z),
        "kinetic_energy": lambda: robot.kinetic_energy(z, z),
        "potential_energy": lambda: robot.potential_energy(z),
        "task_space_dynamics": lambda: robot.task_space_dynamics(z, z),
        "constrained_dynamics": lambda: robot.constrained_dynamics(z, z, z, a),
        "constraint_projections": lambda: robot.constraint_projections(z, a),
        "simulate": lambda: robot.simulate(z, z, np.zeros((2, n)), 0.1),
    }


@pytest.mark.parametrize("method", sorted(_dynamics_calls(None, 7)))
def test_a_robot_without_inertias_says_so(method):
    # the panda's kinematics with its link frames but no inertias
    panda = robots.load("panda")
    kinematic = screwkit.Robot.from_screws(panda.home, panda.screws_space, link_frames=panda.link_frames)
    assert kinematic.inertias is None
    # (it has 7 joints: task_space_dynamics refuses it for that first; the 6-joint robot
    # below, the UR5's kinematics without its inertias, reaches the missing-inertia error)
    if method != "task_space_dynamics":
        with pytest.raises(screwkit.ScrewkitError, match=r"has no inertias \(the book.s Glist\)"):
            _dynamics_calls(kinematic, 7)[method]()
    ur5 = robots.load("ur5")
    bare = screwkit.Robot.from_screws(ur5.home, ur5.screws_space)
    assert bare.inertias is None and bare.link_frames is None
    with pytest.raises(screwkit.ScrewkitError, match=r"has no link frames and inertias \(the book.s Mlist and Glist\)"):
        _dynamics_calls(bare, 6)[method]()


def test_wrong_shapes_and_non_finite_values_are_refused():
    robot = robots.load("ur5")
    z = np.zeros(6)
    with pytest.raises(screwkit.ShapeError):
        robot.mass_matrix(np.zeros(5))
    with pytest.raises(screwkit.ShapeError):
        robot.inverse_dynamics(z, np.zeros(5), z)
    with pytest.raises(screwkit.ShapeError):
        robot.inverse_dynamics(z, z, z, gravity=[0.0, -9.81])
    with pytest.raises(screwkit.ShapeError):
        robot.inverse_dynamics(z, z, z, f_tip=np.zeros(3))
    with pytest.raises(screwkit.ShapeError):
        robot.forward_dynamics(z, z, np.zeros(7))
    with pytest.raises(screwkit.ShapeError):
        robot.end_effector_forces(z, np.zeros((6, 6, 1)))
    with pytest.raises(screwkit.ShapeError):
        robot.inverse_dynamics(np.zeros((4, 6)), np.zeros((3, 6)), np.zeros((4, 6)))   # batches disagree
    with pytest.raises(screwkit.NonFiniteError):
        robot.inverse_dynamics(z, z, np.r_[np.nan, np.zeros(5)])
    with pytest.raises(screwkit.NonFiniteError):
        robot.mass_matrix(np.r_[np.inf, np.zeros(5)])
    with pytest.raises(screwkit.NonFiniteError):
        robot.gravity_forces(z, gravity=[0.0, np.nan, -9.81])
    with pytest.raises(screwkit.NonFiniteError):
        robot.forward_dynamics(z, z, np.r_[np.zeros(5), -np.inf])
    with pytest.raises(screwkit.NonFiniteError):
        robot.constrained_dynamics(z, z, z, np.r_[[np.nan], np.ones(5)][None])
    with pytest.raises(screwkit.NonFiniteError):
        robot.simulate(z, z, np.full((2, 6), np.nan), 0.1)


def test_non_positive_definite_inertias_are_refused():
    screws = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1.0, 0]], dtype=float).T
    frames = np.array([translation(1.0), translation(1.0), np.eye(4)])
    home = translation(2.0)
    ok = point_mass(1.0)
    # a point mass is positive semi-definite: accepted
    screwkit.Robot.from_screws(home, screws, link_frames=frames, inertias=np.array([ok, ok]))
    bad = {
        "negative mass": np.diag([0.1, 0.1, 0.1, -1.0, -1.0, -1.0]),
        "negative moment": np.diag([-0.1, 0.1, 0.1, 1.0, 1.0, 1.0]),
        "indefinite coupling": np.block([[np.eye(3) * 0.01, np.eye(3)], [np.eye(3), np.eye(3)]]),
    }
    for what, g in bad.items():
        assert np.linalg.eigvalsh(g).min() < 0, what
        with pytest.raises(screwkit.ModelError):
            screwkit.Robot.from_screws(home, screws, link_frames=frames, inertias=np.array([ok, g]))
    with pytest.raises(screwkit.ModelError):   # not symmetric
        g = np.eye(6)
        g[0, 1] = 0.5
        screwkit.Robot.from_screws(home, screws, link_frames=frames, inertias=np.array([ok, g]))
    with pytest.raises(screwkit.ScrewkitError):   # NaN in an inertia
        g = np.eye(6)
        g[2, 2] = np.nan
        screwkit.Robot.from_screws(home, screws, link_frames=frames, inertias=np.array([ok, g]))
    with pytest.raises(screwkit.ModelError):   # link frames whose product is not M
        screwkit.Robot.from_screws(translation(3.0), screws, link_frames=frames, inertias=np.array([ok, ok]))
    with pytest.raises(screwkit.ScrewkitError):   # inertias without link frames, or the wrong count
        screwkit.Robot.from_screws(home, screws, link_frames=frames, inertias=np.array([ok]))
