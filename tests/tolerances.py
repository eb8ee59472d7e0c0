"""Named tolerances for the test suite: one place, no bare numbers in tests."""

# Floating-point identities of the spline basis (partition of unity, matrix forms).
BASIS_ATOL = 1e-12
# Exact derivatives against central finite differences with step FD_STEP.
FD_STEP = 1e-6
FD_RTOL = 1e-5
# Points that must lie on a trimming curve (parameter-space distance).
TRIM_ON_CURVE = 1e-9
# Mirror symmetry of the default mask (mask units).
MIRROR_ATOL = 1e-12
