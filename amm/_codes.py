"""Integer codes shared by the compiled kernels and the Python side (no numba import here)."""

PROFILE_SPIN_UP = 0    # prescribed hub rate, docs/theory/model.md §6, eq. (31) corrected
PROFILE_TORQUE = 1     # hub torque τ0 sin(2πt/T) on [0, T]

VARIANT_SIMPLIFIED = 0    # q2 only (paper eq. 30)
VARIANT_FULL = 1          # q1 and q2 integrated
VARIANT_QUASI_STATIC = 2  # q2 integrated, q1 condensed on its centrifugal stretch
VARIANT_RESIDUAL = 3      # low bending modes integrated, the high ones quasi-static
VARIANT_MODAL = 4         # the simplified model in clamped-mode coordinates (ΦᵀM2Φ = I)

WORK_ROWS = 16

# ints = (variant, free, profile, n, n_high, width, basis); reals = (p0, p1, schur0, j0)
# n: coordinates per integrated field; n_high: bending modes held quasi-static (residual
# variant); width: columns of the scratch array; basis: index in ops of the (n, n) matrix Φ
# that maps the integrated coordinates to the assumed-mode ones (q2 = Φη), so that the
# integrator measures its error there; -1 when the state is already in those coordinates
I_VARIANT, I_FREE, I_PROFILE, I_N, I_HIGH, I_WIDTH, I_BASIS = 0, 1, 2, 3, 4, 5, 6
R_P0, R_P1, R_SCHUR0, R_J0 = 0, 1, 2, 3
