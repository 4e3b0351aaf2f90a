"""Rolling-friction models (``rolling_friction off|cdt|epsd2``, docs/spec.md §6). Every module
answers the same question, as a pure scalar ``@njit`` function with one signature, so the composer
can plug any of them into ``_contact_core``:

``torque(m0, m1, m2, wr0, wr1, wr2, n0, n1, n2, f_spring, fn_c, kt, R, c, dt, update)``
    → (τ_r on i (3), spring torque to store (3))

``m`` is the stored epsd2 spring torque (history columns MR0..MR2), ``wr`` the relative spin
ω_i − ω_j with its component along n already removed, ``f_spring`` the normal model's elastic
k_n δ, ``fn_c`` the force it hands to friction, ``kt`` the tangential stiffness, R = R*.
The partner gets −τ_r. ``ROLLING`` says whether the model adds anything (the core skips the
call entirely when not), ``SPRING`` whether it keeps the spring torque in the history.
"""
from ..coefficients import MU_R
from ..declare import Property

ROLLING_MU = Property("coefficientRollingFriction", "peratomtypepair")


def rolling_summary(name: str):
    def line(c, R, wall):
        return f"; rolling_friction {name}: mu_r = {c[MU_R]:.6g}"
    return line
