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

# Muscles, files and motion (tests/test_muscles_*.py, test_files_*.py, test_motion.py).
# Muscle arithmetic against hand values and the loop reference (mask units).
DISPLACEMENT_ATOL = 1e-12
# Continuity when a second zipper starts: it goes from 0 to CONTINUITY_EPS and no control
# point may move more than CONTINUITY_GAIN * CONTINUITY_EPS (the rule's bound is 2x).
CONTINUITY_EPS = 1e-9
CONTINUITY_GAIN = 4.0
# The cosine curve frame by frame against its closed form (mask units).
COSINE_ATOL = 1e-12
# Appearance on the default mask's mesh, each AU at zipmax: the least movement of a
# landmark that counts as "moves" (mask units), and the most a still one may move.
APPEARANCE_MIN = 0.02
STILL_ATOL = 1e-12
# A left-only AU: a right-side landmark moves at most this fraction of its left twin (the
# B-spline support of the innermost column, 0.11 from the midline, reaches the right inner
# brow: L1 moves it 3 % as far as the left one).
LEFT_ONLY_LEAK = 0.04
# Mirror symmetry of the moved mesh under symmetry ON (mask units).
MESH_MIRROR_ATOL = 1e-9

# --- skin -------------------------------------------------------------------------
# Second derivatives either side of a knot: "continuous" means they agree to this
# relative to their size (C2); a doubled knot must jump by more than CURVATURE_JUMP_MIN.
KNOT_SIDE_EPS = 1e-9
C2_RTOL = 1e-5
CURVATURE_JUMP_MIN = 0.05
# How near the default mask's surface passes to the appendix landmarks (mask units).
LANDMARK_ATOL = 0.06
# The float32 evaluation against float64 (mask units, unit normals).
FLOAT32_ATOL = 1e-5
# Minimum vertex count of the default tessellation (issue: >= 40,000).
DEFAULT_MIN_VERTICES = 40_000

# --- exchange (USD, glTF, AU tracks) ------------------------------------------------
# Points read back from an exported file against the mesh of the same pose (the issue's).
EXPORT_ROUNDTRIP_ATOL = 1e-5
# UsdSkel's (or a glTF reader's) blend of the exported shapes against ours: float32 sums.
BLEND_READBACK_ATOL = 1e-6
# In-between weights: exact arithmetic on a handful of floats.
LEVEL_MIX_ATOL = 1e-12

# --- the film look (tests/test_render_film.py) ------------------------------------------
# The least colour difference between the lips and the cheek (CIEDE2000).
LIP_CHEEK_DELTA_E_MIN = 5.0
# Zone texels that count as "in" a zone (its weight at least this).
ZONE_IN = 0.8
# A wrinkle's normal tilt seen by the BSDF: light from the side its slope faces is brighter
# than light from the other, relative to the neutral face, by at least this factor.
WRINKLE_TILT_GAIN = 1.1

# --- the skin's shell (tests/test_face_shell.py) -----------------------------------------
# A 2 mm shell's volume against its outer area times the thickness: the inner surface is
# smaller where the skin is convex and larger where concave.
SHELL_VOLUME_RTOL = 0.05
# Where a pose bunches the skin into ridges tighter than the shell's thickness (the brows
# of 1+2, the glabella of 4) the inner copy folds: at most this share of the shell's
# triangles (measured at 2 mm: 14 of 11,712 for 1+2+4+6+9+12+17, 6 for 1+2, 0 at rest;
# at 3 mm 51, 30, 0).
SHELL_FOLD_MAX_SHARE = 0.005
# The inner surface's depth below the outer (mask units; float32 positions).
SHELL_DEPTH_ATOL = 1e-6

# --- the sss skin (tests/test_render_sss.py) ----------------------------------------------
# Lit only from behind (tests/data/scenes/backlit.toml, 48x48, 16 spp), the sss skin's
# image is at least this many times the film skin's: the rims let the light through
# (measured x2.5: 0.199 against 0.080; x3.4 at 96x96, 64 spp, where the glow shows on the
# border's outline, the upper rims of the eye openings and the nostrils).
SSS_BACKLIT_GAIN = 2.0

# --- parts (head, lids, lips, teeth, strands) and the canonical face -----------------
# A similarity fit of exact, transformed points recovers them (float64 SVD).
FIT_ATOL = 1e-9
# The head's first ring against the skin's border (both float32 positions: identical).
SEAM_ATOL = 0.0
# The head's tangent at the seam against the skin's (cosine of the angle between the
# outward tangents): the head leaves the mask smoothly.
SEAM_TANGENT_COS = 0.95

# --- the facepath integrator (tests/test_render_integrator.py) ----------------------
# Its image against path's at 512 spp each: the whole frame's mean, and the worst 8x8
# block (relative): a light missed or counted twice moves a block by >= 5 %.
INTEGRATOR_MEAN_RTOL = 0.005
INTEGRATOR_BLOCK_RTOL = 0.03
# Noise between seeds at 16 spp: path's over facepath's at least this (measured 2.2 at 256x256).
INTEGRATOR_NOISE_GAIN = 1.5
# With one light facepath is path sample for sample: float32 rounding of another op order.
INTEGRATOR_SAME_RTOL = 1e-5

# --- adaptive tessellation (tests/test_skin_adaptive.py) ----------------------------
# At the studio's 512x512 screen scale the adaptive mesh has at most this share of the
# uniform mesh's triangles (measured 18 %).
ADAPTIVE_MAX_SHARE = 0.25
# The surface between adaptive vertices stays within this many times the chord tolerance
# along the normal (the kappa R^2 / 2 bound; measured 0.67x at the default mask's worst).
ADAPTIVE_CHORD_SLACK = 1.0
# Coverage (alpha) of a pixel, adaptive against uniform at 64 spp: two samples' worth.
ADAPTIVE_COVERAGE_ATOL = 2 / 64
# Mean FLIP, adaptive against uniform, same seed (the two seeds' noise floor is ~0.025).
ADAPTIVE_FLIP_MAX = 0.01
# The fundamental-form curvature against II/I over 720 directions (finite differences).
CURVATURE_RTOL = 1e-3
# --- the eyes (tests/test_face_lids.py, test_face_gaze.py) ---------------------------
# At rest, at least this share of each iris is seen from a frontal camera (measured 0.87).
IRIS_VISIBLE_MIN = 0.7
# A margin that "does not move" moves by at most this (degrees on the globe).
LID_STILL_DEG = 0.5
# With the brows raised (1+2) the opening's inner corner rides up the globe and a few
# lid triangles there fold: at most this share (measured 3 of 1,500 at density 3000).
LID_FOLD_MAX_SHARE = 0.01
# Gaze angles against their wanted values (degrees; float arithmetic on a few numbers).
GAZE_ATOL_DEG = 1e-6

# --- mattes, motion blur, denoising, depth of field (tests/test_render_frame.py) -------
# A pixel at a part's centre belongs to it: its Cryptomatte coverage at least this.
MATTE_CENTRE_MIN = 0.9
# Sub-frame poses against the cosine curve's closed form (mask units).
SUBFRAME_ATOL = 1e-12
# Motion blur: where the face does not move, the blurred frame differs from the sharp one
# by no more than two seeds' noise does, plus this share.
BLUR_STILL_SHARE = 0.15
# The depth layer at a part's centre against the camera's distance to it (mask units).
DEPTH_ATOL = 0.02
# Denoised at DENOISE_SPP against the raw frame at 8x the samples (96x96, studio, 1+2):
# FLIP to a DENOISE_REF_SPP reference, at most this share of raw's: the claim itself.
# Measured: denoised 4 spp 0.0500, raw 32 spp 0.0524 (x0.95), raw 4 spp 0.0988 (with the
# brows and lashes). Before them the 576-spp reference was 0.0067 from a 4096-spp one,
# against which the three read as against it (0.0505 / 0.0537 / 0.1005 both ways, to
# 0.0002): its own noise is not the floor. The pipeline renders 32 spp with the independent
# sampler (not a square: scene.sampler_dict); against stratified 64 spp (0.018) 8 spp
# denoised (0.040) loses at this size, and at 64x64 4 vs 32 does too (0.061 / 0.055):
# OIDN's floor on pixels this large is the pore and wrinkle texture it smooths away.
DENOISE_SPP = 4
DENOISE_REF_SPP = 576
DENOISE_GAIN = 1.0
# EXR header attributes are float32: a zipper length read back from a frame's header.
EXR_ATTR_RTOL = 1e-6

# --- the chapter-3 AUs (tests/test_aus_*.py) -----------------------------------------
# A landmark "moves" when it moves at least this far (mask units: 1 mm on a life-size face,
# METERS_PER_UNIT 0.1); the nostrils, 0.045 wide, by at least NOSTRIL_MIN.
AU_MOVE_MIN = 0.01
NOSTRIL_MIN = 0.004
# A pull "horizontal": its vertical part at most this fraction of its horizontal part.
HORIZONTAL_SLOPE = 0.25
# A left-only AU that pulls the innermost column (8, beside the midline: AU16's lower lip,
# AU1 and AU4's inner brow) moves a right landmark that column's B-spline support reaches by
# at most this fraction of its left twin's move (L16: 7 %); a landmark no left column reaches
# stays exactly still.
MIDLINE_LEAK = 0.08
# The jaw turns the mask's lower border rigidly: its distance from the hinge axis holds to this.
ARC_ATOL = 1e-9
# Combinations keep each AU's visible part: at least this fraction of it alone (1+4's
# raise of the inner brow: 0.40, the issue's; the draw toward the midline and every other
# pair's part: 0.50).
KEEP_1_4_RAISE = 0.40
KEEP_PART = 0.50
# --- strands (tests/test_face_hair.py) ----------------------------------------------
# A root against the skin's surface at its (u, v), both in float64 (the 1e-6).
ROOT_ATOL = 1e-6
# A brow that "moves" with AU1, AU2, AU4 moves at least this far on average (mask units).
BROW_MOVE_MIN = 0.02
# A brow's Cryptomatte coverage (object and material) at the pixels its strands' middles
# fall in, median over the strands (96 x 96, 8 one-sample passes: the hairs are thinner
# than a pixel, so the skin shares most pixels with them).
BROW_MATTE_MIN = 0.2

# --- collisions (tests/test_face_collisions.py) ----------------------------------------
# The least clearance a lid triangle keeps from its globe and a lip triangle from a crown
# over the sweeps (mask units). Zero: no tolerance, touching is the limit. The measure is
# exact in float64 (the lids' float32 positions are rounded by ~3e-8; the sweeps' least
# clearances are 0.0027 (lids, the default skin; 0.0015 on a coarse one: the lids' triangle
# constraint) and 0.0102 (lips), far above either).
COLLISION_CLEARANCE_MIN = 0.0
